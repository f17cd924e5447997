"""A TUI session without any UI: the trajectories on screen and what-if re-planning of them.

Physics stays in the library: a what-if change builds a robot with the new torque
margin or acceleration time and calls `pipeline.plan_file` again; widgets only display
what a `Run` holds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property, partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ptp_tui.api import METHODS
from ptp_tui.continuous import ContinuousTrajectory, Zone, parse_zone
from ptp_tui.errors import PtpError
from ptp_tui.options import PlanOptions, check_options
from ptp_tui.pipeline import plan_file
from ptp_tui.planner import Trajectory
from ptp_tui.robot import Robot, load_robot
from ptp_tui.robot_path import package_data
from ptp_tui.dataset_read import Written
from ptp_tui.verify import VerifyReport

if TYPE_CHECKING:
    from ptp_tui.results import RunParameters

EXAMPLE = package_data("jobs") / "table6.csv"  # the paper's Table 6
EXAMPLE_ROBOT = "paper6"


@dataclass(frozen=True, eq=False)
class Run:
    """One trajectory on screen and what it was planned with (robot None: unknown, so no what-if); runs are
    equal only to themselves, so the views can tell a re-planned run from the one they show."""

    source: str
    plan: Trajectory | ContinuousTrajectory | Written  # written results are read when first shown
    robot: Robot | None  # with the run's torque margin and acceleration time
    config: str | None  # tabulated robots' configuration
    accel: str  # acceleration mode of dynamic robots
    blend: str = "through"  # how the continuous method passes waypoints
    zone: Zone | None = None  # the tolerance of zone blending (None: through, or not known)
    tolerance: str | None = None  # that tolerance as the user wrote it (`--tolerance`)
    torque_safe: bool = False  # slowed where needed to stay within rated torque (`--torque-safe`)
    torque_fastest: bool = False  # as fast as rated torque allows (`--torque-fastest`)
    original: Run | None = None  # the run as opened, when this one is a what-if change of it
    note: str = ""  # why the robot is unknown

    @cached_property
    def trajectory(self) -> Trajectory | ContinuousTrajectory:
        """The exact trajectory (read from its file on first use for written results)."""
        return self.plan.load() if isinstance(self.plan, Written) else self.plan

    @property
    def method(self) -> str:
        return self.plan.method

    @property
    def total_time(self) -> float:
        return self.plan.total_time

    @property
    def n_segments(self) -> int:
        return self.plan.n_segments

    @property
    def continuous(self) -> bool:
        return self.method == "continuous"

    @property
    def has_torque(self) -> bool:
        """Joint torques can be computed: the robot is known and has a dynamic model."""
        return self.robot is not None and self.robot.has_dynamics

    @property
    def verification(self) -> VerifyReport | None:
        """Every limit (and, with a dynamic model, the joint torques) checked along the motion; None without the
        robot, or where the check could not run (`verification_error` says why)."""
        return self.checked[0]

    @property
    def verification_error(self) -> str:
        return self.checked[1]

    @property
    def is_checked(self) -> bool:
        """Whether the verification has run (it may take seconds: the app runs it in a worker)."""
        return "checked" in self.__dict__

    @cached_property
    def checked(self) -> tuple[VerifyReport | None, str]:
        """The verification report, or None and why it could not run (a motion too long to sample, say)."""
        if self.robot is None:
            return None, ""
        from ptp_tui.verify import verify_plan

        try:  # as `ptp plan` verifies: a torque-fastest plan against the bounds it was planned under
            return verify_plan(self.robot, self.trajectory, self.config, self.accel), ""
        except PtpError as exc:
            return None, str(exc)

    def settings(self) -> dict[str, Any]:
        """What a what-if change can change, as `Session.change` keywords."""
        bot = self.robot
        return {
            "method": self.method, "config": self.config, "accel": self.accel,
            "torque_margin": bot.torque_margin if bot else None, "accel_time": bot.accel_time if bot else None,
            "blend": self.blend, "tolerance": self.tolerance, "torque_safe": self.torque_safe,
            "torque_fastest": self.torque_fastest,
        }

    def has(self, **settings: Any) -> bool:
        """Whether the run was planned with these `settings` already (a what-if change would change nothing)."""
        current = self.settings()
        return all(current.get(key) == value for key, value in settings.items())

    def keep_check(self, checked: tuple[VerifyReport | None, str]) -> None:
        """Keep a verification computed elsewhere (the app verifies in a child process) as `checked`."""
        self.__dict__["checked"] = checked

    def parameters(self) -> RunParameters:
        """What the run was planned with, as its written results record it."""
        from ptp_tui.results import UNKNOWN, run_parameters

        if self.robot is None:
            return UNKNOWN
        return run_parameters(self.robot, self.config, self.accel, self.tolerance, self.torque_safe, self.torque_fastest)


class Session:
    """The runs on screen; what-if changes replace a run by a re-planned one and remember the original."""

    def __init__(self) -> None:
        self.runs: list[Run] = []
        self.notes: list[str] = []  # problems met while opening, shown once on screen
        self.pending: list[partial[Run]] = []  # plans left for the app to run in a worker, in order

    def add_waypoints(
        self,
        path: str | Path,
        robot: str | Path | Robot,
        config: str | None = None,
        methods: tuple[str, ...] = METHODS,
        accel: str = "paper",
        degrees: bool = False,
        blend: str = "through",
        tolerance: str | None = None,
        torque_safe: bool = False,
        later: bool = False,
    ) -> list[Run]:
        """Read a waypoint file and plan it on `robot` with each method (see `add_plans` for `later`)."""
        from ptp_tui.waypoints import read_waypoints

        bot = robot if isinstance(robot, Robot) else load_robot(robot)
        points = read_waypoints(path, bot.joint_names, bot.position_limits, degrees, bot.prismatic)
        return self.add_plans(
            str(path), points.positions, bot, config, methods, accel, blend, tolerance, torque_safe, later
        )

    def add_plans(
        self,
        source: str,
        positions: np.ndarray,
        robot: Robot,
        config: str | None = None,
        methods: tuple[str, ...] = METHODS,
        accel: str = "paper",
        blend: str = "through",
        tolerance: str | None = None,
        torque_safe: bool = False,
        later: bool = False,
    ) -> list[Run]:
        """Plan `positions` (n_points, n_joints, rad) on `robot` with each method and add the runs; with
        `later`, only the first point-to-point method now (milliseconds) and the others into `pending`."""
        plans = [partial(self.planned, source, positions, robot, m, config, accel, blend, tolerance, torque_safe)
                 for m in methods]
        if later:
            first = next((i for i, m in enumerate(methods) if m != "continuous"), 0)
            self.pending.extend(plans[:first] + plans[first + 1:])
            plans = [plans[first]]
        runs = [plan() for plan in plans]
        self.runs.extend(runs)
        return runs

    @staticmethod
    def planned(
        source: str,
        positions: np.ndarray,
        robot: Robot,
        method: str,
        config: str | None = None,
        accel: str = "paper",
        blend: str = "through",
        tolerance: str | None = None,
        torque_safe: bool = False,
        torque_fastest: bool = False,
    ) -> Run:
        """`positions` planned on `robot` with `method`, as a run (the one way the TUI plans)."""
        config = None if robot.has_dynamics else (config or robot.default_config)
        safe, fast = (flag and robot.has_dynamics for flag in (torque_safe, torque_fastest))
        options = plan_options(method, config, accel, blend, tolerance, safe, fast)
        traj = plan_file(robot, positions, options).runs[0].trajectory
        zone = parse_zone(tolerance) if blend == "zone" and tolerance is not None else None
        return Run(source, traj, robot, config, accel, blend, zone, tolerance, safe, fast)

    def add_results(self, folder: str | Path) -> list[Run]:
        """Read every trajectory written under `folder` and add the runs."""
        from ptp_tui.dataset_read import read_results

        written, problems = read_results(Path(folder))
        self.notes.extend(problems)
        robots: dict[tuple, tuple[Robot | None, str]] = {}
        runs = []
        for w in written:
            key = (w.run.robot, w.run.robot_folder, w.run.torque_margin, w.run.accel_time)
            if key not in robots:
                robots[key] = _written_robot(w.run)
            bot, note = robots[key]
            if bot is not None and w.trajectory is not None and bot.joint_names != w.trajectory.joint_names:
                theirs = ", ".join(w.trajectory.joint_names)
                bot, note = None, f"robot {bot.name}'s joints ({', '.join(bot.joint_names)}) are not the results' ({theirs})"
            blend, tolerance = w.blend or "through", w.run.tolerance
            zone = parse_zone(tolerance) if blend == "zone" and tolerance else None
            runs.append(Run(
                w.source, w, bot, w.run.config, w.run.accel or "paper", blend, zone, tolerance,
                bool(w.run.torque_safe), bool(w.run.torque_fastest), note=note,
            ))
        self.runs.extend(runs)
        return runs

    def change(self, index: int, **changes: Any) -> Run:
        """Re-plan run `index` with changed method, config, accel, torque_margin or accel_time.

        Changing nothing keeps the run; changing everything back restores the run as opened.
        """
        self.runs[index] = self.changed(self.runs[index], **changes)
        return self.runs[index]

    @staticmethod
    def changed(run: Run, **changes: Any) -> Run:
        """What `change` puts in place of `run`, without putting it there."""
        return run if run.has(**changes) else Session.adopt(run, replan(run, **changes))

    @staticmethod
    def adopt(run: Run, new: Run) -> Run:
        """`new` (a re-plan of `run`) as a what-if change of the run as opened, or that run if it is the same."""
        original = run.original or run
        return original if new.settings() == original.settings() else replace(new, original=original)

    def reset(self, index: int) -> Run:
        """Undo every what-if change of run `index`."""
        self.runs[index] = self.runs[index].original or self.runs[index]
        return self.runs[index]

    def comparison(self, index: int) -> list[Run]:
        """Run `index` and the same waypoints with every other method, in METHODS order.

        With the robot known the other methods are planned with the run's parameters;
        otherwise the unchanged runs of the same source stand in.
        """
        run = self.runs[index]
        out = []
        for method in METHODS:
            if method == run.method:
                out.append(run)
            elif run.robot is not None:
                out.append(replan(run, method=method))
            else:
                out.extend(r for r in self.runs if r.source == run.source and r.method == method and not r.original)
        return out

    def save(self, index: int, folder: str | Path, rate: float = 1000.0) -> Path:
        """Write run `index` as segments.parquet, samples.parquet at `rate` Hz and, with its robot known,
        verify.parquet into `folder`."""
        from ptp_tui.dataset import plan_paths
        from ptp_tui.results import write_plan

        run = self.runs[index]
        folder = Path(folder).expanduser()
        if folder.exists() and not folder.is_dir():
            raise PtpError(f"{folder}: exists and is not a folder; choose a folder to save into")
        reports = [run.verification] if run.verification else None
        write_plan([run.trajectory], folder, rate, run.source, run.parameters(), reports, run.robot)
        return plan_paths(folder)["segments"]


def replan(
    run: Run,
    method: str | None = None,
    config: str | None = None,
    accel: str | None = None,
    torque_margin: float | None = None,
    accel_time: float | None = None,
    blend: str | None = None,
    tolerance: str | None = None,
    torque_safe: bool | None = None,
    torque_fastest: bool | None = None,
) -> Run:
    """The run planned again on its waypoints with the given parameters changed."""
    if run.robot is None:
        raise PtpError(f"{run.source}: what-if needs the robot the results were planned with ({run.note})")
    method = method or run.method
    blend = blend or run.blend
    bot = run.robot
    if torque_margin is not None:
        margin = _number("torque margin", torque_margin)
        if not 0.0 <= margin < 1.0:
            raise PtpError(f"torque margin must be a fraction of rated torque in [0, 1), got {margin:g}")
        bot = replace(bot, torque_margin=margin)
    if accel_time is not None:
        time = _number("acceleration time", accel_time)
        if time <= 0.0:
            raise PtpError(f"acceleration time must be positive (seconds), got {time:g}")
        bot = replace(bot, accel_time=time)
    tolerance = run.tolerance if tolerance is None else (tolerance.strip() or None)
    safe = run.torque_safe if torque_safe is None else bool(torque_safe)
    fast = run.torque_fastest if torque_fastest is None else bool(torque_fastest)
    return Session.planned(
        run.source, run.trajectory.waypoints, bot, method, config or run.config, accel or run.accel, blend, tolerance,
        safe, fast,
    )


def plan_options(
    method: str, config: str | None, accel: str, blend: str, tolerance: str | None, torque_safe: bool,
    torque_fastest: bool = False,
) -> PlanOptions:
    """The options of planning one run, checked as `ptp plan` checks its own (options.check_options): blend and
    tolerance count for the continuous method only, the tolerance for zone blending only."""
    continuous = method == "continuous"
    options = PlanOptions(
        (method,), config, accel, blend if continuous else "through",
        tolerance if continuous and blend == "zone" else None, torque_safe=torque_safe, verify=False,
        torque_fastest=torque_fastest,
    )
    return check_options(options, where="what-if")


def _number(what: str, value: Any) -> float:
    """`value` as a finite float, else a PtpError naming `what`."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise PtpError(f"{what}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise PtpError(f"{what} must be a finite number, got {value!r}")
    return number


def _written_robot(run: RunParameters) -> tuple[Robot | None, str]:
    """The robot written results name (their folder first, then the name), with their margin and time."""
    names = [run.robot_folder, run.robot]
    candidates = [n for n in names if n]
    if not candidates:
        return None, "the results do not name their robot"
    problems = []
    for name in candidates:
        try:
            bot = load_robot(name)
        except PtpError as exc:
            problems.append(str(exc))
            continue
        margin, time = run.torque_margin, run.accel_time
        return replace(
            bot,
            torque_margin=bot.torque_margin if margin is None else margin,
            accel_time=bot.accel_time if time is None else time,
        ), ""
    return None, problems[-1]
