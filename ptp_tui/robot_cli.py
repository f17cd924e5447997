"""`ptp robot init|check` and the rows of `ptp robots`: bringing a robot of one's own."""

from __future__ import annotations

from dataclasses import asdict, dataclass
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


@dataclass(frozen=True)
class RobotRow:
    """One robot on the search path, as `ptp robots` lists it: where it is and what it is, or why it is unusable."""

    name: str
    origin: str  # ./robots, PTP_ROBOTS or bundled
    folder: str
    shadowed: bool  # hidden by an earlier robot of the same name
    error: str | None  # why it cannot be loaded; then the fields below are unknown
    joints: int = 0
    kind: str = ""  # "dynamic" or "tabulated (A, B, ...)"
    description: str = ""
    locked: tuple[str, ...] = ()  # the joints held still

    def json(self) -> dict[str, Any]:
        """As `ptp robots --json` prints it (an unusable robot without what is unknown of it)."""
        row = asdict(self)
        return {k: row[k] for k in UNUSABLE_KEYS} if self.error else row


UNUSABLE_KEYS = ("name", "origin", "folder", "shadowed", "error")


def robot_rows() -> list[RobotRow]:
    """Every robot on the search path: name, origin, folder, and what it is (or why it is unusable)."""
    from ptp_tui.robot_folder import load_robot
    from ptp_tui.robot_path import find_robots

    rows = []
    for found in find_robots():
        where = (found.name, found.origin, str(found.folder), found.shadowed)
        try:
            bot = load_robot(found.folder)
        except PtpError as exc:
            rows.append(RobotRow(*where, str(exc)))
            continue
        kind = "dynamic" if bot.has_dynamics else f"tabulated ({', '.join(bot.configs)})"
        rows.append(RobotRow(*where, None, bot.n_joints, kind, bot.description, tuple(j.name for j in bot.locked)))
    return rows
