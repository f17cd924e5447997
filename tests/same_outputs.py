"""Write every bundled job's parquet output, or compare two such folders table by table.

Usage: `python tests/same_outputs.py write DIR` (runs `ptp batch` on a copy of jobs/*.toml, which write to DIR/out/,
keeps that first run in DIR/first/, runs them again as a resume, and `ptp plan -m proposed -m reference -m continuous`
on jobs/table6.csv into DIR), then
`python tests/same_outputs.py compare REF NEW`: exit 1 on any table that differs.

The comparison is of ROWS, not files: in each folder, every table (segments, samples, verify, runs) is
read back by one glob (`segments*.parquet`, ...), whatever part files hold it, and sorted by source (the
rows of one source keep their order), so a change of how a batch groups inputs into part files compares
equal when the rows are; so are the runs rows each segments part records in its metadata. Timing columns
such as plan_seconds and planned_at are left out.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import polars as pl

from ptp_tui.dataset import RUNS_KEY

ROOT = Path(__file__).resolve().parents[1]
PTP = str(Path(sys.executable).with_name("ptp"))
ROOT_FILE = "root.txt"  # in a folder `write` wrote: the tree it ran from
TIMING = ("plan_seconds", "planned_at", "seconds", "started_at", "finished_at", "wall_seconds")


def write(out: Path) -> None:
    """Run every bundled job into out/out, copy what it wrote to out/first and run every job again (each input
    skipped, its runs rows read back from the parts), then plan Table 6 with three methods into out."""
    jobs = out / "jobs"
    shutil.copytree(ROOT / "jobs", jobs)
    (out / ROOT_FILE).write_text(str(ROOT))
    for job in sorted(jobs.glob("*.toml")):
        subprocess.run([PTP, "batch", str(job), "-w", "2"], check=False)
    shutil.copytree(out / "out", out / "first")
    for job in sorted(jobs.glob("*.toml")):
        subprocess.run([PTP, "batch", str(job), "-w", "2"], check=False, stdout=subprocess.DEVNULL)
    subprocess.run([PTP, "plan", str(ROOT / "jobs" / "table6.csv"), "-r", "paper6", "-c", "C",
                    "-m", "proposed", "-m", "reference", "-m", "continuous",
                    "-o", str(out / "plan_table6")], check=False, stdout=subprocess.DEVNULL)


TABLES = ("segments", "samples", "verify", "runs")


def untimed(folder: Path, table: str, root: str) -> pl.DataFrame:
    """Every row of `table` in `folder` (all its part files), sorted by source, without its timing columns, and
    `root` (the tree that wrote it: the robots' and Table 6's folder) as <root> in its names."""
    frame = pl.read_parquet(folder / f"{table}*.parquet").sort("source", maintain_order=True)
    names = [c for c, dtype in frame.schema.items() if dtype in (pl.String, pl.Categorical)]
    frame = frame.with_columns(pl.col(names).cast(pl.String).str.replace(root, "<root>", literal=True))
    return frame.drop([c for c in frame.columns if c in TIMING or c.endswith("_seconds_wall")])


def written_root(out: Path) -> str:
    """The tree `write` ran from (its paths stand in the outputs)."""
    return (out / ROOT_FILE).read_text()


def tables(root: Path) -> set[tuple[Path, str]]:
    """(folder relative to root, table) of every table written under root."""
    return {(p.parent.relative_to(root), t) for p in root.rglob("*.parquet") for t in TABLES if p.name.startswith(t)}


def part_runs(folder: Path, root: str) -> dict[str, list[dict]]:
    """The runs rows the segments parts of `folder` record in their metadata (dataset.RUNS_KEY), by source,
    without timing keys or null values (a key left out and a null say the same), `root` as <root>."""
    runs: dict[str, list[dict]] = {}
    for path in sorted(folder.glob("segments*.parquet")):
        recorded = json.loads(pl.read_parquet_metadata(path).get(RUNS_KEY, "{}").replace(root, "<root>"))
        for source, rows in recorded.items():
            runs[source] = [{k: v for k, v in r.items() if v is not None and k not in TIMING} for r in rows]
    return runs


def compare(ref: Path, new: Path) -> int:
    """Print every table that is missing or whose rows differ, and every folder whose parts record other runs
    rows; return the count."""
    ref_tables, new_tables = tables(ref), tables(new)
    ref_root, new_root = written_root(ref), written_root(new)
    bad = sorted(ref_tables ^ new_tables)
    for folder, table in bad:
        print(f"only in one folder: {folder / table}")
    for folder, table in sorted(ref_tables & new_tables):
        if not untimed(ref / folder, table, ref_root).equals(untimed(new / folder, table, new_root)):
            print(f"differs: {folder / table}")
            bad.append((folder, table))
        elif table == "segments" and part_runs(ref / folder, ref_root) != part_runs(new / folder, new_root):
            print(f"differs: the runs rows in the metadata of {folder / table}*.parquet")
            bad.append((folder, "metadata"))
    print(f"{len(ref_tables & new_tables)} tables compared, {len(bad)} differ or are missing")
    return len(bad)


if __name__ == "__main__":
    if sys.argv[1] == "write":
        write(Path(sys.argv[2]))
    else:
        sys.exit(1 if compare(Path(sys.argv[2]), Path(sys.argv[3])) else 0)
