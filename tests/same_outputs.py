"""Write every bundled job's parquet output, or compare two such folders table by table.

Usage: `python tests/same_outputs.py write DIR` (runs `ptp batch` on a copy of jobs/*.toml, which write to DIR/out/, and
`ptp plan -m proposed -m reference -m continuous` on jobs/table6.csv into DIR), then
`python tests/same_outputs.py compare REF NEW`: exit 1 on any table that differs.

The comparison is of ROWS, not files: in each folder, every table (segments, samples, verify, runs) is
read back by one glob (`segments*.parquet`, ...), whatever part files hold it, and sorted by source (the
rows of one source keep their order), so a change of how a batch groups inputs into part files compares
equal when the rows are. Timing columns such as plan_seconds and planned_at are left out.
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


TABLES = ("segments", "samples", "verify", "runs")


def untimed(folder: Path, table: str) -> pl.DataFrame:
    """Every row of `table` in `folder` (all its part files), sorted by source, without its timing columns."""
    frame = pl.read_parquet(folder / f"{table}*.parquet").sort("source", maintain_order=True)
    return frame.drop([c for c in frame.columns if c in TIMING or c.endswith("_seconds_wall")])


def tables(root: Path) -> set[tuple[Path, str]]:
    """(folder relative to root, table) of every table written under root."""
    return {(p.parent.relative_to(root), t) for p in root.rglob("*.parquet") for t in TABLES if p.name.startswith(t)}


def compare(ref: Path, new: Path) -> int:
    """Print every table that is missing or whose rows differ; return the count."""
    ref_tables, new_tables = tables(ref), tables(new)
    bad = sorted(ref_tables ^ new_tables)
    for folder, table in bad:
        print(f"only in one folder: {folder / table}")
    for folder, table in sorted(ref_tables & new_tables):
        if not untimed(ref / folder, table).equals(untimed(new / folder, table)):
            print(f"differs: {folder / table}")
            bad.append((folder, table))
    print(f"{len(ref_tables & new_tables)} tables compared, {len(bad)} differ or are missing")
    return len(bad)


if __name__ == "__main__":
    if sys.argv[1] == "write":
        write(Path(sys.argv[2]))
    else:
        sys.exit(1 if compare(Path(sys.argv[2]), Path(sys.argv[3])) else 0)
