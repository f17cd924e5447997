"""Waypoint files: CSV (header of joint names, one waypoint per row) or parquet, to radians.

CSV rules: `#` starts a comment (whole line or after the values); blank lines are
skipped; the separator is a comma, semicolon, tab or white space, whichever the
header uses; the header names the robot's joints (any order) or is j1..jn. A file
with no header is read in the robot's joint order. Degrees are converted once, here.
"""

from __future__ import annotations

import errno
import io
import math
import re
import stat
import warnings
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.planner import MAX_STEP

GENERIC = re.compile(r"^[jJ](\d+)$")
SHOWN = 5  # names an error line lists before "and N more"


@dataclass(frozen=True)
class Waypoints:
    """Validated waypoints in radians, shape (n_points, n_joints), in the robot's joint order."""

    positions: np.ndarray
    joint_names: tuple[str, ...]
    source: str
    lines: tuple[int, ...]  # file line of each waypoint (row number for parquet)


def read_waypoints(
    path: str | Path,
    joint_names: tuple[str, ...],
    limits: tuple[np.ndarray, np.ndarray] | None = None,
    degrees: bool = False,
    prismatic: tuple[bool, ...] | None = None,
) -> Waypoints:
    """Read and check a waypoint file for a robot with these joints and position limits.

    `degrees` converts the angles of revolute joints; the columns of `prismatic` joints stay in metres.
    """
    path = Path(path)
    _check_file(path)
    if path.suffix.lower() == ".parquet":
        header, rows, lines = _parquet_rows(path)
        where = "columns"
    else:
        header, rows, lines, header_line = _csv_rows(path)
        where = f"line {header_line}"
    order = _column_order(path, where, header, rows, joint_names)
    # C order, as the model computes per row; the reader's own writable rows are used as they are when in order
    own = rows.flags.c_contiguous and rows.flags.writeable and order == list(range(rows.shape[1]))
    values = rows if own else np.ascontiguousarray(rows[:, order])
    linear = np.array(prismatic if prismatic is not None else [False] * len(joint_names), bool)
    if degrees:
        values[:, ~linear] = np.deg2rad(values[:, ~linear])
    if len(values) < 2:
        raise PtpError(f"{path}: {len(values)} waypoint(s); a trajectory needs at least two")
    if limits is not None:
        _check_limits(path, values, lines, joint_names, limits, degrees, linear)
    _check_steps(path, values, lines, joint_names)
    return Waypoints(values, tuple(joint_names), str(path), tuple(lines))


def _check_file(path: Path) -> None:
    """A regular file that exists, found without opening it (a FIFO would block), or one line saying why not."""
    try:
        mode = path.stat().st_mode
    except OSError as exc:
        if exc.errno == errno.ENOENT:
            raise PtpError(f"{path}: no such waypoint file") from None
        if exc.errno == errno.ELOOP:
            raise PtpError(f"{path}: a symbolic link loop (too many levels of symbolic links)") from None
        raise PtpError(f"{path}: cannot read: {exc.strerror}") from None
    if stat.S_ISDIR(mode):
        raise PtpError(f"{path}: is a folder; give one waypoint file (ptp batch plans many)")
    if not stat.S_ISREG(mode):
        raise PtpError(f"{path}: not a regular file (a FIFO, socket or device); give a waypoint file")


def _csv_rows(path: Path) -> tuple[list[str] | None, np.ndarray, list[int], int]:
    """Header (None if the first line holds numbers), rows, their line numbers, and the header's line.

    The rows are parsed at once (a large plain file by polars straight from its bytes, else by numpy); only a
    file both refuse is read again line by line, to name the line and cell that is wrong.
    """
    data = _bytes(path)
    plain = _plain_rows(data)
    if plain is not None:
        return plain
    text = _text(path, data)
    found = FIRST_LINE.search(text)
    if found is None:
        raise PtpError(f"{path}: empty file; expected a header of joint names and one waypoint per row")
    header_line = text.count("\n", 0, found.start()) + 1
    content = found.group(1).split("#", 1)[0].strip()
    sep = _separator(content)
    first = _split(content, sep)
    header = None if all(_is_number(c) for c in first) else first
    if header is not None and "" in header:
        col = header.index("") + 1
        raise PtpError(f"{path}: line {header_line}: column {col} of the header has no name (a separator too many?)")
    start = found.end() + 1 if header is not None else found.start()
    first_line = header_line + (header is not None)
    body = text[start:]
    rows = _parse(body, sep, len(first))
    if rows is None:
        rows, lines = _rows_by_line(path, body, first_line, sep, header, len(first))
        return header, rows, lines, header_line
    if len(rows) == body.rstrip().count("\n") + bool(body.strip()):
        return header, rows, list(range(first_line, first_line + len(rows))), header_line
    lines = [n for n, line in enumerate(body.split("\n"), start=first_line) if line.split("#", 1)[0].strip()]
    return header, rows, lines, header_line


