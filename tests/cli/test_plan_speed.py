"""The fast paths of one big plan give exactly what the plain paths give: polars' CSV reading of a large
waypoint file the same bits and the same messages as numpy's, and `import ptp_tui.cli` loads no heavy library."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui import waypoints
from ptp_tui.errors import PtpError
from ptp_tui.waypoints import read_waypoints

NAMES = ("J1", "J2", "J3")
FORMATS = ("{!r}", "{:.17g}", "{:g}", "{:.3e}", "{:+.6f}", "{:.0f}.")


def read(path: Path, large: int) -> np.ndarray:
    """The waypoints of `path`, polars reading bodies of at least `large` characters."""
    old, waypoints.LARGE = waypoints.LARGE, large
    try:
        return read_waypoints(path, NAMES).positions
    finally:
        waypoints.LARGE = old


@settings(max_examples=60, deadline=None)
@given(
    values=st.lists(st.floats(-1e3, 1e3, allow_nan=False), min_size=6, max_size=60),
    fmt=st.sampled_from(FORMATS), sep=st.sampled_from([",", ";", "\t"]), space=st.booleans(),
)
def test_polars_reads_the_bits_numpy_reads(tmp_path_factory, values, fmt, sep, space) -> None:
    """Any plain numeric body (any float format, separator, a space after it) reads bit for bit alike."""
    rows = len(values) // 3
    cells = [fmt.format(v) for v in values[: rows * 3]]
    body = "\n".join((sep + " " * space).join(cells[i : i + 3]) for i in range(0, len(cells), 3))
    path = tmp_path_factory.mktemp("w") / "w.csv"
    path.write_text(sep.join(NAMES) + "\n" + body + "\n")
    try:
        plain = read(path, 1 << 60)
    except PtpError:  # steps too large to plan: the same refusal either way
        with pytest.raises(PtpError):
            read(path, 0)
        return
    fast = read(path, 0)
    assert fast.flags["C_CONTIGUOUS"] and fast.dtype == plain.dtype
    assert np.array_equal(fast.view(np.int64), plain.view(np.int64))


@pytest.mark.parametrize("body", [
    "1,2,3\n\n4,5,6\n",  # a blank line
    "1,2,3\n# note\n4,5,6  # end\n",  # comments
    "1,2,3\n4,5\n",  # a short row
    "1,2,3\n4,5,6,7\n",  # a long row
    "1,2,3\n4,x,6\n",  # not a number
    '1,2,3\n"4",5,6\n',  # quoted
    "1,2,3\n4,nan,6\n",  # not finite
    "1,2,3\n4 ,5,6\n",  # a space before the separator
    "1,2,3\n4,,6\n",  # an empty cell
])
def test_odd_bodies_read_or_refused_as_numpy_does(tmp_path, body) -> None:
    """What polars refuses or reads otherwise goes to numpy: the same rows, or the same error line."""
    path = tmp_path / "w.csv"
    path.write_text("J1,J2,J3\n" + body)
    outcomes = []
    for large in (1 << 60, 0):
        try:
            outcomes.append(read(path, large).tolist())
        except PtpError as exc:
            outcomes.append(str(exc))
    assert outcomes[0] == outcomes[1]


def test_cli_import_loads_no_heavy_library() -> None:
    """`import ptp_tui.cli`, every command's start-up, loads none of pinocchio, polars, textual or pandas."""
    code = "import sys, ptp_tui.cli; print(sorted({'pinocchio', 'polars', 'textual', 'pandas'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_segments_table_repeats_each_segment_on_its_joint_rows(paper6) -> None:
    """Per-segment columns gathered once per joint row hold the plan's own bits, and the table re-plans exactly."""
    from ptp_tui.api import plan_robot
    from ptp_tui.results import segments_frame, trajectory_from_segments

    points = np.cumsum(np.random.default_rng(3).uniform(-1, 1, (40, 6)), axis=0)
    points[5] = points[4]  # a segment where nothing moves: no max joint
    traj = plan_robot(paper6, points, "proposed")
    frame = segments_frame(traj, "s")
    n_j = len(traj.joint_names)
    assert np.array_equal(frame["duration"].to_numpy(), np.repeat(traj.durations, n_j))
    assert np.array_equal(frame["segment"].to_numpy(), np.repeat(np.arange(1, 40), n_j))
    names = [None if k < 0 else traj.joint_names[k] for k in traj.max_joint]
    assert frame["max_joint"].to_list() == [name for name in names for _ in range(n_j)]
    t = np.linspace(0, traj.total_time, 997)
    again = trajectory_from_segments(frame).evaluate(t)
    assert all(np.array_equal(getattr(again, f), getattr(traj.evaluate(t), f)) for f in ("q", "qd", "qdd", "qddd"))
