"""Robot types: joints with their drive data, tabulated limits, payloads and the loaded robot.

Two kinds of robot exist. A *tabulated* robot (like the paper's, which publishes no
kinematics) lists its velocity, acceleration and jerk limits per named configuration.
A *dynamic* robot has a URDF, loaded with pinocchio, and per-joint drive data from
which `limits.py` derives every limit (paper Section IV). `robot_folder.py` reads them;
`robot.py` gives both in one import.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ptp_tui.errors import PtpError

LINEAR_UNITS = {"m/s", "mm/s"}  # max_speed units of prismatic joints


@dataclass(frozen=True)
class Joint:
    """One actuated joint's drive data (SI units except the rpm speeds, as datasheets give them)."""

    name: str
    rated_torque: float | None = None  # N m at the joint output, continuous
    peak_torque: float | None = None  # N m at the joint output
    motor_rated_speed: float | None = None  # rpm
    gear_ratio: float | None = None  # motor turns per joint turn
    gearbox_max_output_speed: float | None = None  # rpm
    motor_inertia: float = 0.0  # kg m^2 at the motor
    viscous_friction: float = 0.0  # N m s/rad at the joint
    coulomb_friction: float = 0.0  # N m at the joint
    max_speed: float | None = None  # rad/s (m/s), the vendor's maximum joint speed
    max_speed_unit: str = ""  # the unit max_speed was written in ("" for a bare number in rad/s or m/s)
    position_min: float = -math.inf  # rad (or m for prismatic joints)
    position_max: float = math.inf
    prismatic: bool = False  # set from the URDF; then gear_ratio is motor turns per m and gearbox speed m/min
    continuous: bool = False  # set from the URDF: a revolute joint without position limits of its own
    from_urdf: tuple[str, ...] = ()  # keys the sheet leaves out, taken from the URDF's <limit effort velocity>

    def speed_limits(self) -> dict[str, float]:
        """The joint's speed limits in rad/s (m/s if prismatic), by the sheet keys they follow from."""
        turn = 1.0 if self.prismatic else 2.0 * math.pi
        out = {}
        if self.motor_rated_speed is not None and self.gear_ratio is not None:
            out["motor_rated_speed / gear_ratio"] = self.motor_rated_speed / self.gear_ratio / 60.0 * turn
        if self.gearbox_max_output_speed is not None:
            out["gearbox_max_output_speed"] = self.gearbox_max_output_speed / 60.0 * turn
        if self.max_speed is not None:
            out["max_speed"] = self.max_speed
        return out


@dataclass(frozen=True)
class LockedJoint:
    """A URDF joint the planner holds still at one position (a gripper's fingers, a tool changer)."""

    name: str
    position: float  # rad (m for prismatic joints)


@dataclass(frozen=True)
class TabulatedLimits:
    """Velocity, acceleration and jerk limits of every joint in one named configuration."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray


@dataclass(frozen=True)
class Payload:
    """A rigid payload at the flange: mass (kg), centre of mass (m) and inertia about it."""

    mass: float
    com: np.ndarray  # (3,) in the flange frame
    inertia: np.ndarray  # (6,) ixx, iyy, izz, ixy, ixz, iyz


@dataclass(frozen=True)
class Robot:
    """A loaded robot: joints in chain order, planning parameters and, if dynamic, its model."""

    name: str
    folder: Path
    description: str
    joints: tuple[Joint, ...]
    torque_margin: float  # fraction of rated torque kept back (the paper's margin torque h)
    accel_time: float  # s to reach constant acceleration (paper IV.C)
    gravity: np.ndarray
    home: np.ndarray | None
    configs: dict[str, TabulatedLimits] = field(default_factory=dict)
    default_config: str | None = None
    payload: Payload | None = None
    locked: tuple[LockedJoint, ...] = ()
    urdf: Path | None = None  # the URDF file of a dynamic robot
    model: Any = None  # pinocchio.Model for dynamic robots, None for tabulated ones

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def n_joints(self) -> int:
        return len(self.joints)

    @property
    def has_dynamics(self) -> bool:
        return self.model is not None

    @property
    def prismatic(self) -> tuple[bool, ...]:
        """Per joint, whether it moves in metres (prismatic) rather than radians."""
        return tuple(j.prismatic for j in self.joints)

    @property
    def urdf_limits(self) -> str | None:
        """The figures taken from the URDF's <limit> for want of the sheet's, as "joint: key, key; ..." (None: none)."""
        taken = [f"{j.name}: {', '.join(j.from_urdf)}" for j in self.joints if j.from_urdf]
        return "; ".join(taken) or None

    @property
    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper position limits per joint (inf where none is known)."""
        return (np.array([j.position_min for j in self.joints]), np.array([j.position_max for j in self.joints]))

    def config(self, name: str | None) -> TabulatedLimits:
        """The tabulated limits of configuration `name` (default: the sheet's default_config)."""
        name = name or self.default_config
        if name not in self.configs:
            known = ", ".join(self.configs) or "none"
            raise PtpError(f"robot {self.name}: no configuration {name!r} (known: {known})")
        return self.configs[name]


def inertia_problem(values: np.ndarray) -> str | None:
    """Why six inertia components (ixx, iyy, izz, ixy, ixz, iyz) are no rigid body's, or None if they are."""
    if not np.isfinite(values).all():
        return "has a component that is not a finite number"
    ixx, iyy, izz, ixy, ixz, iyz = values
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    scale = np.abs(tensor).max()
    if scale == 0:
        return None  # a point mass (or none)
    with np.errstate(over="ignore", invalid="ignore"):
        eigen = np.linalg.eigvalsh(tensor / scale) * scale
    if not np.isfinite(eigen).all() or eigen.min() < -1e-9 * scale:
        return f"is not positive semi-definite (principal moments {', '.join(f'{e:.4g}' for e in eigen)})"
    return None

