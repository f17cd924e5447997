"""`ptp plan` verified, with 1 kHz samples written, at real size: time linear in the motion, memory flat.

`ptp plan FILE -r paper6 --config C --out DIR` (the defaults: verify on, samples at 1 kHz) runs as one process
under /usr/bin/time -v (start-up, reading, planning, verification, samples.parquet and the table included) on
1,000, 10,000 and 100,000 random 6-DOF segments (benchlib.random_path, about 1.25 s of motion each). Printed per
size: CPU and wall seconds, peak RSS, the samples file's size, CPU per segment over the smallest size's (1.0:
linear) and peak RSS over the smallest size's (1.0: flat). The same command on an earlier commit (`--baseline`,
default main) runs in the same run at the sizes it accepts (it refused samples beyond 1e7 rows, about 1,300 of
these segments, and verification beyond about 3,400), each round interleaved with this checkout's.

    python tests/benchmarks/bench_plan_verified.py [--repeats 1] [--baseline REF] [--json PATH]
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchlib import ROOT, random_path, report
from wholeprocess import FROM, checkout, compile_bytecode, options

SIZES = (1_000, 10_000, 100_000)
BASELINE_UP_TO = 1_000  # segments the baseline can write samples of


def timed(args: list[str], code: Path | None = None) -> dict[str, float]:
    """CPU and wall seconds and peak RSS (MiB, /usr/bin/time -v) of `python -m ptp_tui ARGS` as one process."""
    python = [sys.executable, *(["-c", FROM.format(code=str(code))] if code else ["-m", "ptp_tui"])]
    start = time.perf_counter()
    proc = subprocess.run(["/usr/bin/time", "-v", *python, *args], cwd=ROOT, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - start
    if "internal error" in proc.stderr or "Exit status: 2" in proc.stderr:
        raise SystemExit(f"ptp {' '.join(args)} failed: {proc.stderr}")

    def field(name: str) -> float:
        return float(re.search(rf"{name}: ([\d.]+)", proc.stderr).group(1))

    return {"cpu": field("User time \\(seconds\\)") + field("System time \\(seconds\\)"), "wall": wall,
            "rss_mib": field("Maximum resident set size \\(kbytes\\)") / 1024}


def measure(n: int, tmp: Path, old: Path, repeats: int, first: dict | None) -> dict:
    """One size's row: the best of `repeats` rounds of this checkout and, where it can, of the baseline `old`."""
    csv, out = tmp / f"random_{n}.csv", tmp / "out"
    np.savetxt(csv, random_path(np.random.default_rng(n), n), delimiter=",", header="J1,J2,J3,J4,J5,J6",
               comments="", fmt="%.17g")
    command = ["plan", str(csv), "-r", "paper6", "--config", "C", "--out", str(out)]
    news, bases = [], []
    for _ in range(repeats):
        news.append(timed(command))
        size = (out / "samples.parquet").stat().st_size / 1e6
        if n <= BASELINE_UP_TO:
            bases.append(timed(command, old))
    for path in out.glob("*.parquet"):
        path.unlink()  # 100,000 segments write 14 GB of samples
    new = min(news, key=lambda r: r["cpu"])
    base = min(bases, key=lambda r: r["cpu"]) if bases else None
    return {
        "segments": n, "cpu_s": new["cpu"], "wall_s": new["wall"], "peak_rss_mib": new["rss_mib"], "samples_mb": size,
        "cpu_per_segment_ratio": new["cpu"] / n / (first["cpu_s"] / first["segments"]) if first else 1.0,
        "rss_ratio": new["rss_mib"] / first["peak_rss_mib"] if first else 1.0,
        "baseline_cpu_s": base["cpu"] if base else None, "baseline_rss_mib": base["rss_mib"] if base else None,
        "speed-up": base["cpu"] / new["cpu"] if base else None,
    }


def main() -> None:
    args = options(__doc__)
    compile_bytecode(ROOT)
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as folder, checkout(args.baseline) as old:
        for n in SIZES:
            rows.append(measure(n, Path(folder), old, args.repeats, rows[0] if rows else None))
            print(rows[-1], flush=True)
    columns = {"segments": ",", "cpu_s": ".1f", "wall_s": ".1f", "peak_rss_mib": ".0f", "samples_mb": ".0f",
               "cpu_per_segment_ratio": ".2f", "rss_ratio": ".2f", "baseline_cpu_s": ".1f",
               "baseline_rss_mib": ".0f", "speed-up": ".2f"}
    title = f"ptp plan verified with 1 kHz samples, whole process, against {args.baseline} (best of {args.repeats})"
    report("plan_verified", title, rows, columns, {"baseline": args.baseline}, args.json)


if __name__ == "__main__":
    main()
