"""Run `ptp` with its stderr on a pseudo-terminal, as a person at a terminal sees it."""

import os
import pty
import subprocess
import sys
from pathlib import Path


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
