"""Rigid-body dynamics of a dynamic robot, in pinocchio's free-function style: g(q), B(q), joint torques.

Each takes the loaded `Robot` (its pinocchio model has the motor armature, payload and
gravity of the drive sheet in it) and arrays in SI units; pinocchio is imported on first use.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ptp_tui.planner import State
from ptp_tui.robot import Robot


def gravity(robot: Robot, q: np.ndarray) -> np.ndarray:
    """g(q) of eqs. 10, 14, 15 (RNEA at rest), for q of shape (n,) or (k, n)."""
    import pinocchio as pin

    data = robot.model.createData()
    rows = np.atleast_2d(q)
    out = np.array([pin.computeGeneralizedGravity(robot.model, data, x) for x in rows])
    return out.reshape(np.shape(q))


def inertia(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Joint-space inertia B(q), motor inertia included (CRBA, symmetrised), (n, n) or (k, n, n)."""
    import pinocchio as pin

    data = robot.model.createData()
    rows = np.atleast_2d(q)
    out = np.array([np.triu(pin.crba(robot.model, data, x)) for x in rows])
    out = out + np.triu(out, 1).transpose(0, 2, 1)
    return out.reshape(np.shape(q) + (robot.n_joints,))


def joint_torques(robot: Robot, state: State) -> np.ndarray:
    """Joint torques the motion needs: RNEA(q, qd, qdd) plus viscous and Coulomb friction, (n_t, n_joints)."""
    tau = _rnea(robot.model, state)
    viscous = np.array([j.viscous_friction for j in robot.joints])
    coulomb = np.array([j.coulomb_friction for j in robot.joints])
    if viscous.any():  # most sheets publish no friction: no passes over every sample adding zeros
        tau = tau + viscous * state.qd
    if coulomb.any():
        tau = tau + coulomb * np.sign(state.qd)
    return tau


def _rnea(model: Any, state: State) -> np.ndarray:
    """RNEA at every sample: compiled for chains of one-axis joints (`rnea.py`), pinocchio's otherwise."""
    from ptp_tui import rnea

    chain = _chain(model)
    if chain is not None:
        return rnea.rnea(chain, state.q, state.qd, state.qdd)
    import pinocchio as pin

    pool = pin.ModelPool(model, 1)
    tau = pin.rneaInParallel(1, pool, state.q.T.copy(), state.qd.T.copy(), state.qdd.T.copy())
    return tau.reshape(state.qd.shape[::-1]).T  # one sample comes back as a vector


_CHAINS: dict[int, tuple[Any, Any]] = {}  # id(model) -> (model, its rnea.Chain or None), set up once per robot


def _chain(model: Any) -> Any:
    """The model's `rnea.chain`, kept per model: batch workers verify thousands of inputs on one robot."""
    from ptp_tui import rnea

    kept = _CHAINS.get(id(model))
    if kept is None or kept[0] is not model:
        if len(_CHAINS) >= 16:
            _CHAINS.clear()
        kept = _CHAINS[id(model)] = (model, rnea.chain(model))
    return kept[1]