FIRST_LINE = re.compile(r"^[ \t\f\v]*([^#\s][^\n]*)$", re.MULTILINE)  # the first line that holds more than a comment
BLANK_LINES = re.compile(r"^[ \t\f\v]*(#[^\n]*)?$", re.MULTILINE)  # lines numpy would not skip as empty
NUMBER = re.compile(r"[+-]?(\d+\.?\d*([eE][+-]?\d+)?|\.\d+([eE][+-]?\d+)?|inf(inity)?|nan)", re.IGNORECASE | re.ASCII)
BOM = "\ufeff"


def _bytes(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError as exc:
        raise PtpError(f"{path}: cannot read: {exc.strerror}") from None


def _plain_rows(data: bytes) -> tuple[list[str] | None, np.ndarray, list[int], int] | None:
    """The rows of a large file of plain ASCII lines (a header or numbers on the first line, then one waypoint
    on every line) parsed straight from its bytes, as _csv_rows would (without its copies of the text); None
    for any other file."""
    end = data.find(b"\n")
    if end < 0 or len(data) < LARGE or not data.isascii() or b"\r" in data:
        return None
    content = data[:end].decode().strip()
    sep = _separator(content)
    first = _split(content, sep)
    header = None if all(_is_number(c) for c in first) else first
    if not content or (header is not None and "" in header):
        return None
    start = 1 + (header is not None)  # the line of the first waypoint
    rows = _parse_large(data, sep, len(first), start - 1)
    lines = data.count(b"\n") + (not data.endswith(b"\n")) - (start - 1)
    if rows is None or len(rows) != lines:  # fewer rows: blank lines, which polars skips
        return None
    return header, rows, list(range(start, start + len(rows))), 1


def _text(path: Path, data: bytes) -> str:
    """The file as text with one line end, without byte-order marks; not UTF-8 (UTF-16 among others) is an error."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise PtpError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    nul = text.find("\x00")
    if nul >= 0:
        raise PtpError(f"{path}: not a UTF-8 text file (a NUL character at byte {data.find(0)}; UTF-16?)")
    return text.lstrip(BOM).replace("\r\n", "\n").replace("\r", "\n")


def _parse(body: str, sep: str | None, width: int) -> np.ndarray | None:
    """Every row of the body at once, (n_rows, width); None where numpy refuses it or a value is not finite.

    A large file is read by polars' CSV reader first (several times faster); lines of white space (and
    comments) numpy does not skip are blanked only when it needs that.
    """
    rows = _parse_large(body, sep, width)
    if rows is not None:
        return rows
    for blank in (False, True):
        text = BLANK_LINES.sub("", body) if blank else body
        if not text.strip():
            return np.zeros((0, width))
        try:
            with warnings.catch_warnings():  # only comments: no rows, found line by line below
                warnings.simplefilter("ignore", UserWarning)
                rows = np.loadtxt(io.StringIO(text), delimiter=sep, comments="#", ndmin=2, dtype=float)
        except ValueError:
            continue
        return rows if rows.shape[1] == width and np.isfinite(rows).all() else None
    return None


LARGE = 1 << 20  # characters of a body worth importing polars for


def _parse_large(body: str | bytes, sep: str | None, width: int, skip: int = 0) -> np.ndarray | None:
    """A large body of plain separated numbers (after its first `skip` lines) read by polars (the same correctly
    rounded bits as numpy); None for anything else (comments, blank lines, quotes, a bad cell), which numpy then
    reads or refuses."""
    if len(body) < LARGE or sep is None:
        return None
    import polars as pl

    schema = {f"c{i}": pl.Float64 for i in range(width)}
    try:
        data = body if isinstance(body, bytes) else body.encode()
        frame = pl.read_csv(data, has_header=False, skip_rows=skip, separator=sep, schema=schema, quote_char=None)
    except Exception:  # polars raises several types; numpy reads the body again and names what is wrong
        return None
    rows = np.ascontiguousarray(frame.to_numpy())
    return rows if frame.null_count().sum_horizontal().item() == 0 and np.isfinite(rows).all() else None


def _rows_by_line(
    path: Path, body: str, first_line: int, sep: str | None, header: list[str] | None, width: int
) -> tuple[np.ndarray, list[int]]:
    """Rows and their line numbers, line by line, raising on the first line that is wrong."""
    rows, lines = [], []
    for n, line in enumerate(body.split("\n"), start=first_line):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        cells = _split(line, sep)
        if len(cells) != width:
            raise PtpError(f"{path}: line {n}: {len(cells)} values, expected {width} (one per column of the header)")
        rows.append([_cell(path, n, i, c, header) for i, c in enumerate(cells)])
        lines.append(n)
    return np.array(rows, float).reshape(len(rows), width), lines


def _separator(line: str) -> str | None:
    for sep in (",", ";", "\t"):
        if sep in line:
            return sep
    return None


def _split(line: str, sep: str | None) -> list[str]:
    return [c.strip() for c in line.split(sep)]


def _is_number(cell: str) -> bool:
    """What numpy's and polars' CSV readers take as a number (not Python's 1_5 or full-width digits)."""
    return NUMBER.fullmatch(cell) is not None


def _cell(path: Path, line: int, col: int, cell: str, header: list[str] | None) -> float:
    name = header[col] if header else f"column {col + 1}"
    if not _is_number(cell):
        hint = " (decimal comma? use '.')" if re.fullmatch(r"-?\d+,\d+", cell) else ""
        raise PtpError(f"{path}: line {line}, {name}: {cell!r} is not a number{hint}")
    value = float(cell)
    if not math.isfinite(value):
        raise PtpError(f"{path}: line {line}, {name}: {cell} is not a finite number")
    return value


def _parquet_rows(path: Path) -> tuple[list[str], np.ndarray, list[int]]:
    """Header and rows of a parquet file of numeric columns; the first cell that is not a finite number is named."""
    import polars as pl

    try:
        frame = pl.read_parquet(path)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{path}: not a readable parquet file: {_short(str(exc))}") from None
    header = list(frame.columns)
    numeric = [dtype.is_numeric() for dtype in frame.dtypes]
    numbers = [pl.col(c).cast(pl.Float64) for c, ok in zip(header, numeric) if ok]
    rows = frame.select(numbers).to_numpy() if numbers else None
    bad = np.zeros((frame.height, len(header)), bool)
    bad[:, [not ok for ok in numeric]] = True
    if rows is not None:
        bad[:, np.flatnonzero(numeric)] |= ~np.isfinite(rows)
    if bad.any():
        r, c = map(int, np.argwhere(bad)[0])
        raise PtpError(f"{path}: row {r + 1}, {header[c]}: {frame[r, c]!r} is not a finite number")
    values = rows if rows is not None else np.zeros((frame.height, 0))
    return header, values.reshape(frame.height, len(header)), list(range(1, frame.height + 1))


def _short(text: str, most: int = 200) -> str:
    """A library's message on one line and at most `most` characters."""
    line = " ".join(text.split())
    return line if len(line) <= most else line[: most - 3] + "..."


def _names(names: list[str], shown: int = SHOWN) -> str:
    """The first `shown` names and how many more there are: an error line stays short with 100,000 columns."""
    more = f" and {len(names) - shown:,} more" if len(names) > shown else ""
    return ", ".join(names[:shown]) + more


def _column_order(
    path: Path, where: str, header: list[str] | None, rows: np.ndarray, names: tuple[str, ...]
) -> list[int]:
    """Column index of each robot joint, from the header (robot names or j1..jn)."""
    n = len(names)
    if header is None:
        if rows.shape[1] != n:
            raise PtpError(f"{path}: {rows.shape[1]} columns and no header, but the robot has {n} joints")
        return list(range(n))
    counts = Counter(header)
    dupes = sorted(h for h, k in counts.items() if k > 1)
    if dupes:
        raise PtpError(f"{path}: {where}: column(s) {_names(dupes)} appear more than once")
    if set(header) == set(names):
        return [header.index(name) for name in names]
    generic = [GENERIC.match(h) for h in header]
    if all(generic) and sorted(int(m.group(1)) for m in generic) == list(range(1, n + 1)):
        return [[int(m.group(1)) for m in generic].index(i) for i in range(1, n + 1)]
    known = set(names)
    unknown = [h for h in header if h not in known]
    missing = [nm for nm in names if nm not in counts]
    parts = []
    if unknown:
        parts.append(f"unknown joint(s) {_names(unknown)}")
    if missing:
        parts.append(f"missing joint(s) {_names(missing)}")
    raise PtpError(f"{path}: {where}: {'; '.join(parts)}; the robot's joints are {', '.join(names)} (or use j1..j{n})")


def _check_steps(path: Path, values: np.ndarray, lines: list[int], names: tuple[str, ...]) -> None:
    """Steps beyond what the planner computes with (unbounded joints, absurd units) are refused here, by line."""
    with np.errstate(over="ignore", invalid="ignore"):
        steps = np.diff(values, axis=0)
        small = np.abs(steps, out=steps) <= MAX_STEP
    if small.all():
        return
    row, col = map(int, np.argwhere(~small)[0])
    raise PtpError(
        f"{path}: line {lines[row + 1]}, joint {names[col]}: the step from {values[row, col]:.6g} to "
        f"{values[row + 1, col]:.6g} rad is beyond {MAX_STEP:.0e} rad, the largest the planner computes with; "
        "check the file's units"
    )


def _check_limits(
    path: Path,
    values: np.ndarray,
    lines: list[int],
    names: tuple[str, ...],
    limits: tuple[np.ndarray, np.ndarray],
    degrees: bool,
    linear: np.ndarray,
) -> None:
    low, high = limits
    outside = (values < low) | (values > high)
    if not outside.any():
        return
    row, col = map(int, np.argwhere(outside)[0])
    value = values[row, col]
    unit = "m" if linear[col] else "rad"
    hint = ""
    if not degrees and not linear[col] and abs(value) > 2 * math.pi:
        hint = "; these look like degrees: use --degrees"
    raise PtpError(
        f"{path}: line {lines[row]}, joint {names[col]}: {value:.6g} {unit} is outside the position limits "
        f"[{low[col]:.6g}, {high[col]:.6g}] {unit}{hint}"
    )
