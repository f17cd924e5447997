"""The `ptp` command: a thin typer shell over the library (no physics here).

Heavy libraries (polars, pinocchio, textual) load inside the commands that need them,
so `ptp --help` and `ptp plan` start fast.
"""

from __future__ import annotations

import contextlib
import gc
import json
import math
import os
import sys
from pathlib import Path
from typing import Annotated, Any, Callable, Iterator, Sequence

import typer
from typer.core import TyperGroup

from ptp_tui import __version__
from ptp_tui.cli_errors import error_line, fail, guarded, state
from ptp_tui.cli_values import quicken
from ptp_tui.errors import PtpError
from ptp_tui.export_commands import export, plot
from ptp_tui.names import ACCEL_NAMES, BLEND_NAMES, METHOD_NAMES
from ptp_tui.robot_cli import robot_app
from ptp_tui.summaries import TrajectorySummary


class PtpGroup(TyperGroup):
    """The `ptp` command group: `--debug` is accepted after the command as well as before it, and --help
    names every value by its parameter (ROBOT, WORKERS, TARGETS...), not by its Python type (<str>)."""

    def __init__(self, **attrs: Any) -> None:
        super().__init__(**attrs)
        name_values(self.commands.values())

    def parse_args(self, ctx: Any, args: list[str]) -> list[str]:
        head = args[: args.index("--")] if "--" in args else args
        state["debug"] = "--debug" in head
        quicken(self)  # the group's own options (typer adds some after __init__)
        with one_line_usage_errors(ctx):
            return super().parse_args(ctx, [a for a in head if a != "--debug"] + args[len(head):])

    def invoke(self, ctx: Any) -> Any:
        with one_line_usage_errors(ctx):  # the command's own flags are parsed here
            return super().invoke(ctx)


UsageError = typer.BadParameter.__base__  # click's UsageError: typer exports only this subclass of it


@contextlib.contextmanager
def one_line_usage_errors(ctx: Any) -> Iterator[None]:
    """Show typer's usage errors (a flag it cannot parse, a missing option) as one error line, exit 2,
    instead of its usage line, hint and message."""
    try:
        yield
    except UsageError as exc:
        where = exc.ctx.command_path if exc.ctx is not None else f"{ctx.command_path} {ctx.invoked_subcommand or ''}"
        fail(f"{exc.format_message().rstrip('.')} (see {where.strip()} -h)", 2)


def name_values(commands: Any) -> None:
    """Every option's value named by its parameter (ROBOT, not <str>), every argument by its name alone (TARGETS,
    not TARGETS <list[str]>), in sub-groups (`ptp robot ...`) too; plain values are converted without pydantic."""
    for command in commands:
        name_values(getattr(command, "commands", {}).values())
        quicken(command)
        for param in command.params:
            if param.param_type_name == "argument":
                param.display_type_rich = lambda ctx: None  # typer's argument help shows the Python type
            if param.metavar is None and not getattr(param, "is_flag", False):
                param.metavar = param.name.upper()


app = typer.Typer(
    cls=PtpGroup,
    help="Jerk-limited point-to-point trajectories for industrial robots, under joint limits.",
    epilog="Defaults for the planning flags may come from ptp.toml: the file $PTP_CONFIG names, else ./ptp.toml, "
    "else $XDG_CONFIG_HOME/ptp/ptp.toml or ~/.config/ptp/ptp.toml (the first found). Flags override it.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts are plain: "[default: ...]" must print as written
    context_settings={"help_option_names": ["-h", "--help"]},
)
app.add_typer(robot_app, name="robot")


