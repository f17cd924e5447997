"""`ptp robot init|check` and the rows of `ptp robots`: bringing a robot of one's own."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from ptp_tui.errors import PtpError

robot_app = typer.Typer(help="Bring your own robot: write a drive sheet from a URDF, then check it.", no_args_is_help=True)


@robot_app.command("init")
def init(
    urdf: Annotated[Path, typer.Argument(help="The robot's URDF file.")],
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="Folder to write robot.toml and a copy of the URDF into. "
                                  "[default: robots/NAME, NAME the URDF's robot name]")
    ] = None,
) -> None:
    """Write a drive sheet from a URDF: its movable joints in chain order, grippers locked, numbers marked
    [URDF] (read) or TO FILL (from the datasheet). Exit 2 if the URDF is refused or the files exist."""
    from ptp_tui.cli_errors import guarded
    from ptp_tui.robot_init import init_folder

    folder = guarded(2, lambda: init_folder(urdf, out))
    typer.echo(f"wrote {folder / 'robot.toml'} and {folder / urdf.name}")
    typer.echo(f"next: fill in its TO FILL lines, then `ptp robot check {folder}`")


@robot_app.command("check")
def check(
    folder: Annotated[str, typer.Argument(help="A robot folder or name (see `ptp robots`).")],
) -> None:
    """Say what a robot's sheet still takes from the URDF and what in it is implausible (torques that cannot hold
    the arm against gravity, speeds beyond the gearbox or the URDF). Exit 0 plausible, 1 problems, 2 unloadable."""
    from ptp_tui.cli_errors import guarded
    from ptp_tui.robot_folder import load_robot
    from ptp_tui.robot_check import check_robot

    bot = guarded(2, lambda: load_robot(folder))
    findings = guarded(2, lambda: check_robot(bot))
    locked = f", {len(bot.locked)} locked ({', '.join(j.name for j in bot.locked)})" if bot.locked else ""
    typer.echo(f"{bot.name} ({bot.folder}): {bot.n_joints} joints{locked}")
    for f in findings:
        typer.echo(f"  {f.level}: {f.text}")
    problems = sum(f.level == "problem" for f in findings)
    to_fill = len(findings) - problems
    typer.echo(f"{problems} problem(s), {to_fill} joint(s) with figures still from the URDF" if findings else "plausible: nothing to fix")
    if problems:
        raise typer.Exit(1)


def robot_rows() -> list[dict[str, Any]]:
    """Every robot on the search path as plain data: name, origin, folder, and what it is (or why it is unusable)."""
    from ptp_tui.robot_folder import load_robot
    from ptp_tui.robot_path import find_robots

    rows = []
    for found in find_robots():
        row: dict[str, Any] = {"name": found.name, "origin": found.origin, "folder": str(found.folder),
                               "shadowed": found.shadowed, "error": None}
        try:
            bot = load_robot(found.folder)
        except PtpError as exc:
            rows.append({**row, "error": str(exc)})
            continue
        kind = "dynamic" if bot.has_dynamics else f"tabulated ({', '.join(bot.configs)})"
        rows.append({**row, "joints": bot.n_joints, "kind": kind, "description": bot.description,
                     "locked": [j.name for j in bot.locked]})
    return rows
