"""`ptp plan` at real size, whole process: random 6-DOF segments against ruckig's Python loop.

`ptp plan FILE -r paper6 --rate 0 --no-verify --out DIR` runs as one process (start-up, reading
the CSV, planning, the text table and segments.parquet included) on 20,000 and 200,000 random
segments (benchlib.random_path, paper6's configuration C limits); ruckig plans the same segments
under the same limits in a Python loop (inputs built and `Ruckig.calculate` called once per
segment), in this process, its start-up not counted. Also a verified plan (2,000 segments, every
limit checked along the motion) and, for each size that finishes in reasonable time, the same
command on an earlier commit (`--baseline`, default main) in the same run. Both codes run
compiled to bytecode, as installed. Each round runs this checkout, the baseline and ruckig once
(`--repeats` rounds, interleaved, so that a busy spell of a shared machine falls on all three);
CPU seconds (user + system) of each one's best round; the ratio is ptp_tui / ruckig (< 1: ptp_tui
is faster), and the paired ratio the median of the rounds' own ratios (a busy spell moves it less).

    python tests/benchmarks/bench_plan_scale.py [--repeats 3] [--baseline REF] [--json PATH]
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from benchlib import ROOT, ruckig_durations, ruckig_inputs, random_path, report
from ptp_tui.robot import load_robot
from ptp_tui.limits import tabulated_limits
from wholeprocess import checkout, compile_bytecode, options, run

SIZES = (20_000, 200_000)
VERIFIED = 2_000  # segments of the verified plan (1 kHz checks of ~2,500 s of motion)
BASELINE_UP_TO = 200_000  # segments the baseline is run on (commits before f4dcddd are quadratic beyond 20,000)


def ruckig_seconds(points: np.ndarray) -> float:
    """CPU seconds of ruckig's Python loop over the segments of `points` under paper6's configuration C."""
    limits = tabulated_limits(load_robot("paper6"), None, len(points) - 1)
    start = time.process_time()
    ruckig_durations(ruckig_inputs(points[:-1], points[1:], limits))
    return time.process_time() - start


def megabytes(path: Path) -> float:
    """The size of a written file in MB (10^6 bytes)."""
    return path.stat().st_size / 1e6


def main() -> None:
    args = options(__doc__)
    rows = []
    compile_bytecode(ROOT)
    with tempfile.TemporaryDirectory() as folder, checkout(args.baseline) as old:
        tmp = Path(folder)
        for n in (*SIZES, VERIFIED):
            verified = n == VERIFIED
            points = random_path(np.random.default_rng(n), n)
            csv = tmp / f"random_{n}.csv"
            np.savetxt(csv, points, delimiter=",", header="J1,J2,J3,J4,J5,J6", comments="", fmt="%.17g")
            command = ["plan", str(csv), "-r", "paper6", "--rate", "0", "--out", str(tmp / f"out_{n}")]
            command += [] if verified else ["--no-verify"]
            news, bases, peers, size, base_size = [], [], [], None, None
            for _ in range(args.repeats):
                news.append(run(command))
                size = megabytes(tmp / f"out_{n}" / "segments.parquet")
                if n <= BASELINE_UP_TO:
                    bases.append(run(command, old))
                    base_size = megabytes(tmp / f"out_{n}" / "segments.parquet")
                peers.append(ruckig_seconds(points))
            new = min(news, key=lambda r: r["cpu"])
            base = min(bases, key=lambda r: r["cpu"]) if bases else None
            peer = min(peers)
            rows.append({
                "command": "plan, verified" if verified else "plan --no-verify", "segments": n,
                "ptp_tui_cpu_s": new["cpu"], "ptp_tui_wall_s": new["wall"], "peak_rss_mib": new["rss_mib"],
                "segments_mb": size, "baseline_segments_mb": base_size,
                "ruckig_loop_cpu_s": peer, "ratio_to_ruckig": new["cpu"] / peer,
                "paired_ratio": float(np.median([r["cpu"] / p for r, p in zip(news, peers)])),
                "baseline_cpu_s": base["cpu"] if base else None,
                "speed-up": base["cpu"] / new["cpu"] if base else None,
            })
            print(rows[-1], flush=True)
    columns = {"command": "", "segments": ",", "ptp_tui_cpu_s": ".2f", "ptp_tui_wall_s": ".2f", "peak_rss_mib": ".0f",
               "segments_mb": ".1f", "baseline_segments_mb": ".1f",
               "ruckig_loop_cpu_s": ".2f", "ratio_to_ruckig": ".2f", "paired_ratio": ".2f", "baseline_cpu_s": ".2f",
               "speed-up": ".1f"}
    title = f"ptp plan, whole process, against ruckig's Python loop and {args.baseline} (CPU s, best of {args.repeats} interleaved rounds)"
    report("plan_scale", title, rows, columns, {"baseline": args.baseline}, args.json)


if __name__ == "__main__":
    main()