def print_version(value: bool) -> None:
    if value:
        typer.echo(f"ptp {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(
    ctx: typer.Context,
    debug: Annotated[bool, typer.Option("--debug", help="Show tracebacks for errors (also after the command).")] = False,
    version: Annotated[
        bool, typer.Option("--version", "-V", callback=print_version, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """The global options; loads the config file's defaults (ptp_tui/config.py) for the command that runs."""
    from ptp_tui.config import default_map

    state["debug"] = state["debug"] or debug
    commands = ctx.command.commands.items()
    options = {name: {p.name for p in c.params if p.param_type_name == "option"} for name, c in commands}
    ctx.default_map = guarded(2, lambda: default_map(options))


def choices(values: tuple[str, ...]) -> dict[str, Any]:
    """typer.Option settings that show the allowed values in --help and complete them in the shell."""
    def complete(incomplete: str) -> list[str]:  # typer passes the partial word by this parameter name
        return [v for v in values if v.startswith(incomplete)]

    return {"metavar": f"[{'|'.join(values)}]", "autocompletion": complete}


RobotArg = Annotated[
    str, typer.Option("--robot", "-r", metavar="ROBOT", help="Bundled robot name (see `ptp robots`) or a robot folder.")
]
ConfigOpt = Annotated[
    str | None, typer.Option("--config", "-c", metavar="NAME", help="Configuration of a tabulated robot (e.g. A, B, C).")
]
MethodOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--method", "-m", help="Planning method; repeat to compare them. [default: proposed]", **choices(METHOD_NAMES)
    ),
]
BlendOpt = Annotated[
    str,
    typer.Option(
        "--blend",
        help="Continuous method: pass waypoints exactly (through) or round corners (zone).",
        **choices(BLEND_NAMES),
    ),
]
ToleranceOpt = Annotated[
    str | None,
    typer.Option(
        "--tolerance",
        metavar="T",
        help="Zone blending: deviation allowed at each waypoint, rad (0.01), rad per joint (0.01,0.02,...) "
        "or a percentage of the segment (10%).",
    ),
]
AccelOpt = Annotated[
    str,
    typer.Option(
        "--accel",
        help="Acceleration limits of dynamic robots: per joint, as in the paper, or from the whole torque vector.",
        **choices(ACCEL_NAMES),
    ),
]
TorqueFastestOpt = Annotated[
    bool,
    typer.Option("--torque-fastest", help="Point-to-point plans as fast as rated torque allows (uneven profiles, no margin)."),
]
RateOpt = Annotated[
    float, typer.Option("--rate", metavar="HZ", help="Sample rate of samples.parquet in Hz (0: no samples).")
]


def check_methods(methods: list[str] | None) -> list[str]:
    """The --method choices, checked and each once (none: proposed), by options.check_options."""
    from ptp_tui.options import PlanOptions, check_options

    return list(guarded(2, lambda: check_options(PlanOptions(tuple(methods or ())))).methods)


def check_blend(methods: list[str], blend: str, tolerance: str | None) -> Any:
    """The zone of --blend zone --tolerance T (None for through), checked with the methods by options.check_options."""
    from ptp_tui.options import PlanOptions, check_options

    return guarded(2, lambda: check_options(PlanOptions(tuple(methods), blend=blend, tolerance=tolerance))).zone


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
    verify: Annotated[
        bool, typer.Option("--verify/--no-verify", help="Check every limit and joint torque along the whole motion.")
    ] = True,
    torque_safe: Annotated[
        bool, typer.Option("--torque-safe", help="Slow down segments beyond rated torque until they pass.")
    ] = False,
    blend: BlendOpt = "through",
    tolerance: ToleranceOpt = None,
    torque_fastest: TorqueFastestOpt = False,
) -> None:
    """Plan a trajectory through a waypoint file, verify it and print it per segment (exit 1 if verification fails)."""
    from ptp_tui.api import trajectory_summary
    from ptp_tui.options import PlanOptions, check_options
    from ptp_tui.pipeline import plan_file
    from ptp_tui.progress import progress
    from ptp_tui.robot_folder import load_robot
    from ptp_tui.waypoints import read_waypoints

    wanted = PlanOptions(tuple(method or ()), config, accel, blend, tolerance, rate, torque_safe, verify, degrees, torque_fastest)
    options = guarded(2, lambda: check_options(wanted))
    if out is not None:
        guarded(2, lambda: refuse_own_output(waypoints, out))
    bot = guarded(2, lambda: load_robot(robot))
    steps = 1 + len(options.methods) + torque_safe + torque_fastest + verify + (out is not None)
    with progress(f"planning {waypoints.name}", steps) as step:  # a bar on a terminal only
        points = step(guarded(1, lambda: read_waypoints(waypoints, bot.joint_names, bot.position_limits, degrees, bot.prismatic)))
        planned = guarded(2, lambda: plan_file(bot, points.positions, options, step, sample_check(out, rate, str(waypoints))))
        trajs, safe, reports = planned.trajectories, planned.torque_safe, planned.reports
        if out is not None:
            from ptp_tui.results import run_parameters, write_plan  # polars loads only when writing

            run = run_parameters(bot, config, accel, tolerance, torque_safe, torque_fastest)
            step(guarded(1, lambda: write_plan(trajs, out, rate, str(waypoints), run, reports, bot)))
    from ptp_tui.report import shown_segments

    take = None if as_json else shown_segments(trajs[0].n_segments)  # a terminal table shows a long plan's ends
    summaries = [trajectory_summary(t, str(waypoints), take) for t in trajs]
    header = {"robot": bot.name, "config": config or bot.default_config, "accel": accel if bot.has_dynamics else None}
    if as_json:
        checks = check_summaries(safe, reports)
        if planned.fastest:
            from ptp_tui.torque_fastest import torque_fastest_summary

            checks = {"torque_fastest": [torque_fastest_summary(f).json() for f in planned.fastest], **checks}
        from ptp_tui.json_text import dumps

        plans = [s.json() for s in summaries]
        typer.echo(dumps({**header, "trajectories": plans, "comparison": comparison(summaries), **checks}))
        exit_if_failed(reports, str(waypoints))
        return
    from ptp_tui.report import format_comparison, format_plan

    for s in summaries:
        typer.echo(format_plan(s, bot.name, header["config"]))
    if planned.fastest:
        from ptp_tui.report import format_fastest
        from ptp_tui.torque_fastest import torque_fastest_summary

        typer.echo("".join(format_fastest(torque_fastest_summary(f, take), str(waypoints)) for f in planned.fastest), nl=False)
    echo_checks(safe, reports, str(waypoints))
    if len(summaries) > 1:
        typer.echo(format_comparison(summaries))
    if out is not None:
        typer.echo(f"wrote {out / 'segments.parquet'}" + ("" if rate == 0 else f" and {out / 'samples.parquet'}"))
        if reports:
            typer.echo(f"wrote {out / 'verify.parquet'}" + ("" if all(r.ok for r in reports) else " (verification FAILED)"))
    exit_if_failed(reports, str(waypoints))


