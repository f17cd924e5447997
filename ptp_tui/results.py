"""Parquet results: the samples and segments schemas, reading trajectories back, atomic writes.

`segments` holds one row per segment and joint with the segment's exact profile
(phase times, planned velocity, acceleration and jerk), so a trajectory read back
from it evaluates exactly like the one that was planned, at any rate.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, fields, replace
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np
import polars as pl

from ptp_tui.atomic import replace_all, write_reason
from ptp_tui.continuous import ContinuousTrajectory, Motions
from ptp_tui.dataset import companion, plan_paths
from ptp_tui.errors import PtpError, WriteError
from ptp_tui.motion import Motion
from ptp_tui.planner import SegmentLimits, Trajectory
from ptp_tui.profile import Profiles, UnevenProfiles
from ptp_tui.robot import Robot

# Names repeated on many rows (files, methods, joints, robots) are categorical: polars and parquet hold each name
# once and a small code per row, 4 instead of 16 bytes in memory and several times quicker to write (200,000
# segments: 0.1 s less); every reader sees the same strings. Older results hold them as String, read alike.
NAME = pl.Categorical()
SAMPLE_SCHEMA = {
    "source": NAME, "method": NAME, "segment": pl.Int32, "t": pl.Float64, "joint": NAME,
    "q": pl.Float64, "qd": pl.Float64, "qdd": pl.Float64, "qddd": pl.Float64,
    "torque": pl.Float64, "torque_share": pl.Float64,  # robots with a model only (null otherwise)
}
# What a run was planned with (null where unknown), so written results can be re-planned.
RUN_COLUMNS = {
    "robot": NAME, "robot_folder": NAME, "config": NAME, "accel": NAME,
    "torque_margin": pl.Float64, "accel_time": pl.Float64,
    "urdf_limits": NAME,  # the sheet's gaps filled from the URDF's <limit>, e.g. "elbow: rated_torque, max_speed"
    "tolerance": NAME, "torque_safe": pl.Boolean,  # --tolerance as written and --torque-safe, as runs.parquet has them
}
# Continuous trajectories (null for point-to-point rows): the blend, each segment's exact motion (its
# start, duration, start position, velocity and acceleration, 7 phase durations and jerks per joint), and at the
# waypoint the segment ends on, the velocity and acceleration it is passed with, the deviation left
# there (zone blending) and the deviation allowed.
CONTINUOUS_COLUMNS = {
    "blend": NAME, "motion_start": pl.Float64, "motion_duration": pl.Float64,
    "motion_q0": pl.Float64, "motion_qd0": pl.Float64, "motion_qdd0": pl.Float64,
    "phase_durations": pl.List(pl.Float64), "phase_jerks": pl.List(pl.Float64),
    "qd_end": pl.Float64, "qdd_end": pl.Float64, "deviation_end": pl.Float64, "tolerance_end": pl.Float64,
}
SEGMENT_SCHEMA = {
    "source": NAME, "method": NAME, "segment": pl.Int32, "joint": NAME, "joint_index": pl.Int32,
    "q_start": pl.Float64, "q_end": pl.Float64, "displacement": pl.Float64, "dsf": pl.Float64,
    "v_limit": pl.Float64, "a_limit": pl.Float64, "j_limit": pl.Float64,
    "vsf": pl.Float64, "asf": pl.Float64, "jsf": pl.Float64,
    "vsf_o": pl.Float64, "asf_o": pl.Float64, "jsf_o": pl.Float64,
    "max_joint": NAME, "v_limited_by": NAME, "a_limited_by": NAME, "j_limited_by": NAME,
    "planned_velocity": pl.Float64, "planned_acceleration": pl.Float64, "planned_jerk": pl.Float64,
    "start_time": pl.Float64, "duration": pl.Float64,
    "t_jerk": pl.Float64, "t_acc": pl.Float64, "t_cruise": pl.Float64,
    "profile_distance": pl.Float64, "peak_velocity": pl.Float64, "peak_acceleration": pl.Float64,
    **RUN_COLUMNS,
    **CONTINUOUS_COLUMNS,
}
# Plans as fast as rated torque allows (--torque-fastest, torque_fastest.py): only their tables carry these
# columns, so every other run's tables keep their columns and bits. The run's mode; per joint the braking
# halves' acceleration and jerk limits and per segment the braking half's profile (a_limit, j_limit and
# the other profile columns are the accelerating half's; both halves share v_limit and the peak velocity).
FASTEST_RUN = {"torque_fastest": pl.Boolean}
BRAKE_LIMITS = {"brake_a_limit": "acceleration", "brake_j_limit": "jerk"}
BRAKE_PROFILE = ("brake_jerk", "brake_t_jerk", "brake_t_acc", "brake_peak_acceleration")
FASTEST_COLUMNS = {**FASTEST_RUN, **dict.fromkeys((*BRAKE_LIMITS, *BRAKE_PROFILE), pl.Float64)}
PROFILE_COLUMNS = {
    "distance": "profile_distance", "jerk": "planned_jerk", "t_jerk": "t_jerk", "t_acc": "t_acc",
    "t_cruise": "t_cruise", "peak_acceleration": "peak_acceleration", "peak_velocity": "peak_velocity",
}


# Units of the columns of every table (a column not listed is a name, a flag or a count; verify.parquet's
# value and limit are in the row's own `unit`). Positions are in metres for prismatic joints.
SEGMENT_NUMBERING = "segment k runs from waypoint k-1 to waypoint k, counted from 1; waypoint 0 is the start"
_Q, _V = "rad (m if prismatic)", "rad/s (m/s if prismatic)"
_A, _J = "rad/s^2 (m/s^2 if prismatic)", "rad/s^3 (m/s^3 if prismatic)"
COLUMN_UNITS = {
    "t": "s", "q": _Q, "qd": _V, "qdd": _A, "qddd": _J, "torque": "N m", "torque_share": "1 (|torque| / rated torque)",
    "q_start": _Q, "q_end": _Q, "displacement": _Q, "profile_distance": _Q, "deviation_end": _Q, "tolerance_end": _Q,
    "motion_q0": _Q,
    "v_limit": _V, "planned_velocity": _V, "peak_velocity": _V, "motion_qd0": _V, "qd_end": _V,
    "a_limit": _A, "planned_acceleration": _A, "peak_acceleration": _A, "motion_qdd0": _A, "qdd_end": _A,
    "j_limit": _J, "planned_jerk": _J, "phase_jerks": _J,
    "brake_a_limit": _A, "brake_peak_acceleration": _A, "brake_j_limit": _J, "brake_jerk": _J,
    **dict.fromkeys(("dsf", "vsf", "asf", "jsf", "vsf_o", "asf_o", "jsf_o", "torque_margin", "utilisation"), "1"),
    **dict.fromkeys(("start_time", "duration", "t_jerk", "t_acc", "t_cruise", "accel_time", "motion_start",
                     "motion_duration", "phase_durations", "time", "total_time", "plan_seconds",
                     "brake_t_jerk", "brake_t_acc"), "s"),
    "rate": "Hz",
}

# The most rows (times x joints) one samples table may hold, about 1.2 GB in memory: a rate or a motion
# beyond it is a mistake to report, not a reason to run out of memory.
MAX_SAMPLE_ROWS = 10_000_000


def constant(value: Any, dtype: Any) -> pl.Expr:
    """A column holding `value` on every row: to framed(), which keeps it as one value, not one per row."""
    return pl.lit(value, dtype)


def framed(data: dict[str, Any], schema: dict[str, Any]) -> pl.DataFrame:
    """A frame of `schema` from arrays and Series of one length and constant() columns, which polars stores
    once (a 1.2 M-row segments table is 250 MB smaller and quicker to build)."""
    values = {c: v for c, v in data.items() if not isinstance(v, pl.Expr)}
    frame = pl.DataFrame(values, schema={c: schema[c] for c in values})
    return frame.with_columns(**{c: v for c, v in data.items() if isinstance(v, pl.Expr)}).select(list(schema))


def names_at(names: tuple[str, ...], index: np.ndarray) -> pl.Series:
    """The names at `index` as a NAME column (null at -1), without a Python list per row."""
    index = np.asarray(index)
    return gathered(names, np.where(index >= 0, index, len(names)).astype(np.uint32))


def tiled_names(names: tuple[str, ...], times: int) -> pl.Series:
    """`names` one after the other, `times` over, as a NAME column: the joint of each row of a table by time
    (or segment) and joint."""
    return gathered(names, np.tile(np.arange(len(names), dtype=np.uint32), times))


def gathered(names: tuple[str, ...], codes: np.ndarray) -> pl.Series:
    """The NAME column of `names` (and null after them) at the uint32 `codes`: polars gathers by these as they
    are, where other integers would be converted and checked first."""
    return pl.Series([*names, None], dtype=NAME).gather(pl.Series(codes))


@dataclass(frozen=True)
class RunParameters:
    """What a run was planned with, one field per RUN_COLUMNS column (None: unknown)."""

    robot: str | None = None
    robot_folder: str | None = None
    config: str | None = None  # tabulated robots
    accel: str | None = None  # dynamic robots
    torque_margin: float | None = None
    accel_time: float | None = None
    urdf_limits: str | None = None
    tolerance: str | None = None
    torque_safe: bool | None = None
    torque_fastest: bool | None = None  # True, or None: not a --torque-fastest run (FASTEST_RUN)

    def columns(self) -> dict[str, pl.Expr]:
        """The RUN_COLUMNS, each repeated on every row of a frame (null where unknown)."""
        return {col: constant(getattr(self, col), dtype) for col, dtype in RUN_COLUMNS.items()}

    def fastest(self, frame: pl.DataFrame) -> pl.DataFrame:
        """`frame` with the torque_fastest column if this run is one (FASTEST_RUN; other runs' tables lack it)."""
        return frame.with_columns(constant(True, pl.Boolean).alias("torque_fastest")) if self.torque_fastest else frame

    @classmethod
    def from_row(cls, row: Mapping[str, Any]) -> RunParameters:
        """The parameters a written row records (segments, verify or runs; a column it lacks is unknown)."""
        return cls(**{col: row.get(col) for col in (*RUN_COLUMNS, *FASTEST_RUN)})


UNKNOWN = RunParameters()


def owned(names: tuple[str, ...], rows: np.ndarray) -> pl.Series | pl.Expr:
    """A NAME column of consecutive blocks of `rows` rows, the i-th named names[i]; for one block a constant()."""
    if len(names) == 1:
        return constant(names[0], NAME)
    return names_at(names, np.repeat(np.arange(len(names)), rows))



def check_sample_rows(traj: Trajectory, rate: float, source: str) -> None:
    """Refuse, before any time is spent on it, a samples table of more than MAX_SAMPLE_ROWS rows."""
    rows = (traj.total_time * rate + 1) * len(traj.joint_names)
    if rows > MAX_SAMPLE_ROWS:
        raise PtpError(
            f"{source}: {traj.total_time:.6g} s sampled at {rate:g} Hz is {rows:.3g} rows, more than {MAX_SAMPLE_ROWS:.0e}; "
            "lower the sample rate, or use 0 (segments.parquet holds the exact trajectory)"
        )


def check_segment_samples(traj: Motion, rate: float, source: str) -> None:
    """Refuse, before any time is spent on it, a segment whose samples alone are more than MAX_SAMPLE_ROWS rows
    (samples.parquet is written chunk by chunk of whole segments, `samples_chunked`; a segment is never split)."""
    longest = float(np.max(traj.durations, initial=0.0))
    rows = (longest * rate + 1) * len(traj.joint_names)
    if rows > MAX_SAMPLE_ROWS:
        raise PtpError(
            f"{source}: a segment of {longest:.6g} s sampled at {rate:g} Hz is {rows:.3g} rows, more than "
            f"{MAX_SAMPLE_ROWS:.0e}; lower the sample rate, or use 0 (segments.parquet holds the exact trajectory)"
        )


def samples_chunked(trajs: list[Motion], rate: float, source: str, robot: Robot | None = None) -> pl.LazyFrame:
    """The samples_frame of every trajectory, made chunk by chunk of whole segments as polars' streaming sink
    pulls them (verify_chunks splits the times exactly): a samples.parquet of any length in bounded memory."""
    from polars.io.plugins import register_io_source

    from ptp_tui.verify_chunks import chunks

    def rows(columns: list[str] | None, predicate: pl.Expr | None, n_rows: int | None, size: int | None) -> Iterator[pl.DataFrame]:
        for traj in trajs:
            for chunk in chunks(traj, (rate,), 1, 0.0):  # no points inside phases, no edges: sample_times' times
                yield sample_rows(traj, chunk.times, source, robot)

    return register_io_source(rows, schema=SAMPLE_SCHEMA)


def samples_frame(traj: Trajectory, rate: float, source: str, robot: Robot | None = None) -> pl.DataFrame:
    """Long-format samples at `rate` Hz plus every phase boundary and waypoint time; on a `robot` with a model,
    the joint torque and its share of rated torque at each."""
    check_sample_rows(traj, rate, source)
    return sample_rows(traj, traj.sample_times(rate), source, robot)


def sample_rows(traj: Motion, t: np.ndarray, source: str, robot: Robot | None = None) -> pl.DataFrame:
    """The samples table's rows at times `t` (sorted)."""
    state = traj.evaluate(t)
    n_t, n_j = state.q.shape
    torque, share = sample_torques(robot, state)
    return framed(
        {
            "source": constant(source, NAME),
            "method": constant(traj.method, NAME),
            "segment": np.repeat((traj.segment_at(t) + 1).astype(np.int32), n_j),
            "t": np.repeat(t, n_j),
            "joint": tiled_names(traj.joint_names, n_t),
            "q": state.q.ravel(), "qd": state.qd.ravel(), "qdd": state.qdd.ravel(), "qddd": state.qddd.ravel(),
            "torque": torque, "torque_share": share,
        },
        SAMPLE_SCHEMA,
    )


def sample_torques(robot: Robot | None, state: Any) -> tuple[Any, Any]:
    """Per sample and joint (flat), the joint torque (verify.joint_torques: RNEA plus friction) and |torque| over
    rated torque; None (null columns) for robots without a model, null shares for joints without a rating."""
    if robot is None or not robot.has_dynamics:
        return None, None
    from ptp_tui.verify import joint_torques

    tau = joint_torques(robot, state)
    rated = np.array([np.nan if j.rated_torque is None else j.rated_torque for j in robot.joints])
    return tau.ravel(), pl.Series(np.abs(tau / rated).ravel()).fill_nan(None)


def run_parameters(
    robot: Robot, config: str | None, accel: str, tolerance: str | None = None, torque_safe: bool = False,
    torque_fastest: bool = False,
) -> RunParameters:
    """The parameters of a plan on `robot`: config for tabulated robots, accel for dynamic ones."""
    return RunParameters(
        robot.name, str(robot.folder.resolve()),
        None if robot.has_dynamics else (config or robot.default_config), accel if robot.has_dynamics else None,
        robot.torque_margin, robot.accel_time, robot.urdf_limits, tolerance, torque_safe,
        torque_fastest or None,  # other runs record nothing of it (their tables and runs rows as before)
    )


def segments_frame(traj: Motion, source: str, run: RunParameters = UNKNOWN) -> pl.DataFrame:
    """One row per segment and joint: displacements, limits, scale factors, the exact profile and `run`'s parameters."""
    return segments_frames([(source, traj)], run)


def segments_frames(planned: list[tuple[str, Motion]], run: RunParameters = UNKNOWN) -> pl.DataFrame:
    """The segments rows of many (source, trajectory) pairs in one frame, in their order: polars costs about a
    millisecond a frame, most of a small input's rows, so a batch frames a part's inputs together. Continuous
    trajectories, uneven ones (their braking columns) and point-to-point ones of other joints are framed one by one."""
    trajs = [traj for _, traj in planned]
    alone = any(t.blend is not None or t.braking is not None for t in trajs) or len({t.joint_names for t in trajs}) > 1
    if len(planned) > 1 and alone:
        return pl.concat([segments_frames([one], run) for one in planned], how="diagonal_relaxed")
    if trajs[0].blend is not None:
        return continuous_segments_frame(trajs[0], planned[0][0], run)
    names, n_j = trajs[0].joint_names, len(trajs[0].joint_names)
    sizes = np.array([t.dsf.shape[0] for t in trajs])

    def joined(part: Callable[[Trajectory], np.ndarray]) -> np.ndarray:
        return part(trajs[0]) if len(trajs) == 1 else np.concatenate([part(t) for t in trajs])  # one: no copy

    limiting = joined(lambda t: np.where((t.max_joint >= 0)[:, None], t.limiting_joints, -1))
    factors = joined(lambda t: t.operational_factors)
    each = {  # per segment, repeated on its joints' rows below
        "segment": joined(lambda t: np.arange(1, t.dsf.shape[0] + 1, dtype=np.int32)),
        "vsf_o": factors[:, 0], "asf_o": factors[:, 1], "jsf_o": factors[:, 2],
        "max_joint": names_at(names, joined(lambda t: t.max_joint)),
        "v_limited_by": names_at(names, limiting[:, 0]),
        "a_limited_by": names_at(names, limiting[:, 1]),
        "j_limited_by": names_at(names, limiting[:, 2]),
        "planned_velocity": joined(lambda t: t.planned.velocity[:, 0]),
        "planned_acceleration": joined(lambda t: t.planned.acceleration[:, 0]),
        "start_time": joined(lambda t: t.start_times), "duration": joined(lambda t: t.profiles.duration),
        **{col: joined(lambda t, f=field: getattr(t.profiles, f)) for field, col in PROFILE_COLUMNS.items()},
    }
    data = {
        "source": owned(tuple(source for source, _ in planned), sizes * n_j),
        "method": owned(tuple(t.method for t in trajs), sizes * n_j),
        "joint": tiled_names(names, int(sizes.sum())),
        "joint_index": np.tile(np.arange(n_j, dtype=np.int32), sizes.sum()),
        "q_start": joined(lambda t: t.waypoints[:-1].ravel()), "q_end": joined(lambda t: t.waypoints[1:].ravel()),
        "displacement": joined(lambda t: t.displacement.ravel()), "dsf": joined(lambda t: t.dsf.ravel()),
        "v_limit": joined(lambda t: t.limits.velocity.ravel()), "a_limit": joined(lambda t: t.limits.acceleration.ravel()),
        "j_limit": joined(lambda t: t.limits.jerk.ravel()),
        "vsf": joined(lambda t: t.vsf.ravel()), "asf": joined(lambda t: t.asf.ravel()), "jsf": joined(lambda t: t.jsf.ravel()),
        **per_row(each, n_j),
        **run.columns(),
        **{col: constant(None, dtype) for col, dtype in CONTINUOUS_COLUMNS.items()},
    }
    return run.fastest(braking_columns(trajs[0], framed(data, SEGMENT_SCHEMA)))


def braking_columns(traj: Trajectory, frame: pl.DataFrame) -> pl.DataFrame:
    """`frame` with the braking halves' limits and profiles (BRAKE_LIMITS, BRAKE_PROFILE) of a trajectory on
    uneven profiles (`planner.plan_uneven`); other trajectories' frames as they are."""
    if traj.braking is None:
        return frame
    n_j = len(traj.joint_names)
    limits = {col: pl.Series(col, getattr(traj.braking, q).ravel()) for col, q in BRAKE_LIMITS.items()}
    profile = per_row({col: getattr(traj.profiles, col) for col in BRAKE_PROFILE}, n_j, FASTEST_COLUMNS)
    return frame.with_columns(**limits, **profile)


def per_row(each: dict[str, Any], n_j: int, schema: dict[str, Any] = SEGMENT_SCHEMA) -> dict[str, pl.Series]:
    """Per-segment columns repeated on each of a segment's `n_j` joint rows, by one polars gather of the frame's rows
    (one copy; gathering column by column converted the row numbers once per column)."""
    frame = pl.DataFrame(each, schema={c: schema[c] for c in each})
    rows = pl.Series(np.repeat(np.arange(frame.height, dtype=np.uint32), n_j))
    return {s.name: s for s in frame[rows].get_columns()}


def same_type(found: Any, wanted: Any) -> bool:
    """Whether a column read back has the type a schema gives it; names may be String or NAME (older results)."""
    names = (pl.String, NAME)
    return found == wanted or (found in names and wanted in names)


def check_segments(frame: pl.DataFrame, columns: tuple[str, ...]) -> None:
    """Segments rows of one (source, method) that were cut short, edited or written by something else are a
    user error naming the trajectory, not a crash or a NaN: every `column` present, typed and finite, every
    segment holding one row per joint."""
    what = "segments table"
    if frame.height and {"source", "method"} <= set(frame.columns):
        what = f"segments of {frame['source'][0]} ({frame['method'][0]})"
    missing = [c for c in columns if c not in frame.columns]
    if missing or frame.is_empty():
        raise PtpError(f"{what}: {'missing column(s) ' + ', '.join(missing) if missing else 'no rows'}; plan it again")
    schema = {**SEGMENT_SCHEMA, **FASTEST_COLUMNS}
    wrong = [c for c in columns if not same_type(frame.schema[c], schema[c])]
    if wrong:
        raise PtpError(f"{what}: column(s) {', '.join(wrong)} not of the segments schema's type; plan it again")
    numbers = [c for c in columns if schema[c] == pl.Float64]
    if not frame.select(pl.all_horizontal(pl.col(numbers).is_finite().fill_null(False)).all()).item():
        raise PtpError(f"{what}: empty, NaN or infinite values; plan it again")
    keys = [c for c in ("source", "method", "segment", "joint", "joint_index") if c in columns]
    if frame.select(pl.any_horizontal(pl.col(keys).is_null()).any()).item():
        raise PtpError(f"{what}: rows without their {', '.join(keys)}; plan it again")
    if frame["segment"].min() == 0:
        raise PtpError(f"{what}: segments counted from 0, as ptp_tui wrote them before 0.2; plan it again")
    n_j = int(frame["joint_index"].max()) + 1
    n_s = int(frame["segment"].max())  # counted from 1 (SEGMENT_NUMBERING)
    cells = frame.select(pl.struct("segment", "joint_index").n_unique()).item()
    if frame.height != n_s * n_j or cells != n_s * n_j or frame["segment"].min() != 1 or frame["joint_index"].min() != 0:
        raise PtpError(f"{what}: {frame.height} rows, not one per segment and joint ({n_s} x {n_j}); plan it again")
    pairs = frame.select("joint_index", "joint").unique() if "joint" in columns else None
    if pairs is not None and (pairs.height != n_j or pairs["joint"].n_unique() != n_j):
        raise PtpError(f"{what}: joint names that do not match joint_index one to one; plan it again")


POINT_TO_POINT_COLUMNS = (
    "source", "method", "segment", "joint", "joint_index", "q_start", "q_end", "dsf", "v_limit", "a_limit", "j_limit",
    "vsf", "asf", "jsf", "max_joint", "planned_velocity", "planned_acceleration", "start_time", *PROFILE_COLUMNS.values(),
)


def trajectory_from_segments(frame: pl.DataFrame) -> Trajectory | ContinuousTrajectory:
    """Rebuild the exact trajectory of one (source, method) from its segments rows."""
    if frame.height and "blend" in frame.columns and frame["blend"][0] is not None:
        return continuous_from_segments(frame)
    check_segments(frame, POINT_TO_POINT_COLUMNS)
    frame = frame.sort("segment", "joint_index")
    n_j = int(frame["joint_index"].max()) + 1
    n_s = frame.height // n_j
    first = frame.filter(pl.col("joint_index") == 0)
    names = tuple(frame["joint"][:n_j].to_list())

    def grid(col: str) -> np.ndarray:
        return frame[col].to_numpy().reshape(n_s, n_j)

    def column(col: str) -> np.ndarray:
        return first[col].to_numpy()

    index = {name: i for i, name in enumerate(names)}  # a damaged table may name a joint twice: the last counts
    max_joint = first["max_joint"].replace_strict(index, default=-1, return_dtype=pl.Int64).fill_null(-1).to_numpy()
    waypoints = np.vstack([grid("q_start"), grid("q_end")[-1:]])
    profiles = Profiles(**{field: column(col) for field, col in PROFILE_COLUMNS.items()})
    braking = None
    if BRAKE_PROFILE[0] in frame.columns and frame[BRAKE_PROFILE[0]][0] is not None:  # on uneven profiles
        check_segments(frame, (*BRAKE_LIMITS, *BRAKE_PROFILE))
        profiles = UnevenProfiles(**vars(profiles), **{col: column(col) for col in BRAKE_PROFILE})
        braking = SegmentLimits(grid("v_limit"), *(grid(col) for col in BRAKE_LIMITS))
    return Trajectory(
        joint_names=names,
        waypoints=waypoints,
        method=str(first["method"][0]),
        limits=SegmentLimits(grid("v_limit"), grid("a_limit"), grid("j_limit")),
        max_joint=max_joint,
        dsf=grid("dsf"), vsf=grid("vsf"), asf=grid("asf"), jsf=grid("jsf"),
        planned=SegmentLimits(*(column(c)[:, None] for c in ("planned_velocity", "planned_acceleration", "planned_jerk"))),
        profiles=profiles,
        start_times=column("start_time"),
        braking=braking,
    )


def continuous_segments_frame(traj: ContinuousTrajectory, source: str, run: RunParameters = UNKNOWN) -> pl.DataFrame:
    """The segments rows of a continuous trajectory: the point-to-point columns that apply, and its own."""
    n_s, n_j = traj.n_segments, len(traj.joint_names)
    rows = n_s * n_j
    m, passing = traj.motions, traj.passing
    data: dict[str, Any] = {col: constant(None, dtype) for col, dtype in SEGMENT_SCHEMA.items()}
    data.update({
        "source": constant(source, NAME), "method": constant(traj.method, NAME),
        "segment": np.repeat(np.arange(1, n_s + 1), n_j).astype(np.int32),
        "joint": tiled_names(traj.joint_names, n_s),
        "joint_index": np.tile(np.arange(n_j), n_s).astype(np.int32),
        "q_start": traj.waypoints[:-1].ravel(), "q_end": traj.waypoints[1:].ravel(),
        "displacement": traj.displacement.ravel(),
        "v_limit": traj.limits.velocity.ravel(), "a_limit": traj.limits.acceleration.ravel(),
        "j_limit": traj.limits.jerk.ravel(),
        "start_time": np.repeat(traj.start_times, n_j), "duration": np.repeat(traj.durations, n_j),
        "blend": constant(traj.blend, NAME),
        "motion_start": np.repeat(m.start, n_j), "motion_duration": np.repeat(m.duration, n_j),
        "motion_q0": m.p0.ravel(), "motion_qd0": m.v0.ravel(), "motion_qdd0": m.a0.ravel(),
        "phase_durations": phase_lists(m.t, rows), "phase_jerks": phase_lists(m.j, rows),
        "qd_end": passing.qd[1:].ravel(), "qdd_end": passing.qdd[1:].ravel(),
        "deviation_end": traj.deviation[1:].ravel(), "tolerance_end": traj.tolerance[1:].ravel(),
    })
    data.update(run.columns())
    return run.fastest(framed(data, SEGMENT_SCHEMA))


def phase_lists(values: np.ndarray, rows: int) -> pl.Series:
    """Per row, its phases' values (n_seg, n_joints, n_phases) as a List column, without Python lists."""
    return pl.Series(np.ascontiguousarray(values.reshape(rows, -1))).cast(pl.List(pl.Float64))


def continuous_from_segments(frame: pl.DataFrame) -> ContinuousTrajectory:
    """Rebuild the exact continuous trajectory of one (source, method) from its segments rows."""
    frame = frame.sort("segment", "joint_index")
    n_j = int(frame["joint_index"].max()) + 1
    n_s = frame.height // n_j
    first = frame.filter(pl.col("joint_index") == 0)

    def grid(col: str) -> np.ndarray:
        return frame[col].to_numpy().reshape(n_s, n_j)

    def phases(col: str) -> np.ndarray:
        return frame[col].explode().to_numpy().astype(float).reshape(n_s, n_j, -1)

    start, duration = first["motion_start"].to_numpy(), first["motion_duration"].to_numpy()
    written = "motion_q0" in frame.columns and frame["motion_q0"].null_count() == 0  # older results: q_start
    motions = Motions(start, duration, grid("motion_q0" if written else "q_start"), grid("motion_qd0"), grid("motion_qdd0"),
                      phases("phase_durations"), phases("phase_jerks"))
    return ContinuousTrajectory(
        joint_names=tuple(frame["joint"][:n_j].to_list()),
        waypoints=np.vstack([grid("q_start"), grid("q_end")[-1:]]),
        limits=SegmentLimits(grid("v_limit"), grid("a_limit"), grid("j_limit")),
        blend=str(first["blend"][0]),
        motions=motions,
        waypoint_times=np.concatenate([first["start_time"].to_numpy(), motions.end[-1:]]),
        tolerance=np.vstack([np.zeros((1, n_j)), grid("tolerance_end")]),
        method=str(first["method"][0]),
    )


# lz4 (parquet's LZ4_RAW, which polars, DuckDB and Arrow read): most columns are doubles of full precision, which
# no codec shrinks much, and zstd spent its time trying: 200,000 6-DOF segments are 70.5 MB instead of 57.9 (zstd
# level 1) and the whole `ptp plan` takes 10 % less CPU. No reader filters on column statistics (0.05 s more).
PARQUET_OPTIONS: dict[str, Any] = {"compression": "lz4", "statistics": False}


def write_atomic(frame: pl.DataFrame, path: Path, metadata: dict[str, str] | None = None) -> None:
    """Write parquet (with optional key-value `metadata`) under a temporary name in the same folder, fsync, rename."""
    write_all_atomic({Path(path): frame}, metadata)


def write_all_atomic(
    frames: dict[Path, pl.DataFrame | pl.LazyFrame], metadata: dict[str, str] | None = None,
    before_rename: Callable[[], None] = lambda: None, own: dict[Path, dict[str, str]] | None = None,
) -> None:
    """Replace several parquet files together: each is written and synced under a temporary name in its folder
    before the first is renamed into place, so a full disk or an interrupt leaves the old files, never a mix.

    `before_rename` runs once all are written (a worker checks there that it may still write). Every file
    carries the project version and its columns' units in its metadata, beside `metadata` and its `own`
    entries (by path). Any write error is a WriteError naming the file."""
    def writer(path: Path, frame: pl.DataFrame | pl.LazyFrame) -> Callable[[Path], None]:
        def write(tmp: Path) -> None:
            extra = {**table_metadata(frame), **(metadata or {}), **(own or {}).get(path, {})}
            if isinstance(frame, pl.LazyFrame):  # streamed: made chunk by chunk as it is written
                frame.sink_parquet(tmp, metadata=extra, **PARQUET_OPTIONS)
            else:
                frame.write_parquet(tmp, metadata=extra, **PARQUET_OPTIONS)
        return write

    replace_all({Path(p): writer(Path(p), f) for p, f in frames.items()}, before_rename, (OSError, pl.exceptions.PolarsError))


def table_metadata(frame: pl.DataFrame | pl.LazyFrame) -> dict[str, str]:
    """The parquet metadata every table carries: ptp_version, ptp_units (column: unit, as JSON) and how
    segments are numbered."""
    from ptp_tui import __version__

    units = {c: COLUMN_UNITS[c] for c in frame.collect_schema().names() if c in COLUMN_UNITS}
    return {"ptp_version": __version__, "ptp_units": json.dumps(units), "ptp_segments": SEGMENT_NUMBERING}




def write_plan(
    trajs: list[Motion], out: Path, rate: float, source: str, run: RunParameters = UNKNOWN, reports: list | None = None,
    robot: Robot | None = None,
) -> None:
    """Write the segments (with the `run` parameters), at a positive rate the samples (with torques on a `robot`
    with a model), and the verification `reports` of every trajectory (a samples or verify.parquet of an earlier
    run that this one lacks is removed)."""
    if out.exists() and not out.is_dir():
        raise PtpError(f"{out}: exists and is not a folder; give --out a folder to write the results in")
    paths = plan_paths(out)
    frames = {  # all built before any is written, so an error here writes nothing
        paths["segments"]: pl.concat([segments_frame(t, source, run) for t in trajs], how="diagonal_relaxed"),
        paths["samples"]: samples_chunked(trajs, rate, source, robot) if rate > 0 else None,
        paths["verify"]: verify_chunked(reports, source, run) if reports else None,
    }
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise WriteError(f"cannot write results: {out}: {write_reason(exc)}") from None
    write_all_atomic({path: frame for path, frame in frames.items() if frame is not None})
    for path, frame in frames.items():
        if frame is None:
            path.unlink(missing_ok=True)  # left by an earlier run, it would not match these segments


def write_rechecks(results: list, out_dir: Path) -> None:
    """Write the reports of `ptp verify` as verify<part>.parquet, beside each segments<part>.parquet of `out_dir`."""
    parts: dict[Path, list] = {}
    for r in results:
        run = run_parameters(r.robot, r.config, r.accel, r.tolerance, r.torque_safe, r.torque_fastest)
        parts.setdefault(r.segments, []).append(verify_frame(r.report, r.source, run))
    for segments, frames in parts.items():
        write_atomic(pl.concat(frames, how="diagonal_relaxed"), companion(segments, "verify"))


# Batch runs (`ptp batch`, batch/): one row per input and method of a job's latest run.
RUNS_SCHEMA = {
    "source": pl.String, "method": pl.String, "status": pl.String, "error": pl.String, "verified": pl.Boolean,
    "content_hash": pl.String, "n_segments": pl.Int32, "total_time": pl.Float64,
    "plan_seconds": pl.Float64, "planned_at": pl.Datetime("us", "UTC"),
    "job": pl.String, "robot": pl.String, "config": pl.String, "accel": pl.String,
    "blend": pl.String, "tolerance": pl.String, "rate": pl.Float64, "verify": pl.Boolean, "degrees": pl.Boolean,
    "torque_safe": pl.Boolean, "urdf_limits": pl.String,
}


@dataclass(frozen=True)
class RunRow:
    """One input planned with one method in a batch run: a row of runs.parquet (RUNS_SCHEMA), less the job's
    own columns, which are the job's (runs_frame adds them)."""

    source: str
    method: str
    status: str  # ok, error, or skipped (unchanged since its last success)
    run: RunParameters
    content_hash: str | None = None
    n_segments: int | None = None
    total_time: float | None = None
    plan_seconds: float | None = None
    planned_at: datetime | None = None
    verified: bool | None = None
    error: str | None = None

    def flat(self) -> dict[str, Any]:
        """The row as one mapping, its run's parameters first (how runs_frame and a part's metadata take it)."""
        return {**vars(self.run), **{f.name: getattr(self, f.name) for f in fields(self) if f.name != "run"}}

    @classmethod
    def from_flat(cls, data: Mapping[str, Any]) -> RunRow:
        """A row from its flat mapping (a key it lacks is None; planned_at may be ISO 8601 text, as JSON has it)."""
        own = {f.name: data.get(f.name) for f in fields(cls) if f.name != "run"}
        if isinstance(own["planned_at"], str):
            own["planned_at"] = datetime.fromisoformat(own["planned_at"])
        return cls(run=RunParameters.from_row(data), **own)


def runs_frame(rows: Sequence[RunRow], **job: Any) -> pl.DataFrame:
    """The runs table: a row per RunRow, with the `job` columns (its name, blend, rate, ...) on every row; a column
    neither gives is null."""
    flat = ({**row.flat(), **job} for row in rows)
    return pl.DataFrame([{col: values.get(col) for col in RUNS_SCHEMA} for values in flat], schema=RUNS_SCHEMA)


# Verification (verify.py): for every trajectory, segment, joint and quantity, the worst sample.
VERIFY_SCHEMA = {
    "source": NAME, "method": NAME, "segment": pl.Int32, "joint": NAME, "quantity": NAME,
    "unit": NAME, "value": pl.Float64, "limit": pl.Float64, "utilisation": pl.Float64, "time": pl.Float64,
    "passed": pl.Boolean, **RUN_COLUMNS,
}


def verify_chunked(reports: list, source: str, run: RunParameters = UNKNOWN, segments: int = 5_000) -> pl.LazyFrame:
    """The verify_frame of every report, made `segments` segments at a time as polars' streaming sink pulls
    them: verify.parquet of 10^5 segments (6 million rows) without its whole frame in memory."""
    from polars.io.plugins import register_io_source

    def rows(columns: list[str] | None, predicate: pl.Expr | None, n_rows: int | None, size: int | None) -> Iterator[pl.DataFrame]:
        for report in reports:
            for first in range(0, report.n_segments, segments):
                yield verify_frame(report, source, run, slice(first, first + segments))

    return register_io_source(rows, schema={**VERIFY_SCHEMA, **(FASTEST_RUN if run.torque_fastest else {})})


def verify_frame(report: Any, source: str, run: RunParameters = UNKNOWN, part: slice = slice(None)) -> pl.DataFrame:
    """A `verify.VerifyReport` as rows by segment, joint and quantity: worst value, limit, utilisation, time, pass
    (of the segments in `part` only, numbered as in the whole report)."""
    first = part.indices(report.n_segments)[0]
    if part != slice(None):
        report = replace(report, **{f: getattr(report, f)[:, part] for f in ("value", "limit", "utilisation", "time")})
    frame = verify_frames([(source, report)], run)
    return frame.with_columns((pl.col("segment") + first).cast(pl.Int32)) if first else frame


def verify_frames(reports: list[tuple[str, Any]], run: RunParameters = UNKNOWN) -> pl.DataFrame:
    """The rows of many (source, report) pairs in one frame, in their order (as segments_frames, one frame a part);
    reports of other joints or checks are framed one by one."""
    from ptp_tui.verify import UNITS

    first = reports[0][1]
    if len({(r.joint_names, r.quantities) for _, r in reports}) > 1:
        return pl.concat([verify_frames([one], run) for one in reports])
    n_q, n_j = first.value.shape[0], first.value.shape[2]
    sizes = np.array([r.value.shape[1] for _, r in reports])

    def flat(field: str) -> np.ndarray:
        parts = [np.transpose(getattr(r, field), (1, 2, 0)).ravel() for _, r in reports]
        return parts[0] if len(parts) == 1 else np.concatenate(parts)

    quantity = np.tile(np.arange(n_q), sizes.sum() * n_j)
    data = {
        "source": owned(tuple(source for source, _ in reports), sizes * n_j * n_q),
        "method": owned(tuple(r.method for _, r in reports), sizes * n_j * n_q),
        "segment": np.concatenate([np.repeat(np.arange(1, n_s + 1), n_j * n_q) for n_s in sizes]).astype(np.int32),
        "joint": names_at(first.joint_names, np.tile(np.repeat(np.arange(n_j), n_q), sizes.sum())),
        "quantity": names_at(first.quantities, quantity),
        "unit": names_at(tuple(UNITS[q] for q in first.quantities), quantity),
        "value": flat("value"), "limit": flat("limit"), "utilisation": flat("utilisation"),
        "time": flat("time"), "passed": flat("passed"),
    }
    data.update(run.columns())
    return run.fastest(framed(data, VERIFY_SCHEMA))
