"""Fuzzing: random and mutated files for every reader, random parameters for the planner.

The only exception that may escape is the project's own PtpError; whatever is accepted
must plan to finite numbers. Bounded in CI; PTP_EXAMPLES raises the number of examples.
"""

import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import polars as pl
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from conftest import ROOT, TABLE6
from ptp_tui.api import METHODS as PLAN_ROBOT_METHODS
from ptp_tui.api import plan_robot
from ptp_tui.errors import PtpError
from ptp_tui.planner import METHODS, SegmentLimits, plan
from ptp_tui.robot import load_robot
from ptp_tui.waypoints import read_waypoints

PLANAR2 = ROOT / "tests" / "data" / "robots" / "planar2"
SHEETS = [ROOT / "robots" / "paper6" / "robot.toml", PLANAR2 / "robot.toml"]
TOML_VALUES = [
    "0", "-1", "0.0", "-0.5", "1e-300", "1e400", "nan", "inf", "-inf", "true", '"text"', '""', "[]", "[1, 2]",
    "[[1]]", "{}", "{ a = 1 }", "1979-05-27", "07:32:00", '"J1"', "[0.0, 0.0, -9.81]", "99999999999999999999",
]
CSV_TOKENS = [
    *"0123456789", ".", ",", ";", "\t", " ", "-", "+", "e", "#", "\n", "\r\n", "\r", "\ufeff", "nan", "inf", "x",
    "J1", "J2", "J6", "j1", "j7", "1e308", "é", "\x00",
]


def only_ptp_error(action: Callable[[], object]) -> object | None:
    """Run `action`: a PtpError is a fine answer to bad input; any other exception fails the test."""
    try:
        return action()
    except PtpError as exc:
        assert str(exc).strip(), "a PtpError needs a message"
        return None


@st.composite
def mutated(draw, text: str) -> str:
    """`text` after a few random edits: lines dropped, repeated, swapped or cut, characters inserted."""
    lines = text.splitlines(keepends=True)
    for _ in range(draw(st.integers(1, 4))):
        if not lines:
            break
        k = draw(st.integers(0, len(lines) - 1))
        edit = draw(st.sampled_from(["drop", "repeat", "swap", "cut", "insert"]))
        if edit == "drop":
            del lines[k]
        elif edit == "repeat":
            lines.insert(k, lines[k])
        elif edit == "swap":
            m = draw(st.integers(0, len(lines) - 1))
            lines[k], lines[m] = lines[m], lines[k]
        elif edit == "cut":
            lines[k] = lines[k][: draw(st.integers(0, len(lines[k])))]
        else:
            at = draw(st.integers(0, len(lines[k])))
            lines[k] = lines[k][:at] + draw(st.text(max_size=5)) + lines[k][at:]
    return "".join(lines)


@st.composite
def toml_value_swapped(draw, text: str) -> str:
    """`text` with the value of one `key = value` line replaced by a random TOML value."""
    lines = text.splitlines()
    keyed = [i for i, ln in enumerate(lines) if "=" in ln and not ln.lstrip().startswith("#")]
    k = draw(st.sampled_from(keyed))
    key = lines[k].split("=", 1)[0]
    lines[k] = f"{key}= {draw(st.sampled_from(TOML_VALUES))}"
    return "\n".join(lines) + "\n"


def waypoint_file(folder: Path, name: str, content: str | bytes) -> Path:
    path = folder / name
    path.write_bytes(content.encode("utf-8", "surrogatepass") if isinstance(content, str) else content)
    return path


def read_and_plan(path: Path, robot, degrees: bool) -> None:
    """Read a waypoint file for `robot`; whatever is accepted plans to finite numbers or a PtpError."""
    points = only_ptp_error(lambda: read_waypoints(path, robot.joint_names, robot.position_limits, degrees))
    if points is None:
        return
    assert points.positions.shape[1] == robot.n_joints and np.isfinite(points.positions).all()
    traj = only_ptp_error(lambda: plan_robot(robot, points.positions))
    if traj is not None:
        assert np.isfinite(traj.durations).all()
        assert np.isfinite(traj.evaluate(traj.phase_times()).qd).all()


csv_text = st.lists(st.sampled_from(CSV_TOKENS), max_size=80).map("".join)


@given(st.one_of(csv_text, mutated(TABLE6.read_text()), st.binary(max_size=200)), st.booleans())
def test_random_and_mutated_waypoint_csv(paper6, content, degrees):
    with tempfile.TemporaryDirectory() as folder:
        read_and_plan(waypoint_file(Path(folder), "wp.csv", content), paper6, degrees)


