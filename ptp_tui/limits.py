"""Per-joint limits for planning (paper Section IV): velocity, acceleration and jerk.

Tabulated robots give their limits per named configuration; the same limits then
apply to every segment. Dynamic robots derive them from the drive sheet and the
pinocchio model, per segment, at the segment's start and end configurations (at
rest there, so the torque is B(q) q'' + g(q), eq. 16, with h the margin):

- velocity (IV.A): min(motor rated speed / gear ratio, gearbox max output speed);
- acceleration (IV.B, eq. 17), with T_i = rated_i (1 - margin) the usable torque:
  * ``paper``: per joint, (T_i - |g_i(q)|) / B_ii(q), the reading the paper's Tables
    2 and 4 follow; the smaller of the segment's two ends. It ignores the torque one
    joint's acceleration demands of the others (the off-diagonal B_ij).
  * ``coupled``: the whole torque vector. For the segment's direction
    u = dq / |dq_m| (m the max-displacement joint), the largest path acceleration A
    with |B(q0) u A + g(q0)| <= T accelerating at the start and
    |-B(q1) u A + g(q1)| <= T decelerating at the end, on every joint. Every joint
    of the segment gets A as its acceleration limit (and A / accel_time as its
    jerk limit): joint i needs A |DSF_i| <= A, so every scale factor is 1 and the
    max joint plans exactly A, and the reference method's smallest limit is A too.
    Any smaller acceleration the profile uses stays inside the same torque bounds,
    since they are linear in A and hold at A = 0. (A |u_i| per joint would also
    plan A, but vanishes for joints that barely move and makes the reference
    method plan on the least-moving joint's share.) A segment that moves nothing
    keeps its paper limits.
- jerk (IV.C): acceleration / the time to reach constant acceleration.

B includes the reflected motor inertia (the model's armature). Coriolis, centrifugal
and friction torques are left to the margin, as in the paper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ptp_tui import dynamics
from ptp_tui.errors import PtpError
from ptp_tui.planner import SegmentLimits
from ptp_tui.robot import Robot

ACCEL_MODES = ("paper", "coupled")


@dataclass(frozen=True)
class ConfigurationLimits:
    """Every limit quantity of each joint at one configuration (the paper's Tables 2 to 5)."""

    q: np.ndarray  # rad (m for prismatic joints)
    inertia: np.ndarray  # B_ii(q), kg m^2 (kg), motor inertia included
    gravity: np.ndarray  # g_i(q), N m (N)
    rated: np.ndarray  # rated torque, N m (N)
    margin: np.ndarray  # margin torque h = rated * torque_margin
    velocity: np.ndarray  # IV.A
    acceleration: np.ndarray  # eq. 17, paper mode
    alone: np.ndarray  # coupled mode for this joint moving alone, either way: every joint's torque within T
    jerk: np.ndarray  # acceleration / accel_time
    holds: np.ndarray  # whether the joint can hold itself against gravity here (NaN accelerations where not)


def tabulated_limits(robot: Robot, config: str | None, n_segments: int) -> SegmentLimits:
    """The configuration's tabulated limits, repeated for every segment."""
    table = robot.config(config)
    rows = max(n_segments, 0)
    return SegmentLimits(*(np.tile(x, (rows, 1)) for x in (table.velocity, table.acceleration, table.jerk)))


def segment_limits(
    robot: Robot, waypoints: np.ndarray, config: str | None = None, accel: str = "paper"
) -> SegmentLimits:
    """Limits for every segment between consecutive waypoints (n_points, n_joints)."""
    if accel not in ACCEL_MODES:
        raise PtpError(f"unknown acceleration mode {accel!r}; expected one of {', '.join(ACCEL_MODES)}")
    n_segments = len(waypoints) - 1
    if not robot.has_dynamics:
        return tabulated_limits(robot, config, n_segments)
    if config is not None:
        raise PtpError(f"robot {robot.name} derives its limits from its model; --config applies to tabulated robots")
    return dynamic_limits(robot, np.ascontiguousarray(waypoints, float), accel)  # same bits whatever the layout


def dynamic_limits(robot: Robot, waypoints: np.ndarray, accel: str) -> SegmentLimits:
    """Per-segment limits from the model at every waypoint (one pinocchio call per waypoint)."""
    acceleration = np.minimum(*end_accelerations(robot, waypoints, accel))
    velocity = np.tile(velocity_limits(robot), (len(acceleration), 1))
    return SegmentLimits(velocity, acceleration, acceleration / robot.accel_time)


def half_limits(robot: Robot, waypoints: np.ndarray, accel: str) -> tuple[SegmentLimits, SegmentLimits]:
    """Per-segment limits of the accelerating half (from the start configuration) and of the braking half
    (from the end), for `planner.plan_uneven`: each half's jerk limit is its own acceleration / accel_time."""
    velocity = np.tile(velocity_limits(robot), (len(waypoints) - 1, 1))
    start, end = end_accelerations(robot, np.ascontiguousarray(waypoints, float), accel)
    return SegmentLimits(velocity, start, start / robot.accel_time), SegmentLimits(velocity, end, end / robot.accel_time)


def end_accelerations(robot: Robot, waypoints: np.ndarray, accel: str) -> tuple[np.ndarray, np.ndarray]:
    """Per segment and joint, the acceleration limit for speeding up at its start and for braking at its end
    (eq. 17 per joint in paper mode, the coupled path acceleration in coupled mode)."""
    gravity = dynamics.gravity(robot, waypoints)
    inertia = dynamics.inertia(robot, waypoints)
    at_points = paper_acceleration(robot, waypoints, gravity, inertia)
    if accel == "paper":
        return at_points[:-1], at_points[1:]
    delta = np.diff(waypoints, axis=0)
    size = np.abs(delta).max(axis=1, initial=0.0)[:, None]
    u = np.divide(delta, size, out=np.zeros_like(delta), where=size > 0)
    usable = usable_torque(robot)
    start = coupled_acceleration(usable, gravity[:-1], np.einsum("kij,kj->ki", inertia[:-1], u))
    end = coupled_acceleration(usable, gravity[1:], -np.einsum("kij,kj->ki", inertia[1:], u))
    path = np.where(size > 0, np.minimum(start, end)[:, None], 0.0)
    if not np.isfinite(path).all():
        k = int(np.argmin(np.isfinite(path[:, 0])))
        raise PtpError(f"robot {robot.name}: segment {k + 1} moves no inertia, so no acceleration limit follows from it")
    moving = size > 0
    return np.where(moving, start[:, None], at_points[:-1]), np.where(moving, end[:, None], at_points[1:])


def velocity_limits(robot: Robot) -> np.ndarray:
    """IV.A: min(motor rated speed / gear ratio, gearbox max output speed, the vendor's max speed), rad/s (m/s)."""
    return np.array([min(j.speed_limits().values()) for j in robot.joints])


def usable_torque(robot: Robot) -> np.ndarray:
    """Rated torque minus the margin torque h, per joint: T_i = rated_i (1 - margin)."""
    return np.array([j.rated_torque for j in robot.joints]) * (1.0 - robot.torque_margin)


def paper_acceleration(robot: Robot, q: np.ndarray, gravity: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """Eq. 17 per joint, (T_i - |g_i(q)|) / B_ii(q), for rows q (k, n); a joint that cannot hold itself is an error."""
    usable = usable_torque(robot)
    short = np.abs(gravity) >= usable
    if short.any():
        k, i = np.argwhere(short)[0]
        raise PtpError(f"robot {robot.name}: {cannot_hold(robot, i, q[k], gravity[k, i])}")
    return free_acceleration(robot, q, gravity, inertia)


def cannot_hold(robot: Robot, i: int, q: np.ndarray, gravity: float) -> str:
    """Why joint i cannot hold itself against gravity at q, and what to do about it."""
    j = robot.joints[i]
    return (
        f"joint {j.name} cannot hold itself against gravity at {describe(robot, q)}: "
        f"gravity needs {abs(gravity):.4g} {torque_unit(j.prismatic)}, rated {j.rated_torque:.4g} minus "
        f"the {robot.torque_margin:.0%} margin leaves {usable_torque(robot)[i]:.4g}; move the waypoint, lower "
        "torque_margin or fit a stronger drive"
    )


def free_acceleration(robot: Robot, q: np.ndarray, gravity: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """(T_i - |g_i(q)|) / B_ii(q) for rows q (k, n), negative where the joint cannot hold itself."""
    usable = usable_torque(robot)
    diagonal = np.diagonal(inertia, axis1=1, axis2=2)
    if (diagonal <= 0).any():
        k, i = np.argwhere(diagonal <= 0)[0]
        raise PtpError(
            f"robot {robot.name}: joint {robot.joints[i].name} moves no inertia at {describe(robot, q[k])}, so no "
            "acceleration limit follows; give the URDF links it moves their inertials, or the joint a motor_inertia"
        )
    return (usable - np.abs(gravity)) / diagonal


def coupled_acceleration(usable: np.ndarray, gravity: np.ndarray, demand: np.ndarray) -> np.ndarray:
    """Largest A >= 0 with |demand A + gravity| <= usable on every joint, per row (..., n) -> (...)."""
    size = np.abs(demand)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        bound = np.where(size > 0, (usable - np.sign(demand) * gravity) / size, np.inf)
    return bound.min(axis=-1)


def configuration_limits(robot: Robot, q: np.ndarray) -> ConfigurationLimits:
    """The limits of every joint at configuration q (n,), as `ptp limits` shows them."""
    q = np.asarray(q, float)
    gravity = dynamics.gravity(robot, q)
    inertia = dynamics.inertia(robot, q)
    usable = usable_torque(robot)
    holds = np.abs(gravity) < usable
    acceleration = np.where(holds, free_acceleration(robot, q[None], gravity[None], inertia[None])[0], np.nan)
    columns = inertia.T  # row i: the torques per unit acceleration of joint i alone
    alone = np.minimum(coupled_acceleration(usable, gravity, columns), coupled_acceleration(usable, gravity, -columns))
    alone = np.where(holds.all(), alone, np.nan)  # with one joint sagging, no joint can move within its torque
    rated = np.array([j.rated_torque for j in robot.joints])
    return ConfigurationLimits(
        q=q,
        inertia=np.diagonal(inertia).copy(),
        gravity=gravity,
        rated=rated,
        margin=rated * robot.torque_margin,
        velocity=velocity_limits(robot),
        acceleration=acceleration,
        alone=alone,
        jerk=acceleration / robot.accel_time,
        holds=holds,
    )


def describe(robot: Robot, q: np.ndarray) -> str:
    """A configuration for messages: rad and deg for revolute joints, m for prismatic ones."""
    parts = []
    for j, x in zip(robot.joints, q):
        parts.append(f"{j.name}={x:.6g} m" if j.prismatic else f"{j.name}={x:.6g} rad ({math.degrees(x):.2f} deg)")
    return "q = (" + ", ".join(parts) + ")"


def torque_unit(prismatic: bool) -> str:
    return "N" if prismatic else "N m"
