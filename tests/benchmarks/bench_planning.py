"""Planning speed: segments per second of ptp_tui's proposed planner against ruckig, same problems, same run.

Every problem is a rest-to-rest 6-DOF segment between random waypoints under random
per-segment, per-joint limits (benchlib). ptp_tui plans n segments in one `planner.plan`
call; ruckig (its Python bindings) runs `Ruckig.calculate` once per segment on inputs built
beforehand, so only the calculation is timed. Best of several runs each.

    python tests/benchmarks/bench_planning.py [--segments 100000] [--json PATH]
"""

from __future__ import annotations

import argparse

import numpy as np

from benchlib import JOINTS, best_time, random_limits, random_path, report, ruckig_durations, ruckig_inputs
from ptp_tui.planner import plan

SIZES = (1, 10, 100, 1_000, 10_000, 100_000)  # segments per planner.plan call
SEED = 7
MIN_SECONDS = 0.2  # each timed run repeats a call until it has done about this much work


def ptp_rate(waypoints: np.ndarray, limits, n: int, per_call: float | None) -> float:
    """Segments per second of planner.plan on the first n segments, calls repeated to fill MIN_SECONDS."""
    rows = slice(0, n)
    part = type(limits)(*(x[rows] for x in limits.quantities()))
    points = waypoints[: n + 1]
    calls = max(1, int(MIN_SECONDS / per_call)) if per_call else 1

    def run() -> None:
        for _ in range(calls):
            plan(points, part, JOINTS, "proposed")

    return n * calls / best_time(run, 5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=max(SIZES), help="segments ruckig plans (and the largest batch)")
    parser.add_argument("--json", help="write the table here (default: results/planning.json)")
    args = parser.parse_args()
    rng = np.random.default_rng(SEED)
    n_total = args.segments
    waypoints, limits = random_path(rng, n_total), random_limits(rng, n_total)

    inputs = ruckig_inputs(waypoints[:-1], waypoints[1:], limits)
    ruckig_seconds = best_time(lambda: ruckig_durations(inputs), 3)
    ruckig = n_total / ruckig_seconds
    rows = []
    for n in (s for s in SIZES if s <= n_total):
        first = best_time(lambda: plan(waypoints[: n + 1], type(limits)(*(x[:n] for x in limits.quantities())), JOINTS), 3)
        rate = ptp_rate(waypoints, limits, n, first)
        rows.append({"segments_per_call": n, "ptp_tui_segments_per_s": rate, "ruckig_segments_per_s": ruckig,
                     "ratio": rate / ruckig, "ptp_tui_us_per_call": 1e6 * n / rate})
    columns = {"segments_per_call": ",d", "ptp_tui_segments_per_s": ",.0f", "ruckig_segments_per_s": ",.0f",
               "ratio": ".2f", "ptp_tui_us_per_call": ",.1f"}
    extra = {"seed": SEED, "ruckig_segments": n_total, "ruckig_seconds": ruckig_seconds,
             "target": "ratio >= 5 at the largest batch", "met": rows[-1]["ratio"] >= 5.0}
    report("planning", f"Planning speed: ptp_tui planner.plan (n segments per call) vs ruckig Ruckig.calculate "
           f"per segment, {n_total:,} random 6-DOF problems", rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
