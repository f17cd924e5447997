"""Robot folders: a drive sheet `robot.toml`, plus a URDF for robots with a dynamic model.

Two kinds of robot exist. A *tabulated* robot (like the paper's, which publishes no
kinematics) lists its velocity, acceleration and jerk limits per named configuration.
A *dynamic* robot has a URDF, loaded with pinocchio, and per-joint drive data from
which `limits.py` derives every limit (paper Section IV).
"""

from __future__ import annotations

import math
import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.planner import LIMIT_RANGE

SHEET = "robot.toml"
ROBOT_KEYS = {
    "name", "description", "urdf", "torque_margin", "accel_time", "gravity", "home",
    "payload", "joints", "configs", "default_config",
}
JOINT_KEYS = {
    "name", "rated_torque", "peak_torque", "motor_rated_speed", "gear_ratio",
    "gearbox_max_output_speed", "motor_inertia", "viscous_friction", "coulomb_friction",
    "position_min", "position_max",
}
DRIVE_KEYS = ("rated_torque", "motor_rated_speed", "gear_ratio", "gearbox_max_output_speed")
CONFIG_KEYS = ("velocity", "acceleration", "jerk")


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
    position_min: float = -math.inf  # rad (or m for prismatic joints)
    position_max: float = math.inf
    prismatic: bool = False  # set from the URDF; then gear_ratio is motor turns per m and gearbox speed m/min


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


def bundled_robots_dir() -> Path:
    """The folder of bundled robots: $PTP_ROBOTS, else `robots/` beside the package."""
    env = os.environ.get("PTP_ROBOTS")
    return Path(env) if env else Path(__file__).resolve().parent.parent / "robots"


def list_robots() -> list[Path]:
    """Bundled robot folders (those holding a drive sheet), by name."""
    root = bundled_robots_dir()
    return sorted(p for p in root.iterdir() if (p / SHEET).is_file()) if root.is_dir() else []


def resolve(robot: str | Path) -> Path:
    """A robot folder from a path, a folder name under ./robots, or a bundled robot's name (in that order)."""
    path = Path(robot)
    for folder in (path, Path("robots") / path, bundled_robots_dir() / path):
        if (folder / SHEET).is_file():
            return folder
    if path.is_dir():
        raise PtpError(f"{path}: not a robot folder (no {SHEET} in it)")
    names = ", ".join(p.name for p in list_robots()) or "none"
    raise PtpError(f"robot {robot!r}: no such folder, and no bundled robot of that name (bundled: {names})")