@given(csv_text.map(lambda s: "shoulder,elbow\n" + s), st.booleans())
def test_random_waypoints_for_a_robot_with_dynamics_and_position_limits(content, degrees):
    robot = load_robot(PLANAR2)
    with tempfile.TemporaryDirectory() as folder:
        read_and_plan(waypoint_file(Path(folder), "wp.csv", content), robot, degrees)


COLUMN_VALUES = {
    "float": st.floats(allow_nan=True, allow_infinity=True),
    "int": st.integers(-(2**63), 2**63 - 1),
    "str": st.text(max_size=3),
    "bool": st.booleans(),
    "null": st.none(),
}


@st.composite
def parquet_frames(draw) -> pl.DataFrame:
    """A frame of random columns (joint names or not, any type, nulls) and 0 to 4 rows."""
    names = draw(st.lists(st.sampled_from(["J1", "J2", "J3", "J4", "J5", "J6", "j1", "x", ""]), max_size=7, unique=True))
    rows = draw(st.integers(0, 4))
    data = {}
    for name in names:
        kind = draw(st.sampled_from(sorted(COLUMN_VALUES)))
        values = draw(st.lists(COLUMN_VALUES[kind] | st.none(), min_size=rows, max_size=rows))
        data[name] = pl.Series(name, values, dtype={"float": pl.Float64, "int": pl.Int64}.get(kind))
    return pl.DataFrame(data)


@given(parquet_frames(), st.booleans())
def test_random_parquet_waypoints(paper6, frame, degrees):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "wp.parquet"
        frame.write_parquet(path)
        read_and_plan(path, paper6, degrees)


@given(st.data())
def test_corrupted_parquet_waypoints(paper6, data):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "wp.parquet"
        pl.DataFrame({f"J{i}": [0.0, 0.1 * i, 0.0] for i in range(1, 7)}).write_parquet(path)
        raw = bytearray(path.read_bytes())
        for _ in range(data.draw(st.integers(1, 8))):
            raw[data.draw(st.integers(0, len(raw) - 1))] = data.draw(st.integers(0, 255))
        path.write_bytes(bytes(raw[: data.draw(st.integers(0, len(raw)))]))
        read_and_plan(path, paper6, False)


def load_and_plan_robot(folder: Path) -> None:
    """Load a robot folder; a robot that loads plans a short move or gives a PtpError."""
    robot = only_ptp_error(lambda: load_robot(folder))
    if robot is None:
        return
    low, high = robot.position_limits
    start = np.clip(robot.home if robot.home is not None else np.zeros(robot.n_joints), low, high)
    end = np.clip(start + 0.3, low, high)
    traj = only_ptp_error(lambda: plan_robot(robot, np.vstack([start, end, start])))
    if traj is not None:
        assert np.isfinite(traj.durations).all()


def copied_robot(sheet: Path, folder: Path, text: str) -> Path:
    """A copy of the robot folder of `sheet` whose drive sheet reads `text`."""
    target = folder / "robot"
    shutil.copytree(sheet.parent, target)
    (target / "robot.toml").write_text(text, encoding="utf-8", errors="surrogatepass")
    return target


@given(st.sampled_from(SHEETS).flatmap(lambda s: st.tuples(st.just(s), mutated(s.read_text()))))
def test_mutated_robot_sheets(case):
    sheet, text = case
    with tempfile.TemporaryDirectory() as folder:
        load_and_plan_robot(copied_robot(sheet, Path(folder), text))


@given(st.sampled_from(SHEETS).flatmap(lambda s: st.tuples(st.just(s), toml_value_swapped(s.read_text()))))
def test_robot_sheets_with_a_wrong_value(case):
    sheet, text = case
    with tempfile.TemporaryDirectory() as folder:
        load_and_plan_robot(copied_robot(sheet, Path(folder), text))


@given(mutated((PLANAR2 / "planar2.urdf").read_text()))
def test_mutated_urdf(text):
    with tempfile.TemporaryDirectory() as folder:
        robot = copied_robot(PLANAR2 / "robot.toml", Path(folder), (PLANAR2 / "robot.toml").read_text())
        (robot / "planar2.urdf").write_text(text, encoding="utf-8", errors="surrogatepass")
        load_and_plan_robot(robot)


