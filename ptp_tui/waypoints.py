"""Waypoint files: CSV (header of joint names, one waypoint per row) or parquet, to radians.

CSV rules: `#` starts a comment (whole line or after the values); blank lines are
skipped; the separator is a comma, semicolon, tab or white space, whichever the
header uses; the header names the robot's joints (any order) or is j1..jn. A file
with no header is read in the robot's joint order. Degrees are converted once, here.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.planner import MAX_STEP

GENERIC = re.compile(r"^[jJ](\d+)$")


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
    if path.is_dir():
        raise PtpError(f"{path}: is a folder; give one waypoint file (ptp batch plans many)")
    if not path.is_file():
        raise PtpError(f"{path}: no such waypoint file")
    if path.suffix.lower() == ".parquet":
        header, rows, lines = _parquet_rows(path)
        where = "columns"
    else:
        header, rows, lines, header_line = _csv_rows(path)
        where = f"line {header_line}"
    order = _column_order(path, where, header, rows, joint_names)
    values = np.array([[row[c] for c in order] for row in rows], float).reshape(len(rows), len(joint_names))
    linear = np.array(prismatic if prismatic is not None else [False] * len(joint_names), bool)
    if degrees:
        values[:, ~linear] = np.deg2rad(values[:, ~linear])
    if len(values) < 2:
        raise PtpError(f"{path}: {len(values)} waypoint(s); a trajectory needs at least two")
    if limits is not None:
        _check_limits(path, values, lines, joint_names, limits, degrees, linear)
    _check_steps(path, values, lines, joint_names)
    return Waypoints(values, tuple(joint_names), str(path), tuple(lines))


def _csv_rows(path: Path) -> tuple[list[str] | None, list[list[float]], list[int], int]:
    """Header (None if the first line holds numbers), rows, their line numbers, and the header's line."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise PtpError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise PtpError(f"{path}: cannot read: {exc.strerror}") from None
    entries = [(n, line.split("#", 1)[0].strip()) for n, line in enumerate(text.splitlines(), start=1)]
    entries = [(n, line) for n, line in entries if line]
    if not entries:
        raise PtpError(f"{path}: empty file; expected a header of joint names and one waypoint per row")
    sep = _separator(entries[0][1])
    first = _split(entries[0][1], sep)
    header = None if all(_is_number(c) for c in first) else first
    if header is not None and "" in header:
        col = header.index("") + 1
        raise PtpError(f"{path}: line {entries[0][0]}: column {col} of the header has no name (a separator too many?)")
    body = entries[1:] if header is not None else entries
    width = len(first)
    rows, lines = [], []
    for n, line in body:
        cells = _split(line, sep)
        if len(cells) != width:
            raise PtpError(f"{path}: line {n}: {len(cells)} values, expected {width} (one per column of the header)")
        rows.append([_cell(path, n, i, c, header) for i, c in enumerate(cells)])
        lines.append(n)
    return header, rows, lines, entries[0][0]


def _separator(line: str) -> str | None:
    for sep in (",", ";", "\t"):
        if sep in line:
            return sep
    return None


def _split(line: str, sep: str | None) -> list[str]:
    return [c.strip() for c in line.split(sep)]


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _cell(path: Path, line: int, col: int, cell: str, header: list[str] | None) -> float:
    name = header[col] if header else f"column {col + 1}"
    try:
        value = float(cell)
    except ValueError:
        hint = " (decimal comma? use '.')" if re.fullmatch(r"-?\d+,\d+", cell) else ""
        raise PtpError(f"{path}: line {line}, {name}: {cell!r} is not a number{hint}") from None
    if not math.isfinite(value):
        raise PtpError(f"{path}: line {line}, {name}: {cell} is not a finite number")
    return value


def _parquet_rows(path: Path) -> tuple[list[str], list[list[float]], list[int]]:
    import polars as pl

    try:
        frame = pl.read_parquet(path)
    except Exception as exc:  # polars raises several types for unreadable files
        raise PtpError(f"{path}: not a readable parquet file: {exc}") from None
    header = list(frame.columns)
    rows = []
    for r, record in enumerate(frame.iter_rows(), start=1):
        row = []
        for name, value in zip(header, record):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise PtpError(f"{path}: row {r}, {name}: {value!r} is not a finite number")
            row.append(float(value))
        rows.append(row)
    return header, rows, list(range(1, len(rows) + 1))


def _column_order(
    path: Path, where: str, header: list[str] | None, rows: list[list[float]], names: tuple[str, ...]
) -> list[int]:
    """Column index of each robot joint, from the header (robot names or j1..jn)."""
    n = len(names)
    if header is None:
        if rows and len(rows[0]) != n:
            raise PtpError(f"{path}: {len(rows[0])} columns and no header, but the robot has {n} joints")
        return list(range(n))
    dupes = sorted({h for h in header if header.count(h) > 1})
    if dupes:
        raise PtpError(f"{path}: {where}: column(s) {', '.join(dupes)} appear more than once")
    if set(header) == set(names):
        return [header.index(name) for name in names]
    generic = [GENERIC.match(h) for h in header]
    if all(generic) and sorted(int(m.group(1)) for m in generic) == list(range(1, n + 1)):
        return [[int(m.group(1)) for m in generic].index(i) for i in range(1, n + 1)]
    unknown = [h for h in header if h not in names]
    missing = [nm for nm in names if nm not in header]
    parts = []
    if unknown:
        parts.append(f"unknown joint(s) {', '.join(unknown)}")
    if missing:
        parts.append(f"missing joint(s) {', '.join(missing)}")
    raise PtpError(f"{path}: {where}: {'; '.join(parts)}; the robot's joints are {', '.join(names)} (or use j1..j{n})")


def _check_steps(path: Path, values: np.ndarray, lines: list[int], names: tuple[str, ...]) -> None:
    """Steps beyond what the planner computes with (unbounded joints, absurd units) are refused here, by line."""
    with np.errstate(over="ignore", invalid="ignore"):
        small = np.abs(np.diff(values, axis=0)) <= MAX_STEP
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
