"""Torque-limited motion time on three robots: ptp_tui against TOPP-RA on the same straight paths, same run.

The robots are the bundled UR5e, the bundled PUMA 560 with its friction taken away on both
sides (TOPP-RA's torque constraint has no term linear in the path speed, where viscous
friction would go) and the 7-joint test arm tests/data/robots/arm7 (a prismatic lift under a 6R arm).

Every problem is a rest-to-rest straight joint-space segment between random configurations.
ptp_tui plans them with coupled accelerations (limits.segment_limits(..., "coupled")) and
then torque_safe.torque_safe, so every joint stays within rated torque along the whole
verified motion. TOPP-RA (toppra, seidel solver) computes the time-optimal parameterisation
of the same straight line under the same joint velocity limits and the same rated torques,
with the same inverse dynamics (pinocchio RNEA on the same model, without friction on either
side). TOPP-RA has no jerk limit and no torque margin, so its time is a lower bound:
the ratio says how close the jerk-limited, torque-safe plan comes to it. The other rows
take the margin (torque_margin 0) and then the jerk limit (accel_time 1 ms) away, to show
what each costs; what is left is the price of one constant acceleration bound per segment
against TOPP-RA's bound that follows the configuration along the path.

    python tests/benchmarks/bench_toppra.py [--segments 100] [--grid 1000] [--robots ur5e,puma560,arm7] [--json PATH]
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np
import pinocchio as pin
import toppra
import toppra.algorithm
import toppra.constraint

from benchlib import ROOT, UR5E_HIGH, UR5E_LOW, report
from ptp_tui.limits import segment_limits, velocity_limits
from ptp_tui.planner import plan
from ptp_tui.robot import Robot, load_robot
from ptp_tui.torque_safe import torque_safe

SEED = 5
ROBOTS = {"ur5e": "ur5e", "puma560": "puma560", "arm7": str(ROOT / "tests" / "data" / "robots" / "arm7")}


class StraightLine(toppra.interpolator.AbstractGeometricPath):
    """The straight joint-space path q0 + s (q1 - q0), s in [0, 1], as a toppra geometric path."""

    def __init__(self, q0: np.ndarray, q1: np.ndarray) -> None:
        self.q0, self.delta = q0, q1 - q0

    def __call__(self, s: float | np.ndarray, order: int = 0) -> np.ndarray:
        column = np.atleast_1d(np.asarray(s, float))[:, None]
        value = self.q0 + column * self.delta if order == 0 else np.broadcast_to(
            self.delta if order == 1 else np.zeros_like(self.delta), (column.shape[0], self.dof))
        return value if np.ndim(s) else value[0]

    @property
    def dof(self) -> int:
        return self.q0.shape[0]

    @property
    def path_interval(self) -> np.ndarray:
        return np.array([0.0, 1.0])


def toppra_time(robot: Robot, q0: np.ndarray, q1: np.ndarray, grid: int) -> float:
    """TOPP-RA's rest-to-rest time along the line q0 -> q1 under velocity limits and rated torques."""
    model, data = robot.model, robot.model.createData()
    rated = np.array([j.rated_torque for j in robot.joints])
    v = velocity_limits(robot)
    constraints = [
        toppra.constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)),
        toppra.constraint.JointTorqueConstraint(
            lambda q, qd, qdd: pin.rnea(model, data, q, qd, qdd), np.stack([-rated, rated], axis=1), np.zeros(robot.n_joints)
        ),
    ]
    path = StraightLine(q0, q1)
    s = np.linspace(0.0, 1.0, grid + 1)
    algorithm = toppra.algorithm.TOPPRA(constraints, path, gridpoints=s, solver_wrapper="seidel")
    _, sd, _ = algorithm.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)):
        raise RuntimeError("TOPP-RA found no parameterisation")
    return float(np.sum(2.0 * np.diff(s) / (sd[:-1] + sd[1:])))


