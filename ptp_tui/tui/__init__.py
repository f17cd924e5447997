"""The terminal UI (`ptp tui`): a Textual app over a session of planned or written trajectories."""

import sys


def has_terminal() -> bool:
    """Whether stdin and stdout are a terminal: without one (a pipe, cron) the UI cannot run."""
    return sys.stdin.isatty() and sys.stdout.isatty()
