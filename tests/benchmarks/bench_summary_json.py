"""`ptp plan --json` on 100,000 segments, this tree against a base commit: what the plan's summary costs as
frozen dataclasses (summaries.py) against the dicts before.

A whole process each (start-up, planning, the JSON of every segment on stdout), the base commit's package
unpacked with `git archive` and run by the same interpreter; farm-bench runs the two in turn and prints
the median wall time of each and their ratio (this tree / base) pair by pair.

    python tests/benchmarks/bench_summary_json.py [--base 5bddf59] [--runs 5] [--segments 100000]
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
JOINTS = "J1,J2,J3,J4,J5,J6"  # paper6's joints


def waypoints(path: Path, segments: int) -> None:
    """A seeded random walk of `segments` steps of up to 0.3 rad per joint, inside paper6's position limits."""
    rng = np.random.default_rng(14)
    q = np.clip(np.cumsum(rng.uniform(-0.3, 0.3, (segments + 1, 6)), axis=0), -2.5, 2.5)
    np.savetxt(path, q, delimiter=",", header=JOINTS, comments="", fmt="%.6f")


def command(package_root: Path, source: Path, out: Path) -> str:
    """`ptp plan SOURCE --json` on paper6 (its output to `out`) with the package found first under package_root."""
    run = f"import sys; sys.path.insert(0, {str(package_root)!r}); from ptp_tui.cli import main; main()"
    plan = shlex.join([sys.executable, "-c", run, "plan", str(source), "-r", "paper6", "-c", "C", "--json", "--no-verify"])
    return f"sh -c {shlex.quote(f'exec {plan} > {out}')}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="5bddf59", help="commit to compare with (before the summaries' dataclasses)")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--segments", type=int, default=100_000)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base, source = Path(tmp) / "base", Path(tmp) / "walk.csv"
        base.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.base, "ptp_tui", "robots"], check=True, capture_output=True)
        subprocess.run(["tar", "-x", "-C", str(base)], input=archive.stdout, check=True)
        waypoints(source, args.segments)
        print(f"== ptp plan --json, {args.segments:,} segments: this tree (A) vs {args.base} (B)", flush=True)
        new, old = command(ROOT, source, Path(tmp) / "a.json"), command(base, source, Path(tmp) / "b.json")
        subprocess.run(["farm-bench", "-n", str(args.runs), "--timeout", "900", "--vs", old, "--", *shlex.split(new)],
                       cwd=ROOT, check=False)
        same = (Path(tmp) / "a.json").read_bytes() == (Path(tmp) / "b.json").read_bytes()
        print(f"the two JSON documents are {'the same, byte for byte' if same else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
