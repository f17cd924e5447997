"""Continuous through blending against an independent optimiser of the same formulation, same run.

The formulation: every joint on a time-optimal, time-synchronised jerk-limited segment (ruckig)
between consecutive waypoints, each waypoint passed exactly, at rest at both ends, with every
joint's passing velocity and acceleration at every intermediate waypoint free. The peer
minimises the summed segment durations over all those passing states with scipy's Powell method
(a passing state no segment can take, e.g. beyond a limit, counts PENALTY), slow but simple, from two starts: at rest everywhere
(independent of ptp_tui), and ptp_tui's own passing states (a polish: any gain it finds is a
gap of ptp_tui's search). Problems: the paper's Table 6 on paper6 configuration C, and seeded
random paths of 5 to 15 waypoints whose joints mix reversals with one-directional runs.

    python tests/benchmarks/bench_through_optimum.py [--paths 20] [--evaluations 1000] [--json PATH]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import ruckig
from scipy.optimize import minimize

from benchlib import JOINTS, ROOT, STEP, random_limits, report
from ptp_tui.continuous import plan_continuous
from ptp_tui.limits import segment_limits
from ptp_tui.planner import SegmentLimits
from ptp_tui.robot import load_robot
from ptp_tui.waypoints import read_waypoints

SEED = 15
POINTS = (5, 15)  # fewest and most waypoints per random path
CARRY_ON = 0.6  # chance that a joint keeps its direction from one segment to the next
STILL = 0.1  # chance that a joint does not move in a segment
PENALTY = 1e3  # s: a segment ruckig finds no motion for (without braking) counts this long


def mixed_path(rng: np.random.Generator, n_points: int) -> np.ndarray:
    """Waypoints whose joints step 0.05 to STEP rad, keeping direction with chance CARRY_ON, still with STILL."""
    sign = rng.choice([-1.0, 1.0], size=len(JOINTS))
    steps = []
    for _ in range(n_points - 1):
        sign = np.where(rng.random(len(JOINTS)) < CARRY_ON, sign, -sign)
        size = rng.uniform(0.05, STEP, len(JOINTS)) * (rng.random(len(JOINTS)) >= STILL)
        steps.append(sign * size)
    return np.vstack([np.zeros(len(JOINTS)), np.cumsum(steps, axis=0)])


class Durations:
    """The formulation's objective: the summed ruckig durations of a path's segments between passing states."""

    def __init__(self, waypoints: np.ndarray, limits: SegmentLimits):
        self.waypoints, self.limits = waypoints, limits.quantities()
        n_j = waypoints.shape[1]
        self.otg, self.inp, self.out = ruckig.Ruckig(n_j), ruckig.InputParameter(n_j), ruckig.Trajectory(n_j)

    def segment(self, k: int, v0, a0, v1, a1) -> float:
        inp = self.inp
        inp.current_position, inp.target_position = self.waypoints[k].tolist(), self.waypoints[k + 1].tolist()
        inp.current_velocity, inp.current_acceleration = v0.tolist(), a0.tolist()
        inp.target_velocity, inp.target_acceleration = v1.tolist(), a1.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = (x[k].tolist() for x in self.limits)
        try:
            result = self.otg.calculate(inp, self.out)
        except (ruckig.RuckigError, ValueError):
            return PENALTY
        if result != ruckig.Result.Working or any(p.brake.duration > 0.0 for p in self.out.profiles[0]):
            return PENALTY
        return self.out.duration

    def __call__(self, x: np.ndarray) -> float:
        n, n_j = self.waypoints.shape
        rest = np.zeros((1, n_j))
        v = np.vstack([rest, x[: x.size // 2].reshape(n - 2, n_j), rest])
        a = np.vstack([rest, x[x.size // 2 :].reshape(n - 2, n_j), rest])
        return sum(self.segment(k, v[k], a[k], v[k + 1], a[k + 1]) for k in range(n - 1))


def peer(waypoints: np.ndarray, limits: SegmentLimits, ours: np.ndarray, evaluations: int) -> tuple[float, ...]:
    """The total times Powell finds from rest and from `ours` (passing states), and its CPU seconds."""
    objective = Durations(waypoints, limits)
    began = time.process_time()
    found = [
        minimize(objective, start, method="Powell",
                 options={"maxfev": evaluations * start.size, "xtol": 1e-7, "ftol": 1e-12}).fun
        for start in (np.zeros_like(ours), ours)
    ]
    return float(found[0]), min(float(found[1]), objective(ours)), time.process_time() - began


def row(name: str, waypoints: np.ndarray, limits: SegmentLimits, evaluations: int, **plan_args) -> dict:
    """ptp_tui's through blend and the peer on one path: times, ratio, CPU seconds."""
    began = time.process_time()
    traj = plan_continuous(waypoints, limits, plan_args.pop("joints", JOINTS), blend="through", **plan_args)
    seconds = time.process_time() - began
    passing = traj.passing
    ours = np.concatenate([passing.qd[1:-1].ravel(), passing.qdd[1:-1].ravel()])
    from_rest, polished, peer_seconds = peer(waypoints, limits, ours, evaluations)
    best = min(from_rest, polished)
    return {"path": name, "waypoints": len(waypoints), "ptp_tui_s": traj.total_time, "peer_from_rest_s": from_rest,
            "peer_polish_s": polished, "ratio": traj.total_time / best, "ptp_tui_cpu_s": seconds,
            "peer_cpu_s": peer_seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paths", type=int, default=20, help="seeded random paths")
    parser.add_argument("--evaluations", type=int, default=1000, help="peer evaluations per variable and start")
    parser.add_argument("--json", help="write the table here (default: results/through_optimum.json)")
    args = parser.parse_args()
    robot = load_robot("paper6")
    table6 = read_waypoints(ROOT / "jobs" / "table6.csv", robot.joint_names, robot.position_limits).positions
    rows = [row("Table 6, paper6 C", table6, segment_limits(robot, table6, "C"), args.evaluations,
                joints=robot.joint_names, position_limits=robot.position_limits)]
    rng = np.random.default_rng(SEED)
    for i in range(args.paths):
        waypoints = mixed_path(rng, int(rng.integers(POINTS[0], POINTS[1] + 1)))
        limits = SegmentLimits(*(np.repeat(x, len(waypoints) - 1, axis=0) for x in random_limits(rng, 1).quantities()))
        rows.append(row(f"random {i + 1}", waypoints, limits, args.evaluations))
        print(rows[-1])
    ratios = np.array([r["ratio"] for r in rows])
    columns = {"path": "", "waypoints": "d", "ptp_tui_s": ".4f", "peer_from_rest_s": ".4f", "peer_polish_s": ".4f",
               "ratio": ".4f",
               "ptp_tui_cpu_s": ".3f", "peer_cpu_s": ".1f"}
    extra = {"seed": SEED, "target": "worst ratio <= 1.02", "worst": float(ratios.max()),
             "median": float(np.median(ratios)), "met": bool(ratios.max() <= 1.02)}
    title = f"Through blend / independent optimiser (worst {ratios.max():.4f}, median {np.median(ratios):.4f})"
    report("through_optimum", title, rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
