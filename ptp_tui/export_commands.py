"""The `ptp export` and `ptp plot` commands: written results out to controllers, ROS 2 and reports."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

OutDirArg = Annotated[Path, typer.Argument(help="A folder written by `ptp plan --out`, `ptp batch` or the TUI.")]
ForceOpt = Annotated[bool, typer.Option("--force", help="Replace exports written before under the same names.")]


def export(
    out_dir: OutDirArg,
    fmt: Annotated[str, typer.Option("--format", "-f", help="csv (uniform grid), ros2 (JointTrajectory) or urscript.")] = "csv",
    rate: Annotated[
        float | None, typer.Option("--rate", help="Grid rate in Hz, e.g. 125, 250, 500, 1000. [default: 500]")
    ] = None,
    degrees: Annotated[bool, typer.Option("--degrees", help="CSV angles in degrees (prismatic joints stay in m).")] = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Folder to write in. [default: OUT_DIR/export]")] = None,
    force: ForceOpt = False,
) -> None:
    """Export every written trajectory on a uniform time grid (the last sample exactly at the end)."""
    from ptp_tui.cli import guarded
    from ptp_tui.export.files import plan_export, write_export

    plan = guarded(2, lambda: plan_export(out_dir, fmt, rate, degrees, out))
    for path in guarded(1, lambda: write_export(plan, fmt, rate, degrees, force)):
        typer.echo(f"wrote {path}")
