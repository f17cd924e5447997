"""Your own robot: what locking a gripper and checking a sheet cost, as whole-process wall times.

On the generated 7-DOF arm of tests/urdfgen.py (after `ptp robot init`), each pair of commands
runs in turn, A B A B ..., so the ratio A / B of their medians is taken in the same run:

- `ptp limits` with the two-finger gripper locked against the same arm without a gripper
  (the cost of reading the URDF's joints and inertias and reducing the model);
- `ptp robot check` against `ptp limits` (the cost of the gravity sweep over 4097 configurations);
- `ptp plan` of a 200-waypoint file on the arm with its gripper locked against the arm without one.

    python tests/benchmarks/bench_own_robot.py [--runs 7] [--json PATH]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchlib import ROOT, report

sys.path.insert(0, str(ROOT / "tests"))
from urdfgen import ARM7, write_arm7  # noqa: E402  (a test helper, beside the benchmarks)

PTP = str(Path(sys.executable).with_name("ptp"))


def wall(args: list[str], cwd: Path) -> float:
    """Seconds of one run of `ptp args`, which must succeed."""
    start = time.perf_counter()
    done = subprocess.run([PTP, *args], capture_output=True, text=True, cwd=cwd)
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"ptp {' '.join(args)} failed: {done.stderr}")
    return seconds


def pair(a: list[str], b: list[str], cwd: Path, runs: int) -> dict[str, float]:
    """Median wall times of A and B, run in turn after one warm-up each, and their ratio."""
    wall(a, cwd), wall(b, cwd)
    times = [(wall(a, cwd), wall(b, cwd)) for _ in range(runs)]
    median_a, median_b = (statistics.median(t[k] for t in times) for k in (0, 1))
    return {"a_s": median_a, "b_s": median_b, "ratio": median_a / median_b}


def robots(work: Path) -> None:
    """robots/gen7 (gripper locked) and robots/bare7 (no gripper), both written by `ptp robot init`."""
    for name, gripper in (("gen7", True), ("bare7", False)):
        urdf = write_arm7(work / "src" / name, gripper=gripper)
        subprocess.run([PTP, "robot", "init", str(urdf), "--out", f"robots/{name}"], check=True, cwd=work,
                       capture_output=True)


def waypoints(path: Path, rows: int) -> None:
    """Random waypoints inside the arm's limits (the continuous base over two turns)."""
    rng = np.random.default_rng(1)
    low = np.array([-2 * np.pi if row[3] is None else row[3] for row in ARM7])
    high = np.array([2 * np.pi if row[4] is None else row[4] for row in ARM7])
    points = rng.uniform(0.9 * low, 0.9 * high, (rows, len(ARM7)))
    text = ",".join(row[0] for row in ARM7) + "\n" + "\n".join(",".join(f"{x:.6f}" for x in p) for p in points)
    path.write_text(text + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--json", default=None)
    options = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        robots(work)
        waypoints(work / "wp.csv", 200)
        plan = ["plan", "wp.csv", "--rate", "0", "--no-verify", "-r"]
        cases = {
            "limits: gripper locked / no gripper": (["limits", "gen7"], ["limits", "bare7"]),
            "robot check / limits (gripper locked)": (["robot", "check", "gen7"], ["limits", "gen7"]),
            "plan 200 waypoints: gripper locked / no gripper": ([*plan, "gen7"], [*plan, "bare7"]),
        }
        rows = [{"case": name, **pair(a, b, work, options.runs)} for name, (a, b) in cases.items()]
    columns = {"case": "", "a_s": ".3f", "b_s": ".3f", "ratio": ".3f"}
    report("own_robot", f"Your own robot: median whole-process wall time of A and B (s), {options.runs} runs each",
           rows, columns, path=options.json)


if __name__ == "__main__":
    main()
