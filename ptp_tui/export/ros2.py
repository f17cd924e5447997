"""`ptp export --format ros2`: trajectory_msgs/msg/JointTrajectory as YAML, as `ros2 topic pub` takes it,
as the goal of control_msgs/action/FollowJointTrajectory `ros2 action send_goal` takes, and as JSON."""

from __future__ import annotations

import json
import math

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.export.grid import GridSamples

NS = 1_000_000_000  # nanoseconds per second: builtin_interfaces/msg/Duration is sec + nanosec


def check_period(rate: float) -> None:
    """ROS times are whole nanoseconds: a grid step that is not one cannot be written exactly."""
    if not math.isclose(NS / rate, round(NS / rate), rel_tol=0, abs_tol=1e-6):
        raise PtpError(f"--format ros2: --rate {rate:g} Hz has a step of {NS / rate:.6g} ns, not a whole number of "
                       "nanoseconds (time_from_start is sec + nanosec); use a rate such as 100, 125, 250, 500 or 1000")


def durations(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """time_from_start of every time as (sec, nanosec), rounded to the nanosecond."""
    ns = np.round(t * NS).astype(np.int64)
    return ns // NS, ns % NS


def message(grid: GridSamples, names: tuple[str, ...]) -> dict:
    """The JointTrajectory as plain data: positions, velocities and accelerations in rad (m), per s, per s^2."""
    sec, nanosec = durations(grid.t)
    s = grid.state
    points = [
        {"positions": q, "velocities": qd, "accelerations": qdd, "effort": [],
         "time_from_start": {"sec": int(a), "nanosec": int(b)}}
        for q, qd, qdd, a, b in zip(s.q.tolist(), s.qd.tolist(), s.qdd.tolist(), sec, nanosec)
    ]
    header = {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}  # a zero stamp: start when received
    return {"header": header, "joint_names": list(names), "points": points}


def to_json(msg: dict) -> str:
    return json.dumps(msg, indent=1) + "\n"


def to_yaml(msg: dict, goal: bool = False) -> str:
    """Block YAML of the message (under `trajectory:` for the action goal); floats keep every bit and a
    decimal point, so YAML 1.1 and 1.2 readers both read them as floats."""
    pad = "  " if goal else ""
    lines = ["trajectory:"] if goal else []
    lines += [f"{pad}header:", f"{pad}  stamp: {{sec: 0, nanosec: 0}}", f"{pad}  frame_id: ''",
              f"{pad}joint_names: [{', '.join(json.dumps(n) for n in msg['joint_names'])}]", f"{pad}points:"]
    for p in msg["points"]:
        d = p["time_from_start"]
        lines += [f"{pad}- positions: {_floats(p['positions'])}", f"{pad}  velocities: {_floats(p['velocities'])}",
                  f"{pad}  accelerations: {_floats(p['accelerations'])}", f"{pad}  effort: []",
                  f"{pad}  time_from_start: {{sec: {d['sec']}, nanosec: {d['nanosec']}}}"]
    return "\n".join(lines) + "\n"


def _floats(values: list[float]) -> str:
    return "[" + ", ".join(map(_float, values)) + "]"


def _float(x: float) -> str:
    text = repr(float(x))
    return text.replace("e", ".0e") if "e" in text and "." not in text else text
