"""Large plain CSV files are parsed straight from their bytes (waypoints._plain_rows): the same rows, line
numbers and errors as numpy's reading of the same text, for plain files and for every odd one that must
leave that path (blank lines, comments, CRLF, a byte-order mark, no header, no final line end)."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui import waypoints
from ptp_tui.errors import PtpError
from ptp_tui.waypoints import read_waypoints

NAMES = ("J1", "J2", "J3", "J4", "J5", "J6")
ROWS = 20_000  # about 2 MB of text: above waypoints.LARGE


def lines_of(rows: np.ndarray, sep: str = ",") -> list[str]:
    return [sep.join(repr(float(x)) for x in row) for row in rows]


def by_numpy(path: Path, monkeypatch: pytest.MonkeyPatch) -> waypoints.Waypoints:
    """The same file read with the polars paths switched off (numpy's loadtxt, then line by line)."""
    with monkeypatch.context() as m:
        m.setattr(waypoints, "LARGE", float("inf"))
        return read_waypoints(path, NAMES)


EDITS = {
    "plain": lambda lines: lines,
    "no final line end": lambda lines: lines,
    "a blank line": lambda lines: lines[:500] + [""] + lines[500:],
    "white space on a line": lambda lines: lines[:500] + ["   "] + lines[500:],
    "a comment line": lambda lines: lines[:7] + ["# note"] + lines[7:],
    "a comment after values": lambda lines: lines[:-1] + [lines[-1] + "  # end"],
    "two blank lines at the end": lambda lines: lines + ["", ""],
}


@pytest.mark.parametrize("edit", EDITS)
@pytest.mark.parametrize("header", [True, False])
def test_a_large_file_reads_as_numpy_reads_it(tmp_path, monkeypatch, edit, header):
    rows = np.cumsum(np.random.default_rng(1).uniform(-3, 3, (ROWS, 6)), axis=0)
    lines = EDITS[edit]((["J1,J2,J3,J4,J5,J6"] if header else []) + lines_of(rows))
    text = "\n".join(lines) + ("" if edit == "no final line end" else "\n")
    path = tmp_path / "wp.csv"
    path.write_text(text)
    fast, slow = read_waypoints(path, NAMES), by_numpy(path, monkeypatch)
    assert (waypoints._plain_rows(path.read_bytes()) is not None) == (edit in ("plain", "no final line end"))
    np.testing.assert_array_equal(fast.positions, rows)
    np.testing.assert_array_equal(slow.positions, rows)
    assert fast.lines == slow.lines
    if edit in ("plain", "no final line end"):
        assert fast.lines == tuple(range(1 + header, 1 + header + ROWS))


@pytest.mark.parametrize("ending", ["\r\n", "\r"])
def test_windows_and_old_mac_line_ends_keep_their_line_numbers(tmp_path, monkeypatch, ending):
    rows = np.cumsum(np.random.default_rng(2).uniform(-3, 3, (ROWS, 6)), axis=0)
    path = tmp_path / "wp.csv"
    path.write_bytes(ending.join(["\ufeffJ1,J2,J3,J4,J5,J6", *lines_of(rows)]).encode() + ending.encode())
    fast = read_waypoints(path, NAMES)
    np.testing.assert_array_equal(fast.positions, rows)
    assert fast.lines == by_numpy(path, monkeypatch).lines == tuple(range(2, ROWS + 2))


@settings(max_examples=20, deadline=None)
@given(st.integers(0, ROWS - 1), st.sampled_from(["x", "1,5", "", "nan", "inf", "1e999", "1.0 2.0"]))
def test_a_bad_cell_anywhere_is_named_as_numpy_names_it(tmp_path_factory, row, cell):
    rows = np.cumsum(np.random.default_rng(3).uniform(-3, 3, (ROWS, 6)), axis=0)
    lines = ["J1,J2,J3,J4,J5,J6", *lines_of(rows)]
    cells = lines[row + 1].split(",")
    cells[2] = cell
    lines[row + 1] = ",".join(cells)
    path = tmp_path_factory.mktemp("bad") / "wp.csv"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(PtpError, match=f"line {row + 2}") as fast:
        read_waypoints(path, NAMES)
    with pytest.raises(PtpError) as slow, pytest.MonkeyPatch.context() as m:
        m.setattr(waypoints, "LARGE", float("inf"))
        read_waypoints(path, NAMES)
    assert str(fast.value) == str(slow.value)