def refuse_own_output(waypoints: Path, out: Path) -> None:
    """An input is never an output: refuse a waypoint file that is one of the tables --out would replace."""
    from ptp_tui.dataset import plan_paths

    real = os.path.realpath  # unlike Path.resolve, names a symlink loop without raising: the reader reports it
    if any(real(waypoints) == real(path) for path in plan_paths(out).values()):
        raise PtpError(f"{waypoints}: is an output of --out {out}; an input is never overwritten, give another --out")


def sample_check(out: Path | None, rate: float, source: str) -> Callable[[Sequence[Any]], None] | None:
    """With --out and samples: refuse, before verification, a rate too high for the motion to write."""
    if out is None or rate == 0:
        return None
    from ptp_tui.results import check_segment_samples

    def check(trajs: Sequence[Any]) -> None:
        for t in trajs:
            check_segment_samples(t, rate, source)

    return check


def check_summaries(safe: list, reports: list) -> dict[str, Any]:
    """The --json blocks of --torque-safe and verification (absent when they did not run)."""
    from ptp_tui.torque_safe import torque_safe_summary
    from ptp_tui.verify import report_summary

    blocks: dict[str, Any] = {}
    if safe:
        blocks["torque_safe"] = [torque_safe_summary(s).json() for s in safe]
    if reports:
        blocks["verification"] = [report_summary(r) for r in reports]
    return blocks


def echo_checks(safe: list, reports: list, source: str) -> None:
    """Print what --torque-safe changed and the verdict of every verification."""
    if not safe and not reports:
        return
    from ptp_tui.verify_text import format_torque_safe, format_verdict

    for s in safe:
        typer.echo(format_torque_safe(s, source), nl=False)
    for r in reports:
        typer.echo(format_verdict(r, source), nl=False)


def exit_if_failed(reports: list, source: str) -> None:
    """Exit 1 with the worst violation (joint, quantity, time, value) when any verification failed."""
    failed = [v for r in reports for v in r.violations()[:1]]
    if failed:
        from ptp_tui.verify_text import format_violation

        worst = max(failed, key=lambda v: v.utilisation)
        fail(f"{source}: verification failed: {format_violation(worst)}", 1)


