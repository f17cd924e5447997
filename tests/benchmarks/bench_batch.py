"""End to end: `ptp batch` over 1,000 and 10,000 generated UR5e waypoint files, as a cron job would run it.

Each input is a CSV of 5 to 20 random UR5e configurations (the ranges of jobs/generate.py),
generated into a temporary folder. `ptp batch` runs as a child process with coupled
accelerations, both methods by default, samples at --rate Hz and verification on (the job
default), with --workers processes. Measured: wall time, inputs per second, sample rows
per second (rows of every samples-*.parquet, read back with polars), inputs that failed
(runs.parquet: a plan beyond rated torque fails verification), peak RSS of the whole
process tree (sampled every 20 ms from /proc: the parent plus its workers) and of its
largest process (os.wait4), and bytes written.

    python tests/benchmarks/bench_batch.py [--inputs 1000 10000] [--workers 2] [--rate 100] [--no-verify] [--json PATH]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import polars as pl

from benchlib import UR5E_HIGH, UR5E_LOW, report

PTP = str(Path(sys.executable).with_name("ptp"))
SEED = 17
POINTS = (5, 20)  # fewest and most waypoints per file
NAMES = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
POLL = 0.02  # s between RSS samples
PAGE = os.sysconf("SC_PAGE_SIZE")


def generate(folder: Path, count: int) -> None:
    """`count` waypoint files of random UR5e configurations (rad) in `folder`."""
    rng = np.random.default_rng(SEED)
    folder.mkdir(parents=True)
    header = ",".join(NAMES)
    for k in range(count):
        q = rng.uniform(UR5E_LOW, UR5E_HIGH, (int(rng.integers(POINTS[0], POINTS[1] + 1)), 6))
        rows = "\n".join(",".join(f"{x:.6f}" for x in row) for row in q)
        (folder / f"wp{k:05d}.csv").write_text(f"{header}\n{rows}\n", encoding="utf-8")


def tree_rss(root: int) -> int:
    """Resident bytes of `root` and every process descended from it, now."""
    parents: dict[int, int] = {}
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                stat = Path(f"/proc/{entry.name}/stat").read_text()
                parents[int(entry.name)] = int(stat.rsplit(")", 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
    tree, grew = {root}, True
    while grew:
        more = {pid for pid, ppid in parents.items() if ppid in tree} - tree
        tree |= more
        grew = bool(more)
    total = 0
    for pid in tree:
        try:
            total += int(Path(f"/proc/{pid}/statm").read_text().split()[1]) * PAGE
        except (OSError, ValueError, IndexError):
            continue
    return total


def run_batch(inputs: Path, out: Path, workers: int, rate: float, verify: bool, methods: list[str]) -> dict:
    """Run `ptp batch` once and measure it; it must succeed."""
    argv = [PTP, "batch", str(inputs / "*.csv"), "--robot", "ur5e", "--accel", "coupled", "--rate", str(rate),
            "--verify" if verify else "--no-verify", "--workers", str(workers), "--out", str(out)]
    for m in methods:
        argv += ["--method", m]
    peak = [0]
    start = time.perf_counter()
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    done = threading.Event()

    def watch() -> None:
        while not done.wait(POLL):
            peak[0] = max(peak[0], tree_rss(child.pid))

    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    done.set()
    watcher.join()
    code = os.waitstatus_to_exitcode(status)
    if code not in (0, 1):  # 1: some inputs failed, which runs.parquet records
        raise SystemExit(f"{' '.join(argv)} exited with {code}")
    runs = pl.read_parquet(out / "runs.parquet")
    failed = runs.filter(pl.col("status") == "error")
    files = [p for p in out.rglob("*") if p.is_file()]
    samples = [p for p in files if p.name.startswith("samples-")]
    rows = pl.scan_parquet(samples).select(pl.len()).collect().item() if samples else 0
    return {"seconds": seconds, "peak_rss_tree": peak[0], "peak_rss_process": usage.ru_maxrss * 1024,
            "bytes": sum(p.stat().st_size for p in files), "files": len(files), "sample_rows": rows,
            "failed_inputs": failed["source"].n_unique(), "first_error": failed["error"][0] if failed.height else None}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, nargs="+", default=[1_000, 10_000], help="numbers of waypoint files")
    parser.add_argument("--workers", type=int, default=os.cpu_count(), help="ptp batch --workers")
    parser.add_argument("--rate", type=float, default=100.0, help="ptp batch --rate, Hz")
    parser.add_argument("--method", action="append", help="methods (default: proposed and reference)")
    parser.add_argument("--no-verify", dest="verify", action="store_false", help="plan without verification")
    parser.add_argument("--json", help="write the table here (default: results/batch.json)")
    args = parser.parse_args()
    methods = args.method or ["proposed", "reference"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for count in args.inputs:
            inputs = Path(tmp) / f"in{count}"
            generate(inputs, count)
            m = run_batch(inputs, Path(tmp) / f"out{count}", args.workers, args.rate, args.verify, methods)
            rows.append({"inputs": count, "workers": args.workers, "wall_s": m["seconds"],
                         "inputs_per_s": count / m["seconds"], "sample_rows": m["sample_rows"],
                         "sample_rows_per_s": m["sample_rows"] / m["seconds"],
                         "peak_rss_tree_mib": m["peak_rss_tree"] / 2**20,
                         "peak_rss_process_mib": m["peak_rss_process"] / 2**20,
                         "written_mib": m["bytes"] / 2**20, "files": m["files"], "failed": m["failed_inputs"],
                         "first_error": m["first_error"]})
    columns = {"inputs": ",d", "workers": "d", "wall_s": ".1f", "inputs_per_s": ".1f", "sample_rows": ",d",
               "sample_rows_per_s": ",.0f", "peak_rss_tree_mib": ".0f", "peak_rss_process_mib": ".0f",
               "written_mib": ".0f", "files": ",d", "failed": ",d"}
    largest = max(rows, key=lambda r: r["inputs"])
    extra = {"seed": SEED, "robot": "ur5e", "accel": "coupled", "methods": methods, "rate": args.rate,
             "verify": args.verify, "target": "peak RSS of a 10,000-file batch < 1 GiB",
             "met": largest["inputs"] >= 10_000 and largest["peak_rss_tree_mib"] < 1024}
    report("batch", f"ptp batch end to end: UR5e, coupled, {', '.join(methods)}, {args.rate:g} Hz samples, "
           f"{'verified' if args.verify else 'not verified'}", rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
