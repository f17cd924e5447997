"""`ptp export --format ros2`: trajectory_msgs/msg/JointTrajectory as YAML, as `ros2 topic pub` takes it,
as the goal of control_msgs/action/FollowJointTrajectory `ros2 action send_goal` takes, and as JSON.

The text is built by polars a chunk of points at a time, so a million points take seconds and little memory."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import polars as pl

from ptp_tui.errors import PtpError
from ptp_tui.export.grid import GridSamples

NS = 1_000_000_000  # nanoseconds per second: builtin_interfaces/msg/Duration is sec + nanosec
CHUNK = 50_000  # points formatted at once
FIELDS = (("positions", "q"), ("velocities", "qd"), ("accelerations", "qdd"))


def check_period(rate: float) -> None:
    """ROS times are whole nanoseconds: a grid step that is not one cannot be written exactly."""
    if not math.isclose(NS / rate, round(NS / rate), rel_tol=0, abs_tol=1e-6):
        raise PtpError(f"--format ros2: --rate {rate:g} Hz has a step of {NS / rate:.6g} ns, not a whole number of "
                       "nanoseconds (time_from_start is sec + nanosec); use a rate such as 100, 125, 250, 500 or 1000")


def durations(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """time_from_start of every time as (sec, nanosec), rounded to the nanosecond."""
    ns = np.round(t * NS).astype(np.int64)
    return ns // NS, ns % NS


def write_yaml(grid: GridSamples, names: tuple[str, ...], path: Path, goal: bool = False) -> None:
    """Block YAML of the message (under `trajectory:` for the action goal); a zero header stamp: start on
    receipt. Floats keep every bit and a decimal point, so YAML 1.1 and 1.2 readers both read them as floats."""
    pad = "  " if goal else ""
    head = ["trajectory:"] if goal else []
    head += [f"{pad}header:", f"{pad}  stamp: {{sec: 0, nanosec: 0}}", f"{pad}  frame_id: ''",
             f"{pad}joint_names: [{', '.join(json.dumps(n) for n in names)}]", f"{pad}points:"]
    parts = []
    for n, (key, _) in enumerate(FIELDS):
        parts += [f"{pad}{'- ' if n == 0 else '  '}{key}: [", pl.col(key), "]\n"]
    parts += [f"{pad}  effort: []\n{pad}  time_from_start: {{sec: ", pl.col("sec"), ", nanosec: ", pl.col("nanosec"),
              "}"]
    _write(path, "\n".join(head) + "\n", parts, "\n", "\n", grid)


def write_json(grid: GridSamples, names: tuple[str, ...], path: Path) -> None:
    """The same message as JSON, one point per line."""
    header = '"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}'
    head = f'{{{header}, "joint_names": {json.dumps(list(names))}, "points": [\n'
    parts = []
    for n, (key, _) in enumerate(FIELDS):
        parts += [f'{"{" if n == 0 else ", "}"{key}": [', pl.col(key), "]"]
    parts += [', "effort": [], "time_from_start": {"sec": ', pl.col("sec"), ', "nanosec": ', pl.col("nanosec"), "}}"]
    _write(path, head, parts, ",\n", "\n]}\n", grid)


def _write(path: Path, head: str, parts: list, between: str, tail: str, grid: GridSamples) -> None:
    """Write `head`, then one text per point made of `parts` (strings and columns), `between` them, then `tail`."""
    line = pl.concat_str([pl.lit(p) if isinstance(p, str) else p for p in parts])
    sec, nanosec = durations(grid.t)
    with open(path, "w", encoding="utf-8") as out:
        out.write(head)
        for start in range(0, len(grid.t), CHUNK):
            rows = slice(start, start + CHUNK)
            frame = pl.DataFrame({
                **{key: _vectors(getattr(grid.state, field)[rows]) for key, field in FIELDS},
                "sec": sec[rows], "nanosec": nanosec[rows],
            })
            out.write(("" if start == 0 else between) + frame.select(line.str.join(between)).item())
        out.write(tail)


def _vectors(values: np.ndarray) -> pl.Series:
    """Each row as "x, y, ...": the shortest text that reads back to the same float, with a decimal point
    (YAML 1.1, as PyYAML and so `ros2 topic pub` read it, takes 1e+20 for a string, 1.0e+20 for a float)."""
    text = pl.Series(values.ravel()).cast(pl.String)
    bare = text.str.contains("e", literal=True) & ~text.str.contains(".", literal=True)
    text = pl.select(pl.when(bare).then(text.str.replace("e", ".0e", literal=True)).otherwise(text)).to_series()
    return text.reshape(values.shape).arr.join(", ")
