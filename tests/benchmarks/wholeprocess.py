"""Whole-process timing of `ptp` commands, for this checkout and for an earlier commit in the same run."""

from __future__ import annotations

import argparse
import contextlib
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path
from typing import Iterator

from benchlib import ROOT


# ptp from another folder: the editable install's import hook would find this checkout's ptp_tui first
FROM = (
    "import sys; sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in repr(f)]; "
    "sys.path.insert(0, {code!r}); sys.argv = ['ptp', *sys.argv[1:]]; from ptp_tui.cli import main; main()"
)


def run(args: list[str], code: Path | None = None, cwd: Path = ROOT) -> dict[str, float]:
    """CPU (user + system) and wall seconds and peak RSS (MiB) of `python -m ptp_tui ARGS` as one process,
    start-up and output included; `code` is a folder whose ptp_tui is run instead of this checkout's."""
    start = time.perf_counter()
    with tempfile.TemporaryFile() as log:  # not a pipe: a batch's log of thousands of lines would fill it and block
        child = subprocess.Popen([sys.executable, *(["-c", FROM.format(code=str(code))] if code else ["-m", "ptp_tui"]),
                                  *args], stdout=subprocess.DEVNULL, stderr=log, cwd=cwd)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
        log.seek(0)
        error = log.read().decode()
    if os.waitstatus_to_exitcode(status) not in (0, 1) or "internal error" in error:
        raise SystemExit(f"ptp {' '.join(args)} failed: {error}")
    return {"cpu": usage.ru_utime + usage.ru_stime, "wall": wall, "rss_mib": usage.ru_maxrss / 1024}


def best(args: list[str], repeats: int, code: Path | None = None) -> dict[str, float]:
    """The run of least CPU time among `repeats` (other work on a shared machine only adds to it)."""
    return min((run(args, code) for _ in range(repeats)), key=lambda r: r["cpu"])


def compile_bytecode(code: Path) -> None:
    """Compile `code`/ptp_tui to bytecode, as installing a package does: a run then loads it instead of
    compiling every module again (which PYTHONDONTWRITEBYTECODE, set on this machine, would make it do)."""
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(code / "ptp_tui")], check=True, stdout=subprocess.DEVNULL)


@contextlib.contextmanager
def checkout(ref: str) -> Iterator[Path]:
    """The files of commit `ref` (git archive), compiled, in a temporary folder, removed afterwards."""
    with tempfile.TemporaryDirectory(prefix="ptp-baseline-") as folder:
        archive = Path(folder) / "code.tar"
        with open(archive, "wb") as out:
            subprocess.run(["git", "archive", ref], cwd=ROOT, stdout=out, check=True)
        with tarfile.open(archive) as tar:
            tar.extractall(folder, filter="data")
        compile_bytecode(Path(folder))
        yield Path(folder)


def options(doc: str) -> argparse.Namespace:
    """--repeats, --baseline (a git ref, default main) and --json of a whole-process benchmark."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--baseline", default="main", help="git ref of the code to compare with")
    parser.add_argument("--json", default=None)
    return parser.parse_args()