def comparison(summaries: list[TrajectorySummary]) -> dict[str, Any] | None:
    """Per-segment and total time of each method, with the ratio to the first (proposed) method."""
    if len(summaries) < 2:
        return None
    from ptp_tui.report import time_ratios

    return time_ratios(summaries).json()


@app.command("verify")
def verify_command(
    out_dir: Annotated[Path, typer.Argument(help="A folder written by `ptp plan --out` or `ptp batch`.")],
    robot: Annotated[
        str | None, typer.Option("--robot", "-r", help="Robot to check against. [default: the one the results record]")
    ] = None,
    write: Annotated[
        bool, typer.Option("--write", help="(Re)write OUT_DIR/verify*.parquet, one beside each segments*.parquet.")
    ] = False,
    brief: Annotated[bool, typer.Option("--brief", help="One verdict per trajectory, not a table per joint.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the reports as JSON on stdout.")] = False,
) -> None:
    """Re-check written results without re-planning: every limit and joint torque (exit 1 if any fails).

    Reads every segments*.parquet (and samples*.parquet) in OUT_DIR, so batch outputs work too."""
    from ptp_tui.recheck import recheck

    if not out_dir.is_dir():
        fail(f"{out_dir}: no such folder", 2)
    results = guarded(2, lambda: recheck(out_dir, robot))
    if write:
        from ptp_tui.results import write_rechecks

        guarded(1, lambda: write_rechecks(results, out_dir))
    if as_json:
        from ptp_tui.verify import report_summary

        rows = [
            {"source": r.source, "method": r.method, "robot": r.robot.name, **report_summary(r.report),
             "samples_ok": r.samples_ok, "sample_error": r.sample_error, "sample_time": r.sample_time}
            for r in results
        ]
        typer.echo(json.dumps(rows, indent=2))
    else:
        from ptp_tui.verify_text import format_report, format_samples, format_verdict

        for r in results:
            typer.echo((format_verdict if brief else format_report)(r.report, r.source), nl=False)
            typer.echo(format_samples(r.sample_error, r.sample_time, str(r.samples.relative_to(out_dir))), nl=False)
    passed = sum(r.ok for r in results)
    if not as_json and len(results) > 1:
        typer.echo(f"{len(results)} trajectories: {passed} passed, {len(results) - passed} failed")
    failed = [(r.report.violations()[0], r) for r in results if not r.report.ok]
    if failed:
        from ptp_tui.verify_text import format_violation

        worst, r = max(failed, key=lambda pair: pair[0].utilisation)
        fail(f"{r.source} ({r.method}): verification failed: {format_violation(worst)}", 1)
    for r in results:
        if not r.samples_ok:
            fail(f"{r.samples}: {r.source} ({r.method}) is not the trajectory of its segments", 1)


@app.command()
def robots(as_json: Annotated[bool, typer.Option("--json", help="Print the robots as JSON on stdout.")] = False) -> None:
    """List every robot found: ./robots, the folders of $PTP_ROBOTS, then the bundled ones (first name wins)."""
    from ptp_tui.robot_cli import robot_rows

    rows = robot_rows()
    if as_json:
        typer.echo(json.dumps([r.json() for r in rows], indent=2))
        return
    w = max([5, *(len(r.name) for r in rows)])
    for r in rows:
        about = f"unusable: {r.error}" if r.error else f"{r.joints} joints  {r.kind:<22} {r.description}"
        hidden = " (hidden by an earlier robot of this name)" if r.shadowed else ""
        typer.echo(f"{r.name:<{w}} {r.origin:<10} {about}  [{r.folder}]{hidden}")


