"""Write every bundled job's parquet output, or compare two such folders table by table.

Usage: `python tests/same_outputs.py write DIR` (runs `ptp batch` on a copy of jobs/*.toml, which write to DIR/out/, and
`ptp plan -m proposed -m reference -m continuous` on jobs/table6.csv into DIR), then
`python tests/same_outputs.py compare REF NEW`: exit 1 on any table that differs
(timing columns such as plan_seconds and planned_at are left out of the comparison).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import polars as pl

ROOT = Path(__file__).resolve().parents[1]
PTP = str(Path(sys.executable).with_name("ptp"))
TIMING = ("plan_seconds", "planned_at", "seconds", "started_at", "finished_at", "wall_seconds")


def write(out: Path) -> None:
    """Run every bundled job and the three-method plan of Table 6 into out."""
    jobs = out / "jobs"
    shutil.copytree(ROOT / "jobs", jobs)
    for job in sorted(jobs.glob("*.toml")):
        subprocess.run([PTP, "batch", str(job), "-w", "2"], check=False)
    subprocess.run([PTP, "plan", str(ROOT / "jobs" / "table6.csv"), "-r", "paper6", "-c", "C",
                    "-m", "proposed", "-m", "reference", "-m", "continuous",
                    "-o", str(out / "plan_table6")], check=False, stdout=subprocess.DEVNULL)


def untimed(path: Path) -> pl.DataFrame:
    """The table at path without its timing columns."""
    frame = pl.read_parquet(path)
    return frame.drop([c for c in frame.columns if c in TIMING or c.endswith("_seconds_wall")])


def compare(ref: Path, new: Path) -> int:
    """Print every parquet table that is missing or differs; return the count."""
    ref_files = {p.relative_to(ref) for p in ref.rglob("*.parquet")}
    new_files = {p.relative_to(new) for p in new.rglob("*.parquet")}
    bad = sorted(ref_files ^ new_files)
    for name in bad:
        print(f"only in one folder: {name}")
    for name in sorted(ref_files & new_files):
        if not untimed(ref / name).equals(untimed(new / name)):
            print(f"differs: {name}")
            bad.append(name)
    print(f"{len(ref_files & new_files)} tables compared, {len(bad)} differ or are missing")
    return len(bad)


if __name__ == "__main__":
    if sys.argv[1] == "write":
        write(Path(sys.argv[2]))
    else:
        sys.exit(1 if compare(Path(sys.argv[2]), Path(sys.argv[3])) else 0)
