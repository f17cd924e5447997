"""The `ptp` command: a thin typer shell over the library (no physics here).

Heavy libraries (polars, pinocchio, textual) load inside the commands that need them,
so `ptp --help` and `ptp plan` start fast.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Annotated, Any, Callable, NoReturn

import typer

from ptp_tui.errors import PtpError

app = typer.Typer(
    help="Jerk-limited point-to-point trajectories for industrial robots, under joint limits.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)
state = {"debug": False}


def fail(message: str, code: int = 1) -> NoReturn:
    """Print one error line to stderr and exit with `code`."""
    typer.secho(f"error: {message}", fg=typer.colors.RED, err=True)
    raise typer.Exit(code)


def guarded(code: int, action: Callable[[], Any]) -> Any:
    """Run `action`; a PtpError becomes one red line and exit `code` (a traceback only with --debug)."""
    try:
        return action()
    except PtpError as exc:
        if state["debug"]:
            raise
        fail(str(exc), code)


@app.callback()
def main_options(debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks for errors.")] = False) -> None:
    """Plan, check and browse jerk-limited robot trajectories."""
    state["debug"] = debug


RobotArg = Annotated[str, typer.Option("--robot", "-r", help="Bundled robot name (see `ptp robots`) or a robot folder.")]
ConfigOpt = Annotated[str | None, typer.Option("--config", "-c", help="Configuration of a tabulated robot (e.g. A, B, C).")]
MethodOpt = Annotated[
    list[str] | None,
    typer.Option("--method", "-m", help="proposed or reference; repeat to compare both. [default: proposed]"),
]
AccelOpt = Annotated[str, typer.Option("--accel", help="Acceleration limits of dynamic robots: paper or coupled.")]
RateOpt = Annotated[float, typer.Option("--rate", help="Sample rate of samples.parquet in Hz (0: no samples).")]


def check_rate(rate: float) -> float:
    if not math.isfinite(rate) or rate < 0:
        fail(f"--rate must be a finite number of Hz, at least 0 (got {rate})", 2)
    return rate


def check_methods(methods: list[str] | None) -> list[str]:
    from ptp_tui.planner import METHODS

    chosen = list(dict.fromkeys(methods or ["proposed"]))
    for m in chosen:
        if m not in METHODS:
            fail(f"--method {m!r} is unknown; expected one of {', '.join(METHODS)}", 2)
    return chosen


@app.command()
def plan(
    waypoints: Annotated[Path, typer.Argument(help="Waypoint file: CSV with a header of joint names, or parquet.")],
    robot: RobotArg,
    config: ConfigOpt = None,
    method: MethodOpt = None,
    accel: AccelOpt = "paper",
    rate: RateOpt = 1000.0,
    degrees: Annotated[bool, typer.Option("--degrees", help="The file's angles are in degrees.")] = False,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write samples.parquet and segments.parquet here.")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout.")] = False,
) -> None:
    """Plan a trajectory through a waypoint file and print it per segment."""
    from ptp_tui.api import plan_robot, trajectory_summary
    from ptp_tui.robot import load_robot
    from ptp_tui.waypoints import read_waypoints

    methods = check_methods(method)
    check_rate(rate)
    bot = guarded(2, lambda: load_robot(robot))
    points = guarded(1, lambda: read_waypoints(waypoints, bot.joint_names, bot.position_limits, degrees))
    trajs = guarded(2, lambda: [plan_robot(bot, points.positions, m, config, accel) for m in methods])
    if out is not None:
        from ptp_tui.results import run_parameters  # polars loads only when writing

        guarded(1, lambda: write_plan(trajs, out, rate, str(waypoints), run_parameters(bot, config, accel)))
    summaries = [trajectory_summary(t, str(waypoints)) for t in trajs]
    header = {"robot": bot.name, "config": config or bot.default_config, "accel": accel if bot.has_dynamics else None}
    if as_json:
        typer.echo(json.dumps({**header, "trajectories": summaries, "comparison": comparison(summaries)}, indent=2))
        return
    from ptp_tui.report import format_comparison, format_plan

    for s in summaries:
        typer.echo(format_plan(s, bot.name, header["config"]))
    if len(summaries) > 1:
        typer.echo(format_comparison(summaries))
    if out is not None:
        typer.echo(f"wrote {out / 'segments.parquet'}" + ("" if rate == 0 else f" and {out / 'samples.parquet'}"))


def write_plan(trajs: list, out: Path, rate: float, source: str, run: dict[str, Any] | None = None) -> None:
    """Write the segments (with the `run` parameters) and, at a positive rate, samples of every trajectory."""
    import polars as pl

    from ptp_tui.results import samples_frame, segments_frame, write_atomic

    try:
        write_atomic(pl.concat([segments_frame(t, source, run) for t in trajs]), out / "segments.parquet")
        if rate > 0:
            write_atomic(pl.concat([samples_frame(t, rate, source) for t in trajs]), out / "samples.parquet")
    except OSError as exc:
        raise PtpError(f"{out}: cannot write results: {exc.strerror or exc}") from None


def comparison(summaries: list[dict]) -> dict[str, Any] | None:
    """Per-segment and total time of each method, with the ratio to the first (proposed) method."""
    if len(summaries) < 2:
        return None
    from ptp_tui.report import time_ratios

    return time_ratios(summaries)


@app.command()
def robots() -> None:
    """List the bundled robots."""
    from ptp_tui.robot import list_robots, load_robot

    for folder in list_robots():
        try:
            bot = load_robot(folder)
            kind = "dynamic" if bot.has_dynamics else f"tabulated ({', '.join(bot.configs)})"
            typer.echo(f"{bot.name:<10} {bot.n_joints} joints  {kind:<22} {bot.description}")
        except PtpError as exc:
            typer.echo(f"{folder.name:<10} unusable: {exc}")


def main() -> None:
    """Console entry point."""
    try:
        app()
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
