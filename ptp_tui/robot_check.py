"""`ptp robot check`: what a loadable robot's drive sheet still lacks, and what in it is implausible.

Implausible: a joint whose usable torque cannot hold the arm against gravity somewhere in
its range (sampled), a speed beyond the gearbox's or the URDF's velocity limit, a rated
torque beyond the URDF's effort. To fill: figures the URDF stands in for.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ptp_tui.dynamics import gravity
from ptp_tui.limits import describe, torque_unit, usable_torque
from ptp_tui.robot_types import Joint, Robot
from ptp_tui.urdf import read_urdf, urdf_joints

SAMPLES = 4096  # random configurations inside the position limits, plus home
WINDOW_M = 2.0  # m: the most of a prismatic joint's range sampled (about its middle or its bounded end)
TOLERANCE = 1e-9  # relative: a figure equal to its bound is not beyond it


@dataclass(frozen=True)
class Finding:
    """One line of the check: `problem` (implausible) or `to fill` (a figure the URDF stands in for)."""

    level: str
    text: str


def check_robot(robot: Robot) -> list[Finding]:
    """Everything to fill in or fix on a dynamic robot (tabulated robots have nothing to check)."""
    if not robot.has_dynamics:
        return []
    return [*urdf_stand_ins(robot), *speed_problems(robot), *effort_problems(robot), *holding_problems(robot)]


def urdf_stand_ins(robot: Robot) -> list[Finding]:
    words = {"rated_torque": "rated_torque (the URDF's effort)", "max_speed": "max_speed (the URDF's velocity)"}
    return [
        Finding("to fill", f"joint {j.name}: {', '.join(words[k] for k in j.from_urdf)} stand(s) in for the datasheet")
        for j in robot.joints if j.from_urdf
    ]


def speed_problems(robot: Robot) -> list[Finding]:
    """Speeds the sheet allows beyond what its gearbox is rated for."""
    out = []
    for j in robot.joints:
        speeds = j.speed_limits()
        gearbox = speeds.pop("gearbox_max_output_speed", None)
        for source, speed in speeds.items():
            if gearbox is not None and speed > gearbox * (1 + TOLERANCE):
                out.append(Finding("problem", f"joint {j.name}: {source} gives {speed:.4g} {_speed_unit(j)}, beyond "
                                   f"the gearbox's max output speed {gearbox:.4g}; the gearbox limits it"))
    return out


def effort_problems(robot: Robot) -> list[Finding]:
    """Ratings beyond the URDF's own <limit effort velocity>."""
    info = urdf_joints(read_urdf(robot.urdf), robot.urdf)
    out = []
    for j in robot.joints:
        u = info[j.name]
        speed = min(j.speed_limits().values())
        if u.velocity > 0 and "max_speed" not in j.from_urdf and speed > u.velocity * (1 + TOLERANCE):
            out.append(Finding("problem", f"joint {j.name}: the sheet allows {speed:.4g} {_speed_unit(j)}, beyond the "
                               f"URDF's velocity limit {u.velocity:.4g}"))
        if u.effort > 0 and "rated_torque" not in j.from_urdf and j.rated_torque > u.effort * (1 + TOLERANCE):
            out.append(Finding("problem", f"joint {j.name}: rated_torque {j.rated_torque:.4g} "
                               f"{torque_unit(j.prismatic)} is beyond the URDF's effort limit {u.effort:.4g}"))
    return out


def holding_problems(robot: Robot, samples: int = SAMPLES) -> list[Finding]:
    """Joints whose rated torque minus the margin cannot hold the arm against gravity in part of their range."""
    q = sample_configurations(robot, samples)
    need = np.abs(gravity(robot, q))
    usable = usable_torque(robot)
    out = []
    for i, j in enumerate(robot.joints):
        short = need[:, i] >= usable[i]
        if short.any():
            k = int(np.argmax(need[:, i]))
            where = "anywhere in its range" if short.all() else f"in {short.mean():.0%} of {len(q)} sampled configurations"
            out.append(Finding(
                "problem",
                f"joint {j.name} cannot hold the arm against gravity {where}: up to {need[k, i]:.4g} "
                f"{torque_unit(j.prismatic)} at {describe(robot, q[k])}; rated {j.rated_torque:.4g} minus the "
                f"{robot.torque_margin:.0%} margin leaves {usable[i]:.4g}",
            ))
    return out


def sample_configurations(robot: Robot, samples: int) -> np.ndarray:
    """Home (if any) and `samples` uniform configurations inside the position limits (seeded: the same every run).

    A revolute joint's range is cut to one turn (gravity repeats every turn), a prismatic one's to WINDOW_M."""
    low, high = robot.position_limits
    window = np.where(robot.prismatic, WINDOW_M, 2 * np.pi)
    start = np.maximum(low, np.minimum(high - window, -window / 2))
    stop = np.minimum(high, start + window)
    rows = np.random.default_rng(0).uniform(start, stop, (samples, robot.n_joints))
    return rows if robot.home is None else np.vstack([robot.home, rows])


def _speed_unit(j: Joint) -> str:
    return "m/s" if j.prismatic else "rad/s"
