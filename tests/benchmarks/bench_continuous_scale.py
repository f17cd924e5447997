"""Continuous UR5e plans of 125 to 500 waypoints, whole process: this tree, an earlier commit and point-to-point.

The file is the first N waypoints of jobs/generated/ (the 50 files in turn; reachable UR5e
configurations). Each case is `ptp plan FILE -r ur5e -m continuous --rate 0 --no-verify` (through
blending, and zone blending with a 0.01 rad tolerance at the largest size): the through search with
the torque check of every candidate segment and the confirmation at verification's samples. It runs
as one process, start-up and output included, for this tree and for `--baseline` (git archive, the
same interpreter) in the same run, and `-m proposed` on the same file as the yardstick. CPU seconds
(user + system) of the best of `--repeats` runs; per-waypoint cost shows whether it grows linearly.

    python tests/benchmarks/bench_continuous_scale.py [--repeats 3] [--baseline REF] [--json PATH]
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from benchlib import ROOT, report
from wholeprocess import best, checkout, options

SIZES = (125, 250, 500)
GOAL = 5.0  # s of CPU for the largest through plan (issues 12 and 15)
ZONE = ["--blend", "zone", "--tolerance", "0.01"]


def waypoint_file(path: Path, points: int) -> None:
    """The first `points` waypoints of jobs/generated/*.csv, in file order, as one CSV."""
    rows, header = [], ""
    for source in sorted((ROOT / "jobs" / "generated").glob("ur5e_*.csv")):
        lines = [line for line in source.read_text().splitlines() if line and not line.startswith("#")]
        header, rows = lines[0], rows + lines[1:]
    path.write_text("\n".join([header, *rows[:points]]) + "\n")


def main() -> None:
    args = options(__doc__)
    rows = []
    with tempfile.TemporaryDirectory(prefix="ptp-continuous-") as folder, checkout(args.baseline) as old:
        cases = [(n, "through", []) for n in SIZES] + [(SIZES[-1], "zone 0.01", ZONE)]
        for n, blend, extra in cases:
            path = Path(folder) / f"ur5e_{n}.csv"
            waypoint_file(path, n)
            plan = ["plan", str(path), "-r", "ur5e", "--rate", "0", "--no-verify", "-m"]
            new = best([*plan, "continuous", *extra], args.repeats)
            base = best([*plan, "continuous", *extra], args.repeats, old)
            p2p = best([*plan, "proposed"], args.repeats)
            rows.append({
                "waypoints": n, "blend": blend, "cpu_s": new["cpu"], "wall_s": new["wall"],
                "ms_per_waypoint": 1e3 * new["cpu"] / n, "baseline_cpu_s": base["cpu"],
                "speed-up": base["cpu"] / new["cpu"], "proposed_cpu_s": p2p["cpu"],
                "continuous/proposed": new["cpu"] / p2p["cpu"],
            })
            print(rows[-1], flush=True)
    columns = {"waypoints": "", "blend": "", "cpu_s": ".2f", "wall_s": ".2f", "ms_per_waypoint": ".1f",
               "baseline_cpu_s": ".2f", "speed-up": ".2f", "proposed_cpu_s": ".2f", "continuous/proposed": ".1f"}
    title = (f"ptp plan -m continuous on the UR5e, whole process, against {args.baseline} and -m proposed "
             f"(CPU s, best of {args.repeats})")
    largest = [r for r in rows if r["waypoints"] == SIZES[-1] and r["blend"] == "through"][0]
    goal = {"goal": f"{SIZES[-1]} waypoints (through) under {GOAL:g} s of CPU", "met": largest["cpu_s"] < GOAL}
    report("continuous_scale", title, rows, columns, {"baseline": args.baseline, **goal}, args.json)
    print(f"{goal['goal']}: {largest['cpu_s']:.2f} s, {'met' if goal['met'] else 'NOT met'}")


if __name__ == "__main__":
    main()