def load_robot(robot: str | Path) -> Robot:
    """Load a robot folder (or bundled robot name), checking the drive sheet and URDF."""
    folder = resolve(robot)
    sheet_path = folder / SHEET
    try:
        sheet = tomllib.loads(sheet_path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise PtpError(f"{sheet_path}: not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise PtpError(f"{sheet_path}: cannot read: {exc}") from None
    return _build(folder, sheet_path, sheet)


def _build(folder: Path, where: Path, sheet: dict) -> Robot:
    _no_unknown(where, "robot", sheet, ROBOT_KEYS)
    joints = tuple(_joint(where, i, raw) for i, raw in enumerate(_list(where, sheet, "joints")))
    if not joints:
        raise PtpError(f"{where}: no [[joints]] tables; list every actuated joint in chain order")
    names = [j.name for j in joints]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise PtpError(f"{where}: joint names repeated: {', '.join(dupes)}")
    n = len(joints)
    margin = _number(where, "torque_margin", sheet.get("torque_margin", 0.2), low=0.0, below=1.0)
    accel_time = _number(where, "accel_time", sheet.get("accel_time", 0.1), positive=True)
    gravity = _vector(where, "gravity", sheet.get("gravity", [0.0, 0.0, -9.81]), 3)
    home = _vector(where, "home", sheet["home"], n) if "home" in sheet else None
    configs = {str(k): _config(where, str(k), v, n) for k, v in _table(where, sheet, "configs").items()}
    default = sheet.get("default_config", next(iter(configs), None))
    if configs and (not isinstance(default, str) or default not in configs):
        raise PtpError(f"{where}: default_config {default!r} is not one of the configs ({', '.join(configs)})")
    payload = _payload(where, sheet["payload"]) if "payload" in sheet else None
    robot = Robot(
        name=str(sheet.get("name", folder.name)),
        folder=folder,
        description=str(sheet.get("description", "")),
        joints=joints,
        torque_margin=margin,
        accel_time=accel_time,
        gravity=gravity,
        home=home,
        configs=configs,
        default_config=default,
        payload=payload,
    )
    if "urdf" not in sheet:
        if not configs:
            raise PtpError(f"{where}: a robot needs either a urdf or tabulated [configs.NAME] limits")
        return robot
    for j in joints:
        for key in DRIVE_KEYS:
            if getattr(j, key) is None:
                raise PtpError(f"{where}: joint {j.name}: {key} is missing (needed to derive its limits)")
    from ptp_tui.urdf import attach_model

    return attach_model(robot, folder / str(sheet["urdf"]), where)


def _joint(where: Path, index: int, raw: Any) -> Joint:
    if not isinstance(raw, dict) or "name" not in raw:
        raise PtpError(f"{where}: joints[{index}] needs a name")
    name = str(raw["name"])
    _no_unknown(where, f"joint {name}", raw, JOINT_KEYS)
    label = f"joint {name}: "
    values: dict[str, Any] = {"name": name}
    for key in ("rated_torque", "peak_torque", "motor_rated_speed", "gear_ratio", "gearbox_max_output_speed"):
        if key in raw:
            values[key] = _number(where, label + key, raw[key], positive=True)
    for key in ("motor_inertia", "viscous_friction", "coulomb_friction"):
        if key in raw:
            values[key] = _number(where, label + key, raw[key], low=0.0)
    for key in ("position_min", "position_max"):
        if key in raw:
            values[key] = _number(where, label + key, raw[key])
    joint = Joint(**values)
    if joint.position_min >= joint.position_max:
        raise PtpError(f"{where}: {label}position_min must be below position_max")
    if joint.peak_torque is not None and joint.rated_torque is not None and joint.peak_torque < joint.rated_torque:
        raise PtpError(f"{where}: {label}peak_torque {joint.peak_torque} is below rated_torque {joint.rated_torque}")
    return joint


def _config(where: Path, name: str, raw: Any, n: int) -> TabulatedLimits:
    if not isinstance(raw, dict):
        raise PtpError(f"{where}: configs.{name} must be a table with {', '.join(CONFIG_KEYS)}")
    _no_unknown(where, f"configs.{name}", raw, set(CONFIG_KEYS))
    for key in CONFIG_KEYS:
        if key not in raw:
            raise PtpError(f"{where}: configs.{name}.{key} is missing")
    arrays = [_vector(where, f"configs.{name}.{key}", raw[key], n, positive=True) for key in CONFIG_KEYS]
    low, high = LIMIT_RANGE
    for key, values in zip(CONFIG_KEYS, arrays):
        outside = (values < low) | (values > high)
        if outside.any():
            i = int(np.argmax(outside))
            raise PtpError(
                f"{where}: configs.{name}.{key}[{i}] = {values[i]:g} is outside [{low:g}, {high:g}], "
                "the range the planner computes with; check its units"
            )
    return TabulatedLimits(*arrays)


def _payload(where: Path, raw: Any) -> Payload:
    if not isinstance(raw, dict):
        raise PtpError(f"{where}: payload must be a table with mass, com, inertia")
    _no_unknown(where, "payload", raw, {"mass", "com", "inertia"})
    return Payload(
        mass=_number(where, "payload.mass", raw.get("mass", 0.0), low=0.0),
        com=_vector(where, "payload.com", raw.get("com", [0.0, 0.0, 0.0]), 3),
        inertia=_vector(where, "payload.inertia", raw.get("inertia", [0.0] * 6), 6),
    )


def _no_unknown(where: Path, what: str, raw: dict, known: set[str]) -> None:
    unknown = sorted(set(raw) - known)
    if unknown:
        raise PtpError(f"{where}: {what}: unknown key(s) {', '.join(unknown)} (known: {', '.join(sorted(known))})")


def _list(where: Path, sheet: dict, key: str) -> list:
    value = sheet.get(key, [])
    if not isinstance(value, list):
        raise PtpError(f"{where}: {key} must be an array of tables ([[{key}]])")
    return value


def _table(where: Path, sheet: dict, key: str) -> dict:
    value = sheet.get(key, {})
    if not isinstance(value, dict):
        raise PtpError(f"{where}: {key} must be a table")
    return value


def _number(
    where: Path, what: str, value: Any, *, positive: bool = False, low: float | None = None, below: float | None = None
) -> float:
    """A finite float from the sheet, or an error naming the key and the rule it breaks."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PtpError(f"{where}: {what} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise PtpError(f"{where}: {what} must be positive, got {value!r}")
    if low is not None and value < low:
        raise PtpError(f"{where}: {what} must be at least {low}, got {value!r}")
    if below is not None and value >= below:
        raise PtpError(f"{where}: {what} must be below {below}, got {value!r}")
    return float(value)


def _vector(where: Path, what: str, value: Any, n: int, positive: bool = False) -> np.ndarray:
    if not isinstance(value, list) or len(value) != n:
        raise PtpError(f"{where}: {what} must be a list of {n} numbers, got {value!r}")
    return np.array([_number(where, f"{what}[{i}]", x, positive=positive) for i, x in enumerate(value)])
