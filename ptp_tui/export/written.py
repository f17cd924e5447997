"""The trajectories of a results folder (`ptp plan --out`, `ptp batch`, the TUI) and where their exports go."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


from ptp_tui.continuous import ContinuousTrajectory
from ptp_tui.dataset import input_name, plan_paths, segment_files
from ptp_tui.errors import PtpError
from ptp_tui.planner import Trajectory
from ptp_tui.consistency import read_parquet
from ptp_tui.dataset_read import part_trajectories
from ptp_tui.robot import Robot


@dataclass(frozen=True)
class Written:
    """One trajectory of a results folder, the robot it was planned for, and the name its exports take."""

    name: str  # "<input>.<method>": the input's name in a batch (dataset.input_name) or file stem, then the method
    source: str
    method: str
    trajectory: Trajectory | ContinuousTrajectory
    robot: Robot


def read_written(out_dir: Path, robot: str | None = None) -> list[Written]:
    """Every (source, method) trajectory of every segments*.parquet in `out_dir`, with its recorded robot (or
    `robot`, a name or folder, where given)."""
    if not out_dir.is_dir():
        raise PtpError(f"{out_dir}: no such folder; give a folder `ptp plan --out`, `ptp batch` or the TUI wrote")
    files = segment_files(out_dir)
    if not files:
        raise PtpError(f"{out_dir}: no segments*.parquet; give a folder `ptp plan --out`, `ptp batch` or the TUI wrote")
    robots: dict[tuple, Robot] = {}
    written = [w for path in files for w in _read_part(out_dir, path, robot, robots)]
    names = [w.name for w in written]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise PtpError(f"{out_dir}: more than one trajectory would be exported as {', '.join(twice)}; "
                       "export their folders apart")
    return written


def _read_part(out_dir: Path, path: Path, robot: str | None, robots: dict[tuple, Robot]) -> list[Written]:
    """The trajectories of one segments file, each named for its input (its batch name or file stem) and method."""
    batch = path.name != plan_paths(path.parent)["segments"].name  # a batch part holds many inputs
    return [
        Written(f"{input_name(w.source) if batch else Path(w.source).stem}.{w.method}", w.source, w.method,
                w.trajectory, bot)
        for w, bot in part_trajectories(out_dir, path, read_parquet(path), robot, robots)
    ]


def check_targets(paths: list[Path], force: bool) -> None:
    """Refuse to replace a file the user did not name: an existing export needs --force."""
    for path in paths:
        if path.is_dir() or (path.exists() and not force):
            raise PtpError(f"{path}: exists; pass --force to replace it, or --out another folder")
