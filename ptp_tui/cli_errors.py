"""How a `ptp` command fails: one error line on stderr and a documented exit code (a traceback only with --debug).

Every command module (cli, robot_cli, export_commands) takes these from here, so none imports another.
"""

from __future__ import annotations

import os
from typing import Any, Callable, NoReturn

import typer

from ptp_tui.errors import PtpError, WriteError

state = {"debug": False}  # set by --debug, before or after the command


def no_color() -> bool:
    """True when the NO_COLOR convention (no-color.org: set and not empty) asks for plain text."""
    return os.environ.get("NO_COLOR", "") != ""


def error_line(message: str) -> None:
    """Print `error: message` to stderr, red on a terminal unless NO_COLOR is set (a progress bar cleared first)."""
    from ptp_tui.progress import clear

    clear()
    typer.secho(f"error: {message}", fg=typer.colors.RED, err=True, color=False if no_color() else None)


def fail(message: str, code: int = 1) -> NoReturn:
    """Print one error line to stderr and exit with `code`."""
    error_line(message)
    raise typer.Exit(code)


def guarded(code: int, action: Callable[[], Any]) -> Any:
    """Run `action`; a PtpError becomes one red line and exit `code` (a traceback only with --debug)."""
    try:
        return action()
    except (PtpError, OSError) as exc:
        if state["debug"]:
            raise
        fail(str(exc) if isinstance(exc, PtpError) else os_message(exc), 1 if isinstance(exc, WriteError) else code)


def os_message(exc: OSError) -> str:
    """A file-system error (unreadable, name too long, disk full) as one line naming the file."""
    return f"{exc.filename}: {exc.strerror}" if exc.filename else str(exc.strerror or exc)
