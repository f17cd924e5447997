"""Re-verify written results without re-planning (`ptp verify OUT_DIR`).

A results folder holds `segments<part>.parquet` files, in subfolders too, each with its
`samples<part>.parquet` and `verify<part>.parquet` beside it (dataset.py). Each (source, method) trajectory is rebuilt exactly from
its segments, its robot loaded from the run parameters recorded there (or the one
given), and verified at its own samples' times as well as densely. Where samples exist,
their values must also be the trajectory's at those times, so the samples a user reads
are the motion that was verified.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import polars as pl

from ptp_tui.consistency import (
    check_columns, check_owned, check_runs, check_samples, check_verify, read_parquet, read_samples, read_verify,
)
from ptp_tui.dataset import companion, segment_files
from ptp_tui.dataset_read import part_trajectories
from ptp_tui.errors import PtpError
from ptp_tui.robot import Robot
from ptp_tui.verify import TOLERANCE, VerifyReport, verify_plan

STATE_COLUMNS = ("q", "qd", "qdd", "qddd")


@dataclass(frozen=True)
class Recheck:
    """The verification of one written trajectory, and how far its written samples are from it."""

    segments: Path  # the segments file it was read from
    source: str
    method: str
    robot: Robot
    config: str | None
    accel: str
    tolerance: str | None  # the zone tolerance and the torque-safe and -fastest flags recorded with the run, kept when rewritten
    torque_safe: bool
    torque_fastest: bool
    report: VerifyReport
    sample_error: float | None  # largest |written - evaluated| / (1 + |evaluated|) over q..qddd; None without samples
    sample_time: float | None  # where it is

    @property
    def samples(self) -> Path:
        """The samples file beside its segments file (there or not)."""
        return companion(self.segments, "samples")

    @property
    def samples_ok(self) -> bool:
        return self.sample_error is None or self.sample_error <= TOLERANCE

    @property
    def ok(self) -> bool:
        return self.report.ok and self.samples_ok


def recheck(out_dir: Path, robot: str | None = None) -> list[Recheck]:
    """Verify every trajectory written in `out_dir`; `robot` (name or folder) overrides the recorded one."""
    files = segment_files(out_dir)
    if not files:
        raise PtpError(f"{out_dir}: no segments*.parquet; `ptp verify` reads a folder `ptp plan --out` or `ptp batch` wrote")
    for folder in sorted({f.parent for f in files}):
        check_runs(folder)
    robots: dict[tuple, Robot] = {}
    return [r for f in files for r in _recheck_part(out_dir, f, robot, robots)]


def _recheck_part(out_dir: Path, segments_path: Path, robot: str | None, robots: dict[tuple, Robot]) -> list[Recheck]:
    """The trajectories of one segments part, with the samples and verification of the same part, each
    checked complete and of exactly these trajectories."""
    segments = read_parquet(segments_path)
    samples_path, verify_path = companion(segments_path, "samples"), companion(segments_path, "verify")
    samples = read_samples(samples_path) if samples_path.is_file() else None
    verified = read_verify(verify_path) if verify_path.is_file() else None
    check_columns(segments, {"source": pl.String, "method": pl.String}, segments_path)
    held = set(segments.select("source", "method").unique().iter_rows())
    for table, path in ((samples, samples_path), (verified, verify_path)):
        if table is not None:
            check_owned(table, held, path, segments_path)
    results = []
    for w, bot in part_trajectories(out_dir, segments_path, segments, robot, robots):
        source, method, run, traj = w.source, w.method, w.run, w.trajectory
        mine = (pl.col("source") == source) & (pl.col("method") == method)
        written = None if samples is None else samples.filter(mine)
        if written is not None:
            check_samples(written, traj, source, method, samples_path)
        if verified is not None:
            check_verify(verified.filter(mine), traj, source, method, verify_path)
        times = None if written is None else np.unique(written["t"].to_numpy())
        accel = run.accel or "paper"
        config = run.config if not bot.has_dynamics else None
        report = verify_plan(bot, traj, config, accel, times=times)
        error, when = _sample_error(traj, written) if written is not None and written.height else (None, None)
        recorded = run.tolerance, bool(run.torque_safe), bool(run.torque_fastest)
        results.append(Recheck(segments_path, source, method, bot, config, accel, *recorded, report, error, when))
    return results


def _sample_error(traj: object, written: pl.DataFrame) -> tuple[float, float]:
    """Largest relative difference between written samples and the trajectory at their times, and where."""
    names = list(traj.joint_names)
    wide = {c: written.pivot(on="joint", index="t", values=c).sort("t") for c in STATE_COLUMNS}
    t = wide["q"]["t"].to_numpy()
    state = traj.evaluate(t)
    worst, when = 0.0, 0.0
    for c in STATE_COLUMNS:
        exact = getattr(state, c)
        error = np.nan_to_num(np.abs(wide[c].select(names).to_numpy() - exact) / (1.0 + np.abs(exact)), nan=np.inf)
        if error.size and error.max() > worst:
            worst, when = float(error.max()), float(t[np.unravel_index(error.argmax(), error.shape)[0]])
    return worst, when
