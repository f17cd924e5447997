"""`ptp export` end to end: whole-process wall time, peak RSS and bytes of each format on a long UR5e motion,
against `ptp plan --out --rate 500` writing samples.parquet at the same rate in the same run (the way samples
came out before `ptp export`), as a ratio.

The motion is N random UR5e waypoints (seeded) planned once with `--rate 0`; each command then runs several
times as a fresh process (the venv's `ptp`), the median is reported.

    python tests/benchmarks/bench_export.py [--waypoints 200] [--runs 3] [--json PATH]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchlib import report

PTP = str(Path(sys.executable).with_name("ptp"))
FORMATS = ("csv", "ros2", "urscript")


def timed_run(args: list[str]) -> tuple[float, int]:
    """Wall time (s) and peak RSS (bytes) of one run of `ptp args`, which must succeed."""
    start = time.perf_counter()
    child = subprocess.Popen([PTP, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"ptp {' '.join(args)} failed: {child.stderr.read().decode()}")
    return seconds, usage.ru_maxrss * 1024


def median_run(args: list[str], runs: int) -> tuple[float, int]:
    times, peaks = zip(*(timed_run(args) for _ in range(runs)))
    return statistics.median(times), max(peaks)


def waypoints(path: Path, n: int) -> None:
    """`n` random UR5e configurations within +-2 rad (seeded), as a waypoint CSV."""
    q = np.random.default_rng(20261216).uniform(-2.0, 2.0, (n, 6))
    names = "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint"
    path.write_text(names + "\n" + "\n".join(",".join(f"{x:.6f}" for x in row) for row in q) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--waypoints", type=int, default=200)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--json")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder, wp = Path(tmp) / "out", Path(tmp) / "ur5e.csv"
        waypoints(wp, args.waypoints)
        subprocess.run([PTP, "plan", str(wp), "-r", "ur5e", "--rate", "0", "--no-verify", "--out", str(folder)],
                       check=True, stdout=subprocess.DEVNULL)
        peer_out = Path(tmp) / "peer"
        peer_args = ["plan", str(wp), "-r", "ur5e", "--rate", "500", "--no-verify", "--out", str(peer_out)]
        peer, peer_peak = median_run(peer_args, args.runs)
        rows = [{"command": "ptp plan --out --rate 500 (peer)", "wall s": peer, "ratio": 1.0,
                 "peak MiB": peer_peak / 2**20, "MB written": (peer_out / "samples.parquet").stat().st_size / 1e6}]
        for fmt in FORMATS:
            seconds, peak = median_run(["export", str(folder), "--format", fmt, "--force"], args.runs)
            written = sum(p.stat().st_size for p in (folder / "export").iterdir() if p.is_file())
            rows.append({"command": f"ptp export --format {fmt}", "wall s": seconds, "ratio": seconds / peer,
                         "peak MiB": peak / 2**20, "MB written": written / 1e6})
            for p in (folder / "export").iterdir():
                p.unlink()
    columns = {"command": "", "wall s": ".2f", "ratio": ".2f", "peak MiB": ".0f", "MB written": ".1f"}
    title = f"ptp export of a {args.waypoints}-waypoint UR5e motion at 500 Hz, median of {args.runs} runs"
    report("export", title, rows, columns, {"waypoints": args.waypoints}, args.json)


if __name__ == "__main__":
    main()