@app.command()
def limits(
    robot: Annotated[str, typer.Argument(help="Bundled robot name (see `ptp robots`) or a robot folder.")],
    at: Annotated[
        list[str] | None,
        typer.Option(
            "--at",
            help="A configuration: one comma-separated value per joint (rad, deg with --degrees; m for prismatic "
            "joints). Repeat for more; without it, the robot's home.",
        ),
    ] = None,
    degrees: Annotated[bool, typer.Option("--degrees", help="--at angles are in degrees.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the limits as JSON on stdout.")] = False,
) -> None:
    """Per joint at each configuration: inertia about the axis, gravity torque, rated torque, margin and the
    max velocity, acceleration and jerk (the paper's Tables 2 to 5)."""
    from ptp_tui.api import limits_summary
    from ptp_tui.robot_folder import load_robot

    bot = guarded(2, lambda: load_robot(robot))
    configurations = [guarded(2, lambda t=text: parse_configuration(t, bot, degrees)) for text in at or []]
    summary = guarded(2, lambda: limits_summary(bot, configurations))
    if as_json:
        typer.echo(json.dumps(summary.json(), indent=2))
        return
    from ptp_tui.report import format_limits

    typer.echo(format_limits(summary), nl=False)


def parse_configuration(text: str, robot: Any, degrees: bool) -> Any:
    """One --at value as joint positions in rad (m for prismatic joints), inside the position limits."""
    import numpy as np

    cells = [c.strip() for c in text.split(",")]
    if len(cells) != robot.n_joints:
        raise PtpError(f"--at {text!r}: {len(cells)} values, expected {robot.n_joints} ({', '.join(robot.joint_names)})")
    try:
        values = np.array([float(c) for c in cells])
    except ValueError:
        raise PtpError(f"--at {text!r}: not a comma-separated list of numbers") from None
    if not np.isfinite(values).all():
        raise PtpError(f"--at {text!r}: values must be finite")
    if degrees:
        values = np.array([x if j.prismatic else math.radians(x) for j, x in zip(robot.joints, values)])
    low, high = robot.position_limits
    for j, x, lo, hi in zip(robot.joints, values, low, high):
        if not lo <= x <= hi:
            raise PtpError(f"--at {text!r}: joint {j.name} = {x:.6g} is outside its position limits {lo:.6g} .. {hi:.6g}")
    return values


