"""Motion time: ptp_tui's methods against ruckig's time-optimal motions on the same problems, same run.

Two problem sets, random 6-DOF with random limits (benchlib):

- rest-to-rest segments: ptp_tui proposed and reference against ruckig's time-synchronised
  optimum (every joint on its own optimal profile, stretched to a common duration; the
  motion may leave the straight line) and against the straight-line optimum, computed
  independently as ruckig's 1-DOF optimum along the line's coordinate s = |q_m - q0_m|
  with the tightest joint's bound on ds/dt, d2s/dt2 and d3s/dt3 (|u_i| s' <= v_i, ...);
- paths of several waypoints: the same, summed over their segments, plus ptp_tui's
  continuous motion (through every waypoint, and zone blending within 5 % of the segment),
  which need not stop at the waypoints and so may beat both rest-to-rest optima.

    python tests/benchmarks/bench_motion_time.py [--segments 20000] [--paths 40] [--json PATH]
"""

from __future__ import annotations

import argparse

import numpy as np

from benchlib import JOINTS, random_limits, random_path, report, ruckig_durations, ruckig_inputs
from ptp_tui.continuous import Zone, plan_continuous
from ptp_tui.planner import SegmentLimits, plan

SEED = 11
POINTS = 8  # waypoints per path
ZONE = Zone(fraction=0.05)


def straight_line_inputs(waypoints: np.ndarray, limits: SegmentLimits) -> list:
    """Per segment, the 1-DOF problem along the straight line: s from 0 to |dq_m| under the joints' tightest bounds."""
    delta = np.diff(waypoints, axis=0)
    size = np.abs(delta).max(axis=1, keepdims=True)
    share = np.abs(delta) / size  # |u_i|, 1 for the max-displacement joint
    with np.errstate(divide="ignore"):
        bounds = [np.min(x / share, axis=1, keepdims=True) for x in limits.quantities()]
    return ruckig_inputs(np.zeros_like(size), size, SegmentLimits(*bounds))


def times(waypoints: np.ndarray, limits: SegmentLimits) -> dict[str, np.ndarray]:
    """Per segment: the durations of ptp_tui's two point-to-point methods and of both ruckig optima."""
    return {
        "proposed": plan(waypoints, limits, JOINTS, "proposed").durations,
        "reference": plan(waypoints, limits, JOINTS, "reference").durations,
        "ruckig_time_sync": ruckig_durations(ruckig_inputs(waypoints[:-1], waypoints[1:], limits)),
        "straight_line": ruckig_durations(straight_line_inputs(waypoints, limits)),
    }


def ratio_row(problem: str, method: str, peer: str, ours: np.ndarray, theirs: np.ndarray) -> dict:
    """Ratios ours / theirs per problem (mean, min, max) and of the summed times."""
    r = ours / theirs
    return {"problems": problem, "ptp_tui": method, "peer": peer, "n": int(r.size), "mean": float(r.mean()),
            "min": float(r.min()), "max": float(r.max()), "total": float(ours.sum() / theirs.sum())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=20_000, help="random rest-to-rest segments")
    parser.add_argument("--paths", type=int, default=40, help=f"random paths of {POINTS} waypoints")
    parser.add_argument("--json", help="write the table here (default: results/motion_time.json)")
    args = parser.parse_args()
    rng = np.random.default_rng(SEED)
    peers = {"ruckig_time_sync": "ruckig time-synchronised", "straight_line": "straight-line optimum"}
    rows = []

    seg = times(random_path(rng, args.segments), random_limits(rng, args.segments))
    for method in ("proposed", "reference"):
        rows += [ratio_row("segments", method, name, seg[method], seg[key]) for key, name in peers.items()]

    totals: dict[str, list[float]] = {k: [] for k in ("proposed", "reference", "through", "zone", *peers)}
    for _ in range(args.paths):
        waypoints = random_path(rng, POINTS - 1)
        limits = SegmentLimits(*(np.repeat(x, POINTS - 1, axis=0) for x in random_limits(rng, 1).quantities()))
        for key, value in times(waypoints, limits).items():
            totals[key].append(float(value.sum()))
        totals["through"].append(plan_continuous(waypoints, limits, JOINTS, blend="through").total_time)
        totals["zone"].append(plan_continuous(waypoints, limits, JOINTS, blend="zone", zone=ZONE).total_time)
    paths = {k: np.array(v) for k, v in totals.items()}
    labels = {"proposed": "proposed", "reference": "reference", "through": "continuous through",
              "zone": f"continuous zone {ZONE.fraction:.0%}"}
    for method, label in labels.items():
        rows += [ratio_row(f"paths of {POINTS}", label, name, paths[method], paths[key]) for key, name in peers.items()]

    columns = {"problems": "", "ptp_tui": "", "peer": "", "n": ",d", "mean": ".4f", "min": ".4f", "max": ".4f",
               "total": ".4f"}
    exact = seg["proposed"] / seg["straight_line"] - 1.0
    extra = {"seed": SEED, "target": "proposed / straight-line optimum = 1.000",
             "proposed_vs_straight_line_largest_relative_difference": float(np.abs(exact).max()),
             "met": bool(np.abs(exact).max() < 5e-4)}
    title = "Motion time ratios (ptp_tui / peer; < 1 is faster than the peer)"
    report("motion_time", title, rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
