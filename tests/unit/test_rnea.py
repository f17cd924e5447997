"""The compiled RNEA (ptp_tui/rnea.py) against pinocchio's own rnea, sample by sample."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui import dynamics, rnea
from ptp_tui.planner import State
from ptp_tui.robot import load_robot
from helpers import BUNDLED
from urdfgen import arm7_urdf

KINDS = ("RX", "RY", "RZ", "PX", "PY", "PZ", "revolute", "prismatic")  # "revolute": about a random axis


def pinocchio_rnea(model: pin.Model, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    data = model.createData()
    return np.array([pin.rnea(model, data, *row) for row in zip(q, qd, qdd)])


def assert_agrees(model: pin.Model, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> None:
    """Every sample within 1e-9 of pinocchio's torque, relative to the largest torque of the sample."""
    expected = pinocchio_rnea(model, q, qd, qdd)
    scale = np.maximum(np.abs(expected).max(axis=1, keepdims=True), 1.0)
    got = rnea.rnea(rnea.chain(model), q, qd, qdd)
    assert np.all(np.abs(got - expected) <= 1e-9 * scale)


def random_states(rng: np.random.Generator, n_t: int, n: int) -> tuple[np.ndarray, ...]:
    return rng.uniform(-4, 4, (n_t, n)), rng.uniform(-3, 3, (n_t, n)), rng.uniform(-20, 20, (n_t, n))


def joint_model(kind: str, rng: np.random.Generator) -> object:
    if kind in ("revolute", "prismatic"):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        return pin.JointModelRevoluteUnaligned(axis) if kind == "revolute" else pin.JointModelPrismaticUnaligned(axis)
    return getattr(pin, f"JointModel{kind}")()


def random_tree(rng: np.random.Generator, kinds: list[str]) -> pin.Model:
    """A tree of the given joints, each on a random earlier one, at random placements with random links."""
    model = pin.Model()
    for i, kind in enumerate(kinds):
        parent = int(rng.integers(0, i + 1)) if i else 0
        placement = pin.SE3(pin.exp3(rng.normal(size=3)), rng.uniform(-0.5, 0.5, 3))
        joint = model.addJoint(parent, joint_model(kind, rng), placement, f"j{i}")
        root = rng.normal(size=(3, 3))
        inertia = pin.Inertia(rng.uniform(0.1, 5.0), rng.uniform(-0.3, 0.3, 3), root @ root.T + 0.01 * np.eye(3))
        model.appendBodyToJoint(joint, inertia, pin.SE3.Identity())
    model.armature = rng.uniform(0.0, 0.5, model.nv)
    model.gravity = pin.Motion(rng.normal(size=3) * 5.0, np.zeros(3))
    return model


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(KINDS), min_size=1, max_size=8), st.integers(0, 2**32 - 1), st.integers(1, 700))
def test_random_trees_of_revolute_and_prismatic_joints_agree_with_pinocchio(kinds, seed, n_t):
    rng = np.random.default_rng(seed)
    model = random_tree(rng, kinds)
    assert_agrees(model, *random_states(rng, n_t, model.nv))


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_robots_agree_with_pinocchio_over_many_blocks(name):
    model = load_robot(name).model
    assert_agrees(model, *random_states(np.random.default_rng(7), 2 * rnea.BLOCK + 17, model.nv))


def test_the_generated_arm_with_its_gripper_agrees_with_pinocchio():
    """gen7: joints about y and z, a prismatic axis, two fingers on one hand (a branching tree)."""
    model = pin.buildModelFromXML(arm7_urdf(mimic=False).replace('type="continuous"', 'type="revolute"'))
    assert model.nv == 9
    assert_agrees(model, *random_states(np.random.default_rng(3), 300, model.nv))


def test_no_samples_give_no_torques():
    model = load_robot("ur5e").model
    assert rnea.rnea(rnea.chain(model), *(np.empty((0, 6)),) * 3).shape == (0, 6)


def test_a_joint_of_more_than_one_coordinate_leaves_it_to_pinocchio():
    """A spherical joint has no single axis: no chain, and joint_torques takes pinocchio's answer."""
    model = random_tree(np.random.default_rng(1), ["RZ"])
    model.addJoint(1, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    model.appendBodyToJoint(2, pin.Inertia.Random(), pin.SE3.Identity())
    model.armature = np.zeros(model.nv)
    assert rnea.chain(model) is None
    q = np.array([[0.3, *pin.Quaternion(pin.exp3(np.array([0.1, 0.2, 0.3]))).coeffs()]])
    v, a = np.full((1, 4), 0.5), np.full((1, 4), -1.0)
    assert np.array_equal(dynamics._rnea(model, State(q, v, a, a)), pinocchio_rnea(model, q, v, a))