def ptp_times(robot: Robot, waypoints: np.ndarray) -> tuple[np.ndarray, float]:
    """Per segment, ptp_tui's torque-safe proposed duration with coupled limits; and the seconds it took."""
    start = time.perf_counter()
    limits = segment_limits(robot, waypoints, None, "coupled")
    safe = torque_safe(robot, plan(waypoints, limits, robot.joint_names, "proposed"), limits)
    return safe.trajectory.durations, time.perf_counter() - start


def frictionless(robot: Robot) -> Robot:
    """The robot with no viscous or Coulomb friction (what TOPP-RA is given too)."""
    joints = tuple(dataclasses.replace(j, viscous_friction=0.0, coulomb_friction=0.0) for j in robot.joints)
    return dataclasses.replace(robot, joints=joints)


def configurations(robot: Robot, rng: np.random.Generator, count: int) -> np.ndarray:
    """`count` random configurations: the UR5e's reachable box, else the position limits within +/- pi."""
    if robot.name == "ur5e":
        return rng.uniform(UR5E_LOW, UR5E_HIGH, (count, 6))
    low, high = (np.clip(x, -np.pi, np.pi) for x in robot.position_limits)
    return rng.uniform(low, high, (count, robot.n_joints))


def robot_rows(name: str, segments: int, grid: int) -> tuple[list[dict], float]:
    """Rows of one robot (as bundled, margin 0, no jerk limit) and its TOPP-RA grid convergence."""
    robot = frictionless(load_robot(ROBOTS[name]))
    waypoints = configurations(robot, np.random.default_rng(SEED), segments + 1)
    start = time.perf_counter()
    bound = np.array([toppra_time(robot, waypoints[k], waypoints[k + 1], grid) for k in range(segments)])
    toppra_seconds = time.perf_counter() - start
    few = min(10, segments)
    coarse = np.array([toppra_time(robot, waypoints[k], waypoints[k + 1], grid // 4) for k in range(few)])
    variants = {
        "as bundled": robot,
        "margin 0": dataclasses.replace(robot, torque_margin=0.0),
        "margin 0, accel_time 1 ms": dataclasses.replace(robot, torque_margin=0.0, accel_time=1e-3),
    }
    rows = []
    for label, bot in variants.items():
        ours, seconds = ptp_times(bot, waypoints)
        r = ours / bound
        rows.append({"robot": name, "ptp_tui": label, "segments": segments, "ptp_tui_total_s": float(ours.sum()),
                     "toppra_total_s": float(bound.sum()), "ratio_total": float(ours.sum() / bound.sum()),
                     "ratio_mean": float(r.mean()), "ratio_min": float(r.min()), "ratio_max": float(r.max()),
                     "ptp_tui_plan_s": seconds, "toppra_plan_s": toppra_seconds})
    return rows, float(np.max(np.abs(coarse / bound[:few] - 1.0)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=100, help="random straight segments per robot")
    parser.add_argument("--grid", type=int, default=1000, help="TOPP-RA grid intervals per segment")
    parser.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated, out of " + ", ".join(ROBOTS))
    parser.add_argument("--json", help="write the table here (default: results/toppra.json)")
    args = parser.parse_args()
    rows, convergence = [], {}
    for name in args.robots.split(","):
        found, convergence[name] = robot_rows(name, args.segments, args.grid)
        rows += found
    columns = {"robot": "", "ptp_tui": "", "segments": "d", "ptp_tui_total_s": ".3f", "toppra_total_s": ".3f",
               "ratio_total": ".3f", "ratio_mean": ".3f", "ratio_min": ".3f", "ratio_max": ".3f",
               "ptp_tui_plan_s": ".2f", "toppra_plan_s": ".2f"}
    extra = {"seed": SEED, "grid": args.grid, "toppra_grid_convergence": convergence}
    report("toppra", "Torque-limited straight segments: ptp_tui (jerk-limited, torque-safe) / "
           "TOPP-RA (time-optimal, no jerk limit: a lower bound)", rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
