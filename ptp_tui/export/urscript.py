"""`ptp export --format urscript`: a UR program that streams the grid with servoj at the controller's cycle."""

from __future__ import annotations

import re

import numpy as np
import polars as pl

from ptp_tui.errors import PtpError
from ptp_tui.export.grid import GridSamples
from ptp_tui.robot import Robot

UR_RATE = 500.0  # Hz: the e-Series controller cycle, 2 ms per servoj step (UR Script Manual, servoj)
LOOKAHEAD = 0.03  # s: servoj's shortest lookahead_time (range 0.03 to 0.2), the least smoothing of the grid
GAIN = 300  # servoj's proportional gain (range 100 to 2000), its default
APPROACH = (0.5, 0.25)  # rad/s^2, rad/s: movej to the start point first, slowly, so servoj never jumps
UR_NAME = re.compile(r"ur\d+e?", re.IGNORECASE)


def check_robot(robot: Robot, rate: float | None) -> None:
    """URScript runs on Universal Robots arms (six revolute joints), streamed at 500 Hz only."""
    if not UR_NAME.fullmatch(robot.name) or robot.n_joints != 6 or any(robot.prismatic):
        raise PtpError(f"--format urscript: robot {robot.name} is not a Universal Robots arm (ur3e, ur5e, ...); "
                       "use --format csv for other controllers")
    if rate is not None and rate != UR_RATE:
        raise PtpError(f"--format urscript streams at the UR controller's {UR_RATE:g} Hz; --rate {rate:g} cannot be "
                       "served (leave --rate out)")


def program(grid: GridSamples, name: str, source: str, method: str) -> str:
    """One URScript function that moves to the start, then sends one servoj per grid time and stops."""
    func = "ptp_" + re.sub(r"\W", "_", name)
    points = _vectors(grid.state.q)
    servo = ("  servoj([" + points + f"], 0, 0, {1 / UR_RATE:g}, {LOOKAHEAD:g}, {GAIN})").str.join("\n").item()
    lines = [
        f"def {func}():",
        f"  # ptp export: {source} ({method}), {len(points)} points every {1 / UR_RATE:g} s, {grid.t[-1]:.6f} s; rad",
        f"  movej([{points[0]}], a={APPROACH[0]}, v={APPROACH[1]})",
        servo,
        "  stopj(2.0)",
        "end",
        f"{func}()",
    ]
    return "\n".join(lines) + "\n"


def _vectors(q: np.ndarray) -> pl.Series:
    """Each row as "x, y, ..." in fixed point (URScript has no exponent notation) with 16 decimals: within
    1e-15 rad of the grid."""
    text = pl.Series(q.ravel()).cast(pl.Decimal(38, 16)).cast(pl.String)
    return text.reshape(q.shape).arr.join(", ")
