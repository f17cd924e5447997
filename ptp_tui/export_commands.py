"""The `ptp export` and `ptp plot` commands: written results out to controllers, ROS 2 and reports."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Annotated, Any

import typer

from ptp_tui.cli_errors import guarded

OutDirArg = Annotated[Path, typer.Argument(help="A folder written by `ptp plan --out`, `ptp batch` or the TUI.")]
ForceOpt = Annotated[bool, typer.Option("--force", help="Replace exports written before under the same names.")]
RobotOpt = Annotated[
    str | None, typer.Option("--robot", "-r", help="Robot the results are for. [default: the one they record]")
]


def export(
    out_dir: OutDirArg,
    fmt: Annotated[str, typer.Option("--format", "-f", help="csv (uniform grid), ros2 (JointTrajectory) or urscript.")] = "csv",
    rate: Annotated[
        float | None, typer.Option("--rate", help="Grid rate in Hz, e.g. 125, 250, 500, 1000. [default: 500]")
    ] = None,
    degrees: Annotated[bool, typer.Option("--degrees", help="CSV angles in degrees (prismatic joints stay in m).")] = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Folder to write in. [default: OUT_DIR/export]")] = None,
    force: ForceOpt = False,
    robot: RobotOpt = None,
) -> None:
    """Export every written trajectory on a uniform time grid (the last sample exactly at the end)."""
    from ptp_tui.export.files import plan_export, write_export

    checked_then_written(
        lambda: plan_export(out_dir, fmt, rate, degrees, out, robot),
        lambda plan: write_export(plan, fmt, rate, degrees, force),
    )


def plot(
    out_dir: OutDirArg,
    quantity: Annotated[
        str, typer.Option("--quantity", "-q", help="position, velocity, acceleration, jerk or torque.")
    ] = "velocity",
    joint: Annotated[
        list[str] | None, typer.Option("--joint", "-j", help="Joint to draw; repeat for more. [default: all]")
    ] = None,
    inputs: Annotated[
        list[str] | None,
        typer.Option("--input", "-i", help="Input (file stem, batch part or source) to plot; repeat for more."),
    ] = None,
    method: Annotated[list[str] | None, typer.Option("--method", "-m", help="Method to plot; repeat for more.")] = None,
    degrees: Annotated[bool, typer.Option("--degrees", help="Angles in degrees (prismatic joints stay in m).")] = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Folder to write in. [default: OUT_DIR/plots]")] = None,
    force: ForceOpt = False,
    robot: RobotOpt = None,
) -> None:
    """Plot one quantity of every written trajectory against time, limits dashed, waypoints marked (PNG and SVG)."""
    from ptp_tui.export.plot_files import plan_plots, write_plots

    checked_then_written(
        lambda: plan_plots(out_dir, quantity, joint, inputs, method, out, robot),
        lambda plan: write_plots(plan, quantity, degrees, force),
    )


def checked_then_written(check: Callable[[], Any], write: Callable[[Any], Iterable[Path]]) -> None:
    """Check everything first (a refusal: exit 2, nothing written), then write it, naming each file (exit 1 if a
    write fails)."""
    plan = guarded(2, check)
    for path in guarded(1, lambda: write(plan)):
        typer.echo(f"wrote {path}")