def wide(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(np.log10(low), np.log10(high)).map(lambda e: float(10.0**e))


@st.composite
def planner_parameters(draw):
    """Any finite waypoints and any positive finite limits, far beyond the ranges promised to plan."""
    n_j = draw(st.integers(1, 4))
    n_p = draw(st.integers(1, 5))
    coordinate = st.floats(-1e11, 1e11) | st.floats(allow_nan=False, allow_infinity=False)
    wp = draw(hnp.arrays(float, (n_p, n_j), elements=coordinate))
    limit = wide(1e-12, 1e12) | wide(1e-300, 1e300)  # across the planner's range and far beyond it
    lim = [np.tile(draw(hnp.arrays(float, n_j, elements=limit)), (n_p - 1, 1)) for _ in range(3)]
    return wp, SegmentLimits(*lim), draw(st.sampled_from(METHODS))


@given(planner_parameters())
def test_random_planner_parameters_plan_finite_or_raise_ptp_error(params):
    wp, lim, method = params
    traj = only_ptp_error(lambda: plan(wp, lim, tuple(f"j{i}" for i in range(wp.shape[1])), method))
    if traj is None:
        return
    assert np.isfinite(traj.durations).all() and np.isfinite(traj.start_times).all()
    state = traj.evaluate(np.concatenate([traj.phase_times(), traj.waypoint_times]))
    for x in (state.q, state.qd, state.qdd, state.qddd):
        assert np.isfinite(x).all()


@given(st.lists(planner_parameters(), min_size=1, max_size=4))
def test_random_batches_for_plan_many(batch):
    from ptp_tui.planner import plan_many

    n_j = batch[0][0].shape[1]
    batch = [(wp, lim) for wp, lim, _ in batch if wp.shape[1] == n_j]
    trajs = only_ptp_error(lambda: plan_many([wp for wp, _ in batch], [lim for _, lim in batch], tuple("abcd"[:n_j])))
    for traj in trajs or []:
        assert np.isfinite(traj.durations).all()
        assert np.isfinite(traj.evaluate(traj.phase_times()).qd).all()


@given(st.lists(st.sampled_from([*"0123456789.,%-+e ", "nan", "inf", "x"]), max_size=12).map("".join))
def test_random_zone_tolerances(text):
    from ptp_tui.continuous import parse_zone

    only_ptp_error(lambda: parse_zone(text))


@given(
    hnp.arrays(float, (3, 6), elements=st.floats(-1e6, 1e6)),
    st.none() | st.sampled_from(["A", "B", "C"]) | st.text(max_size=3),
    st.sampled_from(["paper", "coupled"]) | st.text(max_size=8),
    st.sampled_from(PLAN_ROBOT_METHODS),
)
def test_random_plan_robot_arguments(paper6, positions, config, accel, method):
    traj = only_ptp_error(lambda: plan_robot(paper6, positions, method, config, accel))
    if traj is not None:
        assert np.isfinite(traj.durations).all()


JOB = ROOT / "jobs" / "paper6_table6.toml"


@given(st.one_of(mutated(JOB.read_text()), toml_value_swapped(JOB.read_text())))
def test_mutated_job_files(text):
    from ptp_tui.batch.job import read_job

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "job.toml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        only_ptp_error(lambda: read_job(path))


def written_segments() -> pl.DataFrame:
    """The segments rows `ptp plan` writes for Table 6 on paper6."""
    from ptp_tui.results import segments_frame

    robot = load_robot("paper6")
    points = read_waypoints(TABLE6, robot.joint_names, robot.position_limits)
    return segments_frame(plan_robot(robot, points.positions), str(TABLE6))


SEGMENTS = written_segments()


@st.composite
def damaged_segments(draw) -> pl.DataFrame:
    """Table 6's segments rows after a few kinds of damage: columns lost or retyped, rows lost, cells emptied."""
    frame = SEGMENTS
    for _ in range(draw(st.integers(1, 3))):
        column = draw(st.sampled_from(frame.columns)) if frame.width else None
        edit = draw(st.sampled_from(["drop column", "drop rows", "nan", "null", "text", "shuffle"]))
        if column is None:
            break
        if edit == "drop column":
            frame = frame.drop(column)
        elif edit == "drop rows":
            keep = draw(st.lists(st.booleans(), min_size=frame.height, max_size=frame.height))
            frame = frame.filter(pl.Series(keep, dtype=pl.Boolean))
        elif edit == "shuffle":
            frame = frame.sample(fraction=1.0, shuffle=True, seed=draw(st.integers(0, 99)))
        elif frame.height:
            row = draw(st.integers(0, frame.height - 1))
            hit = pl.int_range(pl.len()) == row
            if edit == "text":
                frame = frame.with_columns(pl.col(column).cast(pl.String))
            elif edit == "null" or frame.schema[column] != pl.Float64:
                frame = frame.with_columns(pl.when(hit).then(None).otherwise(pl.col(column)).alias(column))
            else:
                frame = frame.with_columns(pl.when(hit).then(float("nan")).otherwise(pl.col(column)).alias(column))
    return frame


@given(damaged_segments())
def test_damaged_segments_tables(frame):
    from ptp_tui.results import trajectory_from_segments

    traj = only_ptp_error(lambda: trajectory_from_segments(frame))
    if traj is not None:
        state = traj.evaluate(np.concatenate([traj.phase_times(), traj.waypoint_times]))
        assert np.isfinite(state.q).all() and np.isfinite(state.qd).all()
