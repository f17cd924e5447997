"""`ptp export`: every trajectory of a results folder in one format, written atomically, nothing replaced
that the user did not ask for."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Callable

from ptp_tui.atomic import replace_all
from ptp_tui.errors import PtpError
from ptp_tui.export import csv_grid, ros2, urscript
from ptp_tui.export.grid import check_rate, sample_grid
from ptp_tui.export.written import Written, check_targets, read_written

FORMATS = ("csv", "ros2", "urscript")
DEFAULT_RATE = 500.0  # Hz: the UR e-Series cycle; KUKA RSI and ABB EGM run at 250 Hz, many PLCs at 1000 Hz
Writer = Callable[[Path], None]
Plan = list[tuple[Written, list[Path]]]  # every trajectory and the files it goes to


def plan_export(
    out_dir: Path, fmt: str, rate: float | None, degrees: bool, dest: Path | None, robot: str | None = None
) -> Plan:
    """Read every trajectory of `out_dir` and check what the format cannot serve (robot, rate, grid size)
    before the first file is written."""
    check_options(fmt, rate, degrees)
    written = read_written(out_dir, robot)
    dest = out_dir / "export" if dest is None else dest
    if dest.exists() and not dest.is_dir():
        raise PtpError(f"{dest}: exists and is not a folder; give --out a folder to write the exports in")
    for item in written:
        if fmt == "urscript":
            urscript.check_robot(item.robot, rate)
        traj = item.trajectory
        what = f"{item.source} ({item.method})"
        check_rate(DEFAULT_RATE if rate is None else rate, traj.total_time, len(traj.joint_names), what)
    return [(item, _paths(item, fmt, dest)) for item in written]


def write_export(plan: Plan, fmt: str, rate: float | None, degrees: bool, force: bool) -> list[Path]:
    """Sample each trajectory and replace its files together, one trajectory at a time (memory holds one grid);
    no file is replaced without --force."""
    check_targets([path for _, paths in plan for path in paths], force)
    for item, paths in plan:
        replace_all(dict(zip(paths, _writers(item, fmt, rate, degrees))))  # a write error names the file
    return [path for _, paths in plan for path in paths]


def check_options(fmt: str, rate: float | None, degrees: bool) -> None:
    """Refuse an unknown format, or a unit or rate the format cannot carry, before anything is read."""
    if fmt not in FORMATS:
        raise PtpError(f"--format {fmt!r} is unknown; expected one of {', '.join(FORMATS)}")
    if degrees and fmt != "csv":
        raise PtpError(f"--degrees applies to --format csv; {fmt} is in radians, as its receiver expects")
    if rate is not None and not (math.isfinite(rate) and rate > 0):
        raise PtpError(f"--rate must be a positive number of Hz (got {rate:g})")
    if fmt == "ros2" and rate is not None:
        ros2.check_period(rate)


def _paths(item: Written, fmt: str, dest: Path) -> list[Path]:
    """Where the files of one trajectory in `fmt` go."""
    endings = {"csv": [".csv"], "urscript": [".script"], "ros2": [".trajectory.yaml", ".goal.yaml", ".trajectory.json"]}
    return [dest / f"{item.name}{ending}" for ending in endings[fmt]]


def _writers(item: Written, fmt: str, rate: float | None, degrees: bool) -> list[Writer]:
    """The functions that write the files of one trajectory in `fmt`, in the order of `_paths`."""
    grid = sample_grid(item, DEFAULT_RATE if rate is None else rate)
    if fmt == "csv":
        frame = csv_grid.csv_frame(grid, item.trajectory.joint_names, item.robot.prismatic, degrees)
        return [lambda tmp: frame.write_csv(tmp)]
    if fmt == "urscript":
        return [_text(urscript.program(grid, item.name, item.source, item.method))]
    names = item.trajectory.joint_names
    return [lambda tmp: ros2.write_yaml(grid, names, tmp), lambda tmp: ros2.write_yaml(grid, names, tmp, goal=True),
            lambda tmp: ros2.write_json(grid, names, tmp)]


def _text(text: str) -> Writer:
    return lambda tmp: tmp.write_text(text, encoding="utf-8")
