"""Torque-limited motion time on three robots: ptp_tui against TOPP-RA on the same straight paths, same run.

The robots are the bundled UR5e, the bundled PUMA 560 with its friction taken away on both
sides (TOPP-RA's torque constraint has no term linear in the path speed, where viscous
friction would go), the same PUMA with its Coulomb friction kept on both sides (TOPP-RA's
constant friction term; the motion where torque_safe slows most segments) and the 7-joint
test arm tests/data/robots/arm7 (a prismatic lift under a 6R arm).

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
against TOPP-RA's bound that follows the configuration along the path. Per robot it also
splits the worst segment's ratio into those three parts, and counts how many segments above
1.10 torque_safe slowed (the others run at their planning limits, untouched). The "fastest"
rows plan the same lines with torque_fastest.torque_fastest (uneven profiles fitted up to
rated torque, no margin held back), as bundled and with accel_time 1 ms.

    python tests/benchmarks/bench_toppra.py [--segments 100] [--grid 1000] [--robots ur5e,puma560,...] [--json PATH]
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
from ptp_tui.torque_fastest import torque_fastest
from ptp_tui.torque_safe import torque_safe

SEED = 5
GOAL = 1.10  # ratio to TOPP-RA aimed at; over_goal counts the segments above it
ARM7 = str(ROOT / "tests" / "data" / "robots" / "arm7")
# name: (robot folder, whether its Coulomb friction is kept; viscous friction is always taken away)
ROBOTS = {"ur5e": ("ur5e", False), "puma560": ("puma560", False), "puma560-coulomb": ("puma560", True),
          "arm7": (ARM7, False)}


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
            lambda q, qd, qdd: pin.rnea(model, data, q, qd, qdd), np.stack([-rated, rated], axis=1),
            np.array([j.coulomb_friction for j in robot.joints]),
        ),
    ]
    path = StraightLine(q0, q1)
    s = np.linspace(0.0, 1.0, grid + 1)
    algorithm = toppra.algorithm.TOPPRA(constraints, path, gridpoints=s, solver_wrapper="seidel")
    _, sd, _ = algorithm.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)):
        raise RuntimeError("TOPP-RA found no parameterisation")
    return float(np.sum(2.0 * np.diff(s) / (sd[:-1] + sd[1:])))


def ptp_times(robot: Robot, waypoints: np.ndarray, fastest: bool) -> tuple[np.ndarray, np.ndarray, float]:
    """Per segment, ptp_tui's torque-safe (or torque_fastest) proposed duration with coupled limits and whether
    torque_safe slowed it (torque_fastest: whether it planned below the margin-free bounds); and the seconds it took."""
    start = time.perf_counter()
    limits = segment_limits(robot, waypoints, None, "coupled")
    base = plan(waypoints, limits, robot.joint_names, "proposed")
    if fastest:
        fast = torque_fastest(robot, base, "coupled")
        return fast.trajectory.durations, (fast.factors < 1.0).any(axis=1), time.perf_counter() - start
    safe = torque_safe(robot, base, limits)
    slowed = np.isin(np.arange(len(waypoints) - 1), safe.slowed)
    return safe.trajectory.durations, slowed, time.perf_counter() - start


def without_friction(robot: Robot, keep_coulomb: bool) -> Robot:
    """The robot with no viscous friction and, unless kept, no Coulomb friction (what TOPP-RA is given too)."""
    joints = tuple(dataclasses.replace(j, viscous_friction=0.0, coulomb_friction=j.coulomb_friction * keep_coulomb)
                   for j in robot.joints)
    return dataclasses.replace(robot, joints=joints)


def configurations(robot: Robot, rng: np.random.Generator, count: int) -> np.ndarray:
    """`count` random configurations: the UR5e's reachable box, else the position limits within +/- pi."""
    if robot.name == "ur5e":
        return rng.uniform(UR5E_LOW, UR5E_HIGH, (count, 6))
    low, high = (np.clip(x, -np.pi, np.pi) for x in robot.position_limits)
    return rng.uniform(low, high, (count, robot.n_joints))


