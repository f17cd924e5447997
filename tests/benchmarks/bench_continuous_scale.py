"""A 500-waypoint continuous UR5e plan against the point-to-point plan of the same file: whole process, one call.

The file is the first --points waypoints of jobs/generated/ (the 50 files in turn; reachable
UR5e configurations). Measured with farm-bench, pair by pair: A is
`ptp plan FILE -r ur5e -m continuous --rate 0 --no-verify` (the through search with the torque
check on every candidate segment and the confirmation at the verification samples), B the
same command with `-m proposed`. The ratio A/B is what continuous motion costs over point-to-point.

    python tests/benchmarks/bench_continuous_scale.py [--points 500] [--runs 3]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_batch import PTP
from benchlib import ROOT


def waypoint_file(path: Path, points: int) -> None:
    """The first `points` waypoints of jobs/generated/*.csv, in file order, as one CSV."""
    rows, header = [], ""
    for source in sorted((ROOT / "jobs" / "generated").glob("ur5e_*.csv")):
        lines = [line for line in source.read_text().splitlines() if line and not line.startswith("#")]
        header, rows = lines[0], rows + lines[1:]
    path.write_text("\n".join([header, *rows[:points]]) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=500)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="ptp-continuous-") as folder:
        path = Path(folder) / f"ur5e_{args.points}.csv"
        waypoint_file(path, args.points)
        plan = [PTP, "plan", str(path), "-r", "ur5e", "--rate", "0", "--no-verify", "-m"]
        bench = ["farm-bench", "-n", str(args.runs), "--warmup", "0", "--timeout", "3600",
                 "--vs", " ".join([*plan, "proposed"]), "--", *plan, "continuous"]
        print(f"{args.points} waypoints: A = -m continuous, B = -m proposed", flush=True)
        sys.exit(subprocess.run(bench, check=False).returncode)


if __name__ == "__main__":
    main()
