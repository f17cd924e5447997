"""What the tests share: running `ptp` as cron does and on a pseudo-terminal, waiting for the TUI to settle,
and the test robot folders with variants of them."""

import os
import pty
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


# ---- `ptp` as cron runs it: no terminal, no HOME, a minimal PATH, LANG=C, stdin closed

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


# ---- `ptp` with its stderr on a pseudo-terminal, as a person at a terminal sees it

def on_a_pty(*args: str | Path, cwd: Path) -> tuple[int, str]:
    """Exit code and everything drawn on the terminal by `ptp ARGS` (stderr on a pty, 120 columns)."""
    leader, follower = pty.openpty()
    env = {**os.environ, "COLUMNS": "120"}
    proc = subprocess.Popen([sys.executable, "-m", "ptp_tui", *map(str, args)], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=follower, env=env, text=True)
    os.close(follower)
    drawn = []
    while True:  # read as it comes, or the bar fills the terminal's buffer and the command waits
        try:
            data = os.read(leader, 65536)
        except OSError:  # the other end closed
            break
        if not data:
            break
        drawn.append(data)
    proc.wait(timeout=120)
    os.close(leader)
    return proc.returncode, b"".join(drawn).decode(errors="replace")


# ---- the TUI tests: waiting until the app's workers and the screen have settled

async def settle(app, pilot) -> None:
    """Let every worker (verification, planning, comparison, re-plans in child processes) finish and the
    screen catch up; a finished worker may start the next, hence the rounds."""
    for _ in range(3):
        await app.workers.wait_for_complete()
        await pilot.pause()


# ---- test robot folders under tests/data/robots, and variants of them in a temporary folder

ROBOTS = ROOT / "tests" / "data" / "robots"
TABLE6 = ROOT / "jobs" / "table6.csv"
BUNDLED = ("puma560", "ur5e")


def variant(tmp_path: Path, base: str, changes: dict[str, str], urdf: str | None = None) -> Path:
    """A copy of test robot `base` with text replacements in its sheet (each must occur) and optionally its URDF."""
    source = ROBOTS / base
    folder = tmp_path / f"{base}_variant"
    folder.mkdir()
    sheet = (source / "robot.toml").read_text()
    for old, new in changes.items():
        assert old in sheet, old
        sheet = sheet.replace(old, new)
    (folder / "robot.toml").write_text(sheet)
    for f in source.glob("*.urdf"):
        (folder / f.name).write_text(f.read_text() if urdf is None else urdf)
    return folder