def robot_rows(name: str, segments: int, grid: int) -> tuple[list[dict], dict]:
    """Rows of one robot (as bundled, margin 0, no jerk limit), its TOPP-RA grid convergence and worst segment."""
    folder, keep_coulomb = ROBOTS[name]
    robot = without_friction(load_robot(folder), keep_coulomb)
    waypoints = configurations(robot, np.random.default_rng(SEED), segments + 1)
    start = time.perf_counter()
    bound = np.array([toppra_time(robot, waypoints[k], waypoints[k + 1], grid) for k in range(segments)])
    toppra_seconds = time.perf_counter() - start
    few = min(10, segments)
    coarse = np.array([toppra_time(robot, waypoints[k], waypoints[k + 1], grid // 4) for k in range(few)])
    variants = {
        "as bundled": (robot, False),
        "margin 0": (dataclasses.replace(robot, torque_margin=0.0), False),
        "margin 0, accel_time 1 ms": (dataclasses.replace(robot, torque_margin=0.0, accel_time=1e-3), False),
        "fastest": (robot, True),
        "fastest, accel_time 1 ms": (dataclasses.replace(robot, accel_time=1e-3), True),
    }
    rows, ratios = [], []
    for label, (bot, fastest) in variants.items():
        ours, slowed, seconds = ptp_times(bot, waypoints, fastest)
        r = ours / bound
        over = r > GOAL
        ratios.append(r)
        rows.append({"robot": name, "ptp_tui": label, "segments": segments, "ptp_tui_total_s": float(ours.sum()),
                     "toppra_total_s": float(bound.sum()), "ratio_total": float(ours.sum() / bound.sum()),
                     "ratio_median": float(np.median(r)), "ratio_min": float(r.min()), "ratio_max": float(r.max()),
                     "slowed": int(slowed.sum()), "over_goal": int(over.sum()), "over_goal_slowed": int((over & slowed).sum()),
                     "ptp_tui_plan_s": seconds, "toppra_plan_s": toppra_seconds})
    worst = {"segment": int(np.argmax(ratios[3])) + 1, "ratio": float(ratios[3].max())}
    return rows, {"convergence": float(np.max(np.abs(coarse / bound[:few] - 1.0))), "worst": worst_split(*ratios[:3]),
                  "worst_fastest": worst}


def worst_split(bundled: np.ndarray, no_margin: np.ndarray, no_jerk: np.ndarray) -> dict:
    """The worst segment as bundled, its ratio split into what the margin, the jerk limit and the rest cost."""
    k = int(np.argmax(bundled))
    return {"segment": k + 1, "ratio": float(bundled[k]), "margin": float(bundled[k] / no_margin[k]),
            "jerk_limit": float(no_margin[k] / no_jerk[k]), "rest": float(no_jerk[k])}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=100, help="random straight segments per robot")
    parser.add_argument("--grid", type=int, default=1000, help="TOPP-RA grid intervals per segment")
    parser.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated, out of " + ", ".join(ROBOTS))
    parser.add_argument("--json", help="write the table here (default: results/toppra.json)")
    args = parser.parse_args()
    rows, convergence, worst, fastest = [], {}, {}, {}
    for name in args.robots.split(","):
        found, about = robot_rows(name, args.segments, args.grid)
        rows += found
        convergence[name], worst[name], fastest[name] = about["convergence"], about["worst"], about["worst_fastest"]
    columns = {"robot": "", "ptp_tui": "", "segments": "d", "ptp_tui_total_s": ".3f", "toppra_total_s": ".3f",
               "ratio_total": ".3f", "ratio_median": ".3f", "ratio_min": ".3f", "ratio_max": ".3f", "slowed": "d",
               "over_goal": "d", "over_goal_slowed": "d", "ptp_tui_plan_s": ".2f", "toppra_plan_s": ".2f"}
    print("worst segment as bundled: ratio = margin x jerk limit x rest")
    for name, w in worst.items():
        print(f"  {name}: segment {w['segment']}: {w['ratio']:.3f} = {w['margin']:.3f} x {w['jerk_limit']:.3f} x {w['rest']:.3f}")
    print("worst segment of torque_fastest: " + ", ".join(f"{n} {w['segment']} ({w['ratio']:.3f})" for n, w in fastest.items()))
    extra = {"seed": SEED, "grid": args.grid, "goal": GOAL, "toppra_grid_convergence": convergence, "worst_segment": worst,
             "worst_segment_fastest": fastest}
    report("toppra", "Torque-limited straight segments: ptp_tui (jerk-limited, torque-safe) / "
           "TOPP-RA (time-optimal, no jerk limit: a lower bound)", rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