@app.command()
def batch(
    ctx: typer.Context,
    targets: Annotated[list[str], typer.Argument(help="A job file (JOB.toml), or waypoint files and globs with --robot.")],
    robot: Annotated[str | None, typer.Option("--robot", "-r", help="Robot of waypoint files given directly.")] = None,
    config: ConfigOpt = None,
    method: MethodOpt = None,
    accel: Annotated[str | None, typer.Option("--accel", help="[default: paper]", **choices(ACCEL_NAMES))] = None,
    blend: Annotated[
        str | None, typer.Option("--blend", help="Continuous method. [default: through]", **choices(BLEND_NAMES))
    ] = None,
    tolerance: Annotated[str | None, typer.Option("--tolerance", help="Zone blending: 0.01, 0.01,0.02,... or 10%.")] = None,
    rate: Annotated[float | None, typer.Option("--rate", help="Samples per second (0: none). [default: 0]")] = None,
    degrees: Annotated[bool, typer.Option("--degrees", help="The files' angles are in degrees.")] = False,
    verify: Annotated[
        bool | None, typer.Option("--verify/--no-verify", help="Check every limit and joint torque. [default: verify]")
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Output folder. [default: out/batch]")] = None,
    torque_safe: Annotated[
        bool, typer.Option("--torque-safe", help="Slow down segments beyond rated torque until they pass.")
    ] = False,
    torque_fastest: TorqueFastestOpt = False,
    workers: Annotated[int, typer.Option("--workers", "-w", help="Processes to plan in.")] = 1,
    executor: Annotated[
        str, typer.Option("--executor", help="local (this machine's processes) or dask (a Dask cluster).")
    ] = "local",
    scheduler: Annotated[
        str | None, typer.Option("--scheduler", help="Dask scheduler address, tcp://HOST:8786. [default: a local cluster]")
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Replan inputs even if unchanged since their last success.")] = False,
    fail_fast: Annotated[bool, typer.Option("--fail-fast", help="Stop at the first input that fails.")] = False,
    prune: Annotated[
        bool, typer.Option("--prune", help="Remove the output's parts of sources not in this job (each is logged first).")
    ] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON on stdout.")] = False,
) -> None:
    """Plan many waypoint files into one parquet dataset; exit 0 all ok, 1 some failed, 2 nothing run."""
    from ptp_tui.batch.job import prepare
    from ptp_tui.batch.local import run_batch
    from ptp_tui.batch.outcome import stamp
    from ptp_tui.batch.report import summary_json, summary_text
    from ptp_tui.batch.workers import Stopped

    if workers < 1:
        fail(f"--workers must be at least 1 (got {workers})", 2)
    if executor not in ("local", "dask"):
        fail(f"--executor must be local or dask (got {executor!r})", 2)
    if scheduler is not None and executor != "dask":
        fail("--scheduler needs --executor dask", 2)
    zone = (blend, tolerance)
    from ptp_tui.config import from_config

    options = (zone, rate, degrees, verify, torque_safe, out, from_config(ctx))
    job = guarded(2, lambda: batch_job(targets, robot, config, method, accel, *options, torque_fastest=torque_fastest))
    ready = guarded(2, lambda: prepare(job))
    typer.echo(
        f"{stamp()} job {job.name}: {len(ready.inputs)} inputs, {', '.join(job.methods)}, "
        f"{workers} worker(s) -> {job.output}",
        err=True,
    )
    log = lambda line: print(line, file=sys.stderr, flush=True)  # noqa: E731
    try:
        with batch_progress(len(ready.inputs)) as report:
            result = guarded(2, lambda: run_batch(ready, workers, force, fail_fast, report, prune, log, scheduler, executor))
    except Stopped as exc:  # SIGTERM, SIGHUP: stopped as cleanly as Ctrl-C, exit 128 + signal
        typer.echo(f"stopped by {signal_name(exc.signum)}", err=True)
        raise typer.Exit(exc.exit_code) from None
    typer.echo(json.dumps(summary_json(result), indent=2) if as_json else summary_text(result), nl=as_json)
    raise typer.Exit(result.exit_code)


def signal_name(signum: int) -> str:
    import signal

    return signal.Signals(signum).name


def batch_job(
    targets: list[str], robot: str | None, config: str | None, method: list[str] | None, accel: str | None,
    zone: tuple[str | None, str | None], rate: float | None, degrees: bool, verify: bool | None, torque_safe: bool,
    out: Path | None, configured: frozenset[str] = frozenset(), torque_fastest: bool = False,
) -> Any:
    """The job of `ptp batch`: one job file as it is, or the waypoint files and globs with the flags
    (`configured`: the options set by the config file, which a job file overrides)."""
    from ptp_tui.batch.job import direct_job, read_job

    jobs = [t for t in targets if t.endswith(".toml")]
    if jobs and len(targets) > 1:
        raise PtpError(f"ptp batch: give one job file alone (got {', '.join(targets)})")
    if jobs:
        flags = {
            "--robot": robot, "--config": config, "--method": method, "--accel": accel, "--blend": zone[0],
            "--tolerance": zone[1], "--rate": rate, "--verify/--no-verify": verify, "--out": out,
        }
        switches = {"--degrees": degrees or None, "--torque-safe": torque_safe or None,
                    "--torque-fastest": torque_fastest or None}
        named = {**flags, **switches}.items()
        given = [flag for flag, value in named if value is not None and option_name(flag) not in configured]
        if given:
            raise PtpError(f"{jobs[0]}: {', '.join(given)} apply to waypoint files given directly; the job file sets them")
        return read_job(jobs[0])
    if robot is None:
        raise PtpError("ptp batch: waypoint files need --robot (or give a job file, JOB.toml)")
    return direct_job(
        targets, robot, out or Path("out/batch"), config, method, accel or "paper", rate or 0.0, degrees,
        verify is not False, zone[0] or "through", zone[1], torque_safe, torque_fastest,
    )


def option_name(flag: str) -> str:
    """The parameter name of a flag: --torque-safe is torque_safe, --verify/--no-verify is verify."""
    return flag.split("/")[0].lstrip("-").replace("-", "_")


@contextlib.contextmanager
def batch_progress(total: int) -> Iterator[Callable[[Any], None]]:
    """Report each finished input as a log line on stderr, under a progress bar when stderr is a terminal."""
    from ptp_tui.batch.report import log_line

    if not sys.stderr.isatty():
        yield lambda outcome: print(log_line(outcome), file=sys.stderr, flush=True)
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    columns = (TextColumn("planning"), BarColumn(), MofNCompleteColumn(), TextColumn("{task.fields[failed]} failed"))
    with Progress(*columns, TimeRemainingColumn(), console=Console(stderr=True)) as bar:
        task = bar.add_task("planning", total=total, failed=0)
        failed = 0

        def report(outcome: Any) -> None:
            nonlocal failed
            failed += outcome.status == "error"
            bar.console.print(log_line(outcome), markup=False, highlight=False, style="red" if outcome.status == "error" else None)
            bar.update(task, advance=1, failed=failed)

        yield report


@app.command()
def tui(
    ctx: typer.Context,
    path: Annotated[
        Path | None,
        typer.Argument(
            help="A results folder (every segments*.parquet under it) or a waypoint file (needs --robot). "
            "Without it: the paper's Table 6 (on paper6 unless --robot says otherwise)."
        ),
    ] = None,
    robot: Annotated[
        str | None, typer.Option("--robot", "-r", help="Robot to plan a waypoint file on (see `ptp robots`).")
    ] = None,
    config: ConfigOpt = None,
    method: Annotated[
        list[str] | None,
        typer.Option("--method", "-m", help="Method to plan with; repeat for more. Default: all.", **choices(METHOD_NAMES)),
    ] = None,
    accel: AccelOpt = "paper",
    blend: BlendOpt = "through",
    tolerance: ToleranceOpt = None,
    degrees: Annotated[bool, typer.Option("--degrees", help="The file's angles are in degrees.")] = False,
    torque_safe: Annotated[
        bool, typer.Option("--torque-safe", help="Slow down segments beyond rated torque until they pass.")
    ] = False,
) -> None:
    """Browse trajectories, segments, joints and plots in a terminal UI, and try what-if changes."""
    from ptp_tui.api import METHODS
    from ptp_tui.robot import load_robot
    from ptp_tui.tui import has_terminal
    from ptp_tui.tui.session import EXAMPLE, EXAMPLE_ROBOT, Session
    from ptp_tui.waypoints import read_waypoints

    methods = tuple(check_methods(method or list(METHODS)))
    check_blend(list(methods), blend, tolerance)
    if path is not None and not path.exists():
        fail(f"{path}: no such results folder or waypoint file", 1)
    if path is not None and path.is_dir() and robot is not None:
        from ptp_tui.config import from_config

        if "robot" not in from_config(ctx):  # a configured robot is ignored for a results folder
            fail(f"{path} is a results folder; --robot applies to a waypoint file", 2)
    if path is not None and not path.is_dir() and robot is None:
        fail(f"{path}: a waypoint file needs --robot ROBOT (see `ptp robots`), or give a results folder", 2)
    if not has_terminal():
        fail("ptp tui needs a terminal (stdin and stdout are not one); for scripts and cron use ptp plan", 2)
    session = Session()
    if path is not None and path.is_dir():
        guarded(1, lambda: session.add_results(path))
    else:
        source = EXAMPLE if path is None else path
        bot = guarded(2, lambda: load_robot(robot or EXAMPLE_ROBOT))
        points = guarded(1, lambda: read_waypoints(source, bot.joint_names, bot.position_limits, degrees, bot.prismatic))
        plan = (str(source), points.positions, bot, config, methods, accel, blend, tolerance, torque_safe)
        guarded(2, lambda: session.add_plans(*plan, later=True))  # the slow methods plan on screen
    from ptp_tui.tui.app import PtpApp

    PtpApp(session).run()


app.command()(export)  # the export commands live in their own module
app.command()(plot)


def main() -> None:
    """Console entry point."""
    # numpy's BLAS starts a thread per core at import, 0.03 s of CPU; ptp's linear algebra is on 6 x 6 matrices
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    # A command makes most of its objects once, importing modules: the collector walked them after every 700 new
    # objects, 0.05 s of a 1.2 s plan. After 100,000 it still runs in a long TUI session or batch, MBs apart.
    gc.set_threshold(100_000, 10, 10)
    try:
        app(prog_name="ptp")  # the same usage lines and completion variable under python -m ptp_tui
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        sys.exit(130)
    except Exception as exc:  # a bug, not a user error: one line, the traceback only with --debug
        if state["debug"]:
            raise
        error_line(f"internal error ({type(exc).__name__}: {exc}); rerun with --debug and report it")
        sys.exit(1)
    finally:  # what is left goes with the process: Python's collections at exit would walk it, 0.07 to 0.1 s
        gc.freeze()
