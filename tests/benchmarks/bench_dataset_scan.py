"""One glob over a 10,000-input batch folder: this checkout's part files against the layout of an earlier commit.

Builds two batch folders of the same generated UR5e inputs (bench_batch.generate; no verification,
no samples, so the build is quick): one with this checkout's `ptp batch`, one with the code of
--baseline (git archive, as wholeprocess.py runs it). Then times, whole-process with farm-bench
(pair by pair, the earlier layout as B), a fresh `python` reading every row and column of
`segments*.parquet` and of `runs*.parquet` by one glob with polars (`pl.scan_parquet(glob).collect()`),
and with DuckDB if it is installed: copied into a table (`CREATE TABLE t AS SELECT * FROM read_parquet(glob)`)
and scanned (every value of every column hashed in one query). Prints the file
counts, the build times, and farm-bench's figures with the ratio A/B.

    python tests/benchmarks/bench_dataset_scan.py [--inputs 10000] [--baseline 5bddf59] [--runs 5]
"""

from __future__ import annotations

import argparse
import importlib.util
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_batch import generate
from wholeprocess import FROM, checkout

READERS = {  # each reads every row and column of the files its one glob (argv[1]) names
    "polars": "import sys, polars as pl; print(pl.scan_parquet(sys.argv[1]).collect().height)",
    "duckdb": "import sys, duckdb; duckdb.execute('CREATE TABLE t AS SELECT * FROM read_parquet(?)', sys.argv[1:]); "
              "print(duckdb.sql('SELECT count(*) FROM t').fetchall())",
    # the same rows read and every value of every column hashed in one query, without copying them into
    # DuckDB's own table format (what CREATE TABLE spends most of its time on)
    "duckdb-scan": "import sys, duckdb; t = f'read_parquet({sys.argv[1]!r})'; "
                   "cols = [r[0] for r in duckdb.sql(f'DESCRIBE SELECT * FROM {t}').fetchall()]; "
                   "print(duckdb.sql('SELECT count(*), ' + ', '.join(f'bit_xor(hash(\"{c}\"))' for c in cols) "
                   "+ f' FROM {t}').fetchall()[0][0])",
}
TABLES = ("segments", "runs")


def build(inputs: Path, out: Path, code: Path | None) -> float:
    """Wall seconds of `ptp batch` writing `out` from `inputs` (this checkout's code, or the one in `code`)."""
    head = [sys.executable, *(["-c", FROM.format(code=str(code))] if code else ["-m", "ptp_tui"])]
    args = ["batch", str(inputs / "*.csv"), "-r", "ur5e", "--no-verify", "--rate", "0", "--workers", "2",
            "--out", str(out)]
    start = time.perf_counter()
    subprocess.run([*head, *args], capture_output=True, check=True)
    return time.perf_counter() - start


def compare(new: Path, old: Path, runs: int, readers: list[str]) -> None:
    """farm-bench, table by table and reader by reader: this layout (A) against the earlier one (B)."""
    for table in TABLES:
        for reader in readers:
            a, b = ([sys.executable, "-c", READERS[reader], str(folder / f"{table}*.parquet")] for folder in (new, old))
            print(f"\n{reader}, every row of {table}*.parquet: A = this checkout's layout, B = the earlier one", flush=True)
            subprocess.run(["farm-bench", "-n", str(runs), "--warmup", "1", "--timeout", "900",
                            "--vs", shlex.join(b), "--", *a], check=False)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, default=10_000)
    parser.add_argument("--baseline", default="5bddf59", help="git ref of the earlier layout (one file per input)")
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="ptp-scan-") as tmp, checkout(args.baseline) as code:
        inputs, new, old = Path(tmp) / "in", Path(tmp) / "new", Path(tmp) / "old"
        generate(inputs, args.inputs)
        for name, folder, source in (("this checkout", new, None), (args.baseline, old, code)):
            seconds = build(inputs, folder, source)
            files = len(list(folder.glob("*.parquet")))
            print(f"{name}: {args.inputs} inputs in {files} parquet files, written in {seconds:.1f} s", flush=True)
        readers = ["polars", "duckdb", "duckdb-scan"] if importlib.util.find_spec("duckdb") else ["polars"]
        if len(readers) == 1:
            print("DuckDB is not installed: polars only")
        compare(new, old, args.runs, readers)


if __name__ == "__main__":
    main()
