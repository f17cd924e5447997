"""`ptp plan --torque-fastest` as a user runs it, against `--torque-safe` and the plain plan in the same run.

`ptp plan FILE -r ur5e MODE --rate 0 --out DIR` runs as one process (start-up, reading the CSV,
planning, fitting, verification, the text table and segments/verify.parquet included) on random
UR5e waypoints (uniform within the position limits, clipped to +-3 rad, coupled limits), for MODE
none, `--torque-safe` and `--torque-fastest`, interleaved in `--repeats` rounds; CPU seconds
(user + system) of each one's best round, and each mode's motion time read back from its
segments.parquet. Ratios: CPU and motion time of --torque-fastest over --torque-safe.

    python tests/benchmarks/bench_torque_fastest_cli.py [--repeats 3] [--json PATH]
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import polars as pl

from benchlib import report
from ptp_tui.robot import load_robot
from wholeprocess import ROOT, compile_bytecode, options, run

SIZES = (100, 1_000)
MODES = {"plain": [], "torque-safe": ["--torque-safe"], "torque-fastest": ["--torque-fastest"]}


def waypoints(n_segments: int) -> np.ndarray:
    """Random UR5e waypoints within its position limits, clipped to +-3 rad (as margin_study.py)."""
    low, high = load_robot("ur5e").position_limits
    rng = np.random.default_rng(n_segments)
    return rng.uniform(np.maximum(low, -3.0), np.minimum(high, 3.0), (n_segments + 1, 6))


def motion_time(out: Path) -> float:
    """The motion time a written plan holds (s): its last segment's end."""
    frame = pl.read_parquet(out / "segments.parquet")
    return float((frame["start_time"] + frame["duration"]).max())


def main() -> None:
    args = options(__doc__)
    compile_bytecode(ROOT)
    names = ",".join(load_robot("ur5e").joint_names)
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        tmp = Path(folder)
        for n in SIZES:
            csv = tmp / f"ur5e_{n}.csv"
            np.savetxt(csv, waypoints(n), delimiter=",", header=names, comments="", fmt="%.17g")
            runs: dict[str, list] = {mode: [] for mode in MODES}
            for _ in range(args.repeats):
                for mode, flags in MODES.items():
                    out = tmp / f"out_{n}_{mode}"
                    runs[mode].append(run(["plan", str(csv), "-r", "ur5e", "--accel", "coupled", "--rate", "0",
                                           "--out", str(out), *flags]))
            best = {mode: min(r, key=lambda x: x["cpu"]) for mode, r in runs.items()}
            times = {mode: motion_time(tmp / f"out_{n}_{mode}") for mode in MODES}
            rows.append({
                "segments": n, **{f"{m}_cpu_s": best[m]["cpu"] for m in MODES},
                **{f"{m}_motion_s": times[m] for m in MODES},
                "cpu_fastest_over_safe": best["torque-fastest"]["cpu"] / best["torque-safe"]["cpu"],
                "motion_fastest_over_safe": times["torque-fastest"] / times["torque-safe"],
            })
            print(rows[-1], flush=True)
    columns = {"segments": ",", **{f"{m}_cpu_s": ".2f" for m in MODES}, **{f"{m}_motion_s": ".2f" for m in MODES},
               "cpu_fastest_over_safe": ".2f", "motion_fastest_over_safe": ".3f"}
    title = f"ptp plan -r ur5e, whole process, by mode (CPU s, best of {args.repeats} interleaved rounds; motion s)"
    report("torque_fastest_cli", title, rows, columns, None, args.json)


if __name__ == "__main__":
    main()
