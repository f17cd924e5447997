"""The planning pipeline against the code before it: whole `ptp plan` processes, this tree vs a base commit.

The base commit's package and robots are unpacked with `git archive` into a temporary folder and run with the
same interpreter (first on sys.path), so only the package differs. farm-bench runs the two in turn and
prints the median wall time of each and their ratio (this tree / base) pair by pair.

    python tests/benchmarks/bench_pipeline.py [--base d7d0893] [--runs 5]
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASES = {
    "table6 three methods, paper6": ["jobs/table6.csv", "-r", "paper6", "-c", "C",
                                     "-m", "proposed", "-m", "reference", "-m", "continuous"],
    "table6 on ur5e, torque-safe": ["jobs/table6.csv", "-r", "ur5e", "--torque-safe"],
}


def command(package_root: Path, args: list[str], out: Path) -> str:
    """`ptp plan ARGS -o OUT` with the package found first under package_root."""
    run = f"import sys; sys.path.insert(0, {str(package_root)!r}); from ptp_tui.cli import main; main()"
    return shlex.join([sys.executable, "-c", run, "plan", *args, "-o", str(out), "--json"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="d7d0893", help="commit to compare with")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "base"
        base.mkdir()
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.base, "ptp_tui", "robots"], check=True, capture_output=True)
        subprocess.run(["tar", "-x", "-C", str(base)], input=archive.stdout, check=True)
        for name, case in CASES.items():
            print(f"== {name}: this tree (A) vs {args.base} (B)", flush=True)
            new, old = command(ROOT, case, Path(tmp) / "a"), command(base, case, Path(tmp) / "b")
            subprocess.run(["farm-bench", "-n", str(args.runs), "--timeout", "600", "--vs", old, "--",
                            *shlex.split(new)], cwd=ROOT, check=False)


if __name__ == "__main__":
    main()
