"""Planning speed: segments per second of ptp_tui's proposed planner against ruckig, same problems, same run.

Every problem is a rest-to-rest 6-DOF segment between random waypoints under random
per-segment, per-joint limits (benchlib). ptp_tui plans n segments in one `planner.plan`
call; ruckig (its Python bindings) runs `Ruckig.calculate` once per segment on inputs built
beforehand, so only the calculation is timed. Best of several runs each. Then a batch of
files: the same segments cut into paths of 4 to 19 segments (files of 5 to 20 waypoints),
planned with one `plan` call per path, and with one `planner.plan_many` call for all (its
arrays of every segment's profile; then also one Trajectory object per path taken from it).
Times are CPU seconds of this process (benchlib.best_time).

    python tests/benchmarks/bench_planning.py [--segments 100000] [--json PATH]
"""

from __future__ import annotations

import argparse

import numpy as np

from benchlib import JOINTS, best_time, random_limits, random_path, report, ruckig_durations, ruckig_inputs
from ptp_tui.planner import SegmentLimits, plan, plan_many

SIZES = (1, 10, 100, 1_000, 10_000, 100_000)  # segments per planner.plan call
FILE_SEGMENTS = (4, 19)  # fewest and most segments per path of the batch of files
SEED = 7
MIN_SECONDS = 0.2  # each timed run repeats a call until it has done about this much work


def first(limits: SegmentLimits, n: int) -> SegmentLimits:
    """The limits of the first n segments."""
    return SegmentLimits(*(x[:n] for x in limits.quantities()))


def plan_rate(waypoints: np.ndarray, limits: SegmentLimits, n: int) -> float:
    """Segments per second of planner.plan on the first n segments, calls repeated to fill MIN_SECONDS."""
    points, part = waypoints[: n + 1], first(limits, n)
    calls = max(1, int(MIN_SECONDS / best_time(lambda: plan(points, part, JOINTS), 3)))
    return n * calls / best_time(lambda: [plan(points, part, JOINTS) for _ in range(calls)], 5)


def split_paths(rng: np.random.Generator, waypoints: np.ndarray, limits: SegmentLimits) -> tuple[list, list]:
    """The chain's segments cut into consecutive paths of FILE_SEGMENTS segments, with their limits."""
    paths, parts, k = [], [], 0
    while k + FILE_SEGMENTS[1] <= len(waypoints) - 1:
        n = int(rng.integers(FILE_SEGMENTS[0], FILE_SEGMENTS[1] + 1))
        paths.append(waypoints[k : k + n + 1])
        parts.append(SegmentLimits(*(x[k : k + n] for x in limits.quantities())))
        k += n
    return paths, parts


def row(mode: str, segments: int, seconds: float, ruckig: float, per_call: int | None) -> dict:
    return {"mode": mode, "segments_per_call": per_call, "ptp_tui_segments_per_s": segments / seconds,
            "ruckig_segments_per_s": ruckig, "ratio": segments / seconds / ruckig, "ptp_tui_us_per_call": 1e6 * seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=max(SIZES), help="segments ruckig plans (the largest call)")
    parser.add_argument("--json", help="write the table here (default: results/planning.json)")
    args = parser.parse_args()
    rng = np.random.default_rng(SEED)
    n_total = args.segments
    waypoints, limits = random_path(rng, n_total), random_limits(rng, n_total)

    inputs = ruckig_inputs(waypoints[:-1], waypoints[1:], limits)
    ruckig_seconds = best_time(lambda: ruckig_durations(inputs), 3)
    ruckig = n_total / ruckig_seconds
    rows = [row("plan", n, n / plan_rate(waypoints, limits, n), ruckig, n) for n in SIZES if n <= n_total]
    paths, parts = split_paths(rng, waypoints, limits)
    n_files = sum(len(p) - 1 for p in paths)
    modes = {
        "plan per path": (lambda: [plan(p, lim, JOINTS) for p, lim in zip(paths, parts)], None),
        "plan_many": (lambda: plan_many(paths, parts, JOINTS), n_files),
        "plan_many, then a Trajectory per path": (lambda: list(plan_many(paths, parts, JOINTS)), n_files),
    }
    for label, (action, per_call) in modes.items():
        rows.append(row(f"{len(paths):,} paths: {label}", n_files, best_time(action, 3), ruckig, per_call))
    columns = {"mode": "", "segments_per_call": ",d", "ptp_tui_segments_per_s": ",.0f", "ruckig_segments_per_s": ",.0f",
               "ratio": ".2f", "ptp_tui_us_per_call": ",.1f"}
    batches = [r["ratio"] for r in rows if r["segments_per_call"] == max(SIZES) or r["mode"].endswith("plan_many")]
    extra = {"seed": SEED, "ruckig_segments": n_total, "ruckig_seconds": ruckig_seconds,
             "target": "ratio >= 5 for batches (the largest plan call, plan_many)", "met": min(batches) >= 5.0}
    report("planning", f"Planning speed: ptp_tui planner.plan (n segments per call) vs ruckig Ruckig.calculate "
           f"per segment, {n_total:,} random 6-DOF problems", rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
