"""Run `ptp` as cron does: no terminal, no HOME, a minimal PATH, LANG=C, stdin closed."""

import subprocess
import sys
from pathlib import Path

import numpy as np

CRON_ENV = {"PATH": "/usr/bin:/bin", "HOME": "", "LANG": "C"}
HEADER = "J1,J2,J3,J4,J5,J6"


def cron_args(*args: str | Path) -> list[str]:
    return [sys.executable, "-m", "ptp_tui", *map(str, args)]


def cron(*args: str | Path, cwd: Path, prefix: str = "") -> subprocess.CompletedProcess:
    """`ptp ARGS` under cron's environment (with `prefix` Python run first, to inject a fault)."""
    command = cron_args(*args) if not prefix else [
        sys.executable, "-c", prefix + "\nfrom ptp_tui.cli import main\nimport sys\nsys.argv = ['ptp', *sys.argv[1:]]\nmain()",
        *map(str, args),
    ]
    return subprocess.run(
        command, cwd=cwd, env=CRON_ENV, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=300
    )


def one_error_line(proc: subprocess.CompletedProcess, code: int, text: str) -> str:
    """The one `error:` line of a refused command, checked for its exit code and text."""
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error:")]
    assert proc.returncode == code, proc.stderr
    assert len(errors) == 1 and text in errors[0], proc.stderr
    assert "Traceback" not in proc.stderr and "Warning" not in proc.stderr
    return errors[0]


def write_inputs(folder: Path, names: list[str], seed: int = 0, rows: tuple[int, int] = (3, 7)) -> None:
    """Random paper6 waypoint files."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    for name in names:
        q = rng.uniform(-2.0, 2.0, (int(rng.integers(*rows)), 6))
        np.savetxt(folder / name, q, delimiter=",", header=HEADER, comments="", fmt="%.6f")


def held_sources(out: Path) -> set[str]:
    """The inputs whose segments a batch folder holds, as its parts' metadata lists them (the whole inputs)."""
    from ptp_tui.dataset import held

    return {source for path in out.glob("segments-*.parquet") for source in held(path)}


def digests(folder: Path) -> dict[str, bytes]:
    """Every file of a folder (no dot-files) with its bytes."""
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if not p.name.startswith(".")}
