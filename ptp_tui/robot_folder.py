"""Reading a robot folder: the drive sheet `robot.toml`, checked key by key, plus its URDF if it has one.

Errors name the sheet and the key or joint. A sheet with a `urdf` gets its pinocchio model
from `urdf.py`; one without needs tabulated `[configs.NAME]` limits.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from ptp_tui.errors import PtpError
from ptp_tui.planner import LIMIT_RANGE
from ptp_tui.robot_types import Joint, LockedJoint, Payload, Robot, TabulatedLimits, inertia_problem
from ptp_tui.robot_path import SHEET, resolve

ROBOT_KEYS = {
    "name", "description", "urdf", "torque_margin", "accel_time", "gravity", "home",
    "payload", "joints", "configs", "default_config", "locked",
}
JOINT_KEYS = {
    "name", "rated_torque", "peak_torque", "motor_rated_speed", "gear_ratio",
    "gearbox_max_output_speed", "max_speed", "motor_inertia", "viscous_friction", "coulomb_friction",
    "position_min", "position_max",
}
CONFIG_KEYS = ("velocity", "acceleration", "jerk")
# max_speed as vendors publish it: a number in rad/s (m/s for prismatic joints), or text with a unit
SPEED_UNITS = {"rad/s": 1.0, "deg/s": math.pi / 180.0, "rpm": math.pi / 30.0, "m/s": 1.0, "mm/s": 1e-3}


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
    locked = tuple(_locked(where, i, raw) for i, raw in enumerate(_list(where, sheet, "locked")))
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
        locked=locked,
    )
    if "urdf" not in sheet:
        if not configs:
            raise PtpError(f"{where}: a robot needs either a urdf or tabulated [configs.NAME] limits")
        return robot
    for j in joints:
        _check_drive(where, j)
    from ptp_tui.urdf import attach_model  # pinocchio loads only for robots with a URDF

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
            values[key] = _number(where, label + key, raw[key], positive=True, physical=True)
    for key in ("motor_inertia", "viscous_friction", "coulomb_friction"):
        if key in raw:
            values[key] = _number(where, label + key, raw[key], low=0.0, physical=True)
    for key in ("position_min", "position_max"):
        if key in raw:
            values[key] = _number(where, label + key, raw[key])
    if "max_speed" in raw:
        values["max_speed"], values["max_speed_unit"] = _speed(where, label + "max_speed", raw["max_speed"])
    joint = Joint(**values)
    if joint.position_min >= joint.position_max:
        raise PtpError(f"{where}: {label}position_min must be below position_max")
    if joint.peak_torque is not None and joint.rated_torque is not None and joint.peak_torque < joint.rated_torque:
        raise PtpError(f"{where}: {label}peak_torque {joint.peak_torque} is below rated_torque {joint.rated_torque}")
    return joint


def _speed(where: Path, what: str, value: Any) -> tuple[float, str]:
    """max_speed in SI units, from a bare number (rad/s, m/s) or text such as "180 deg/s"."""
    if not isinstance(value, str):
        return _number(where, what, value, positive=True, physical=True), ""
    match = re.fullmatch(r"\s*(\S+)\s*(\S+)\s*", value)
    units = ", ".join(SPEED_UNITS)
    if not match or match[2] not in SPEED_UNITS:
        raise PtpError(f"{where}: {what} {value!r}: give a number and a unit ({units}), e.g. \"180 deg/s\"")
    try:
        number = float(match[1])
    except ValueError:
        raise PtpError(f"{where}: {what} {value!r}: {match[1]!r} is not a number") from None
    return _number(where, what, number, positive=True, physical=True) * SPEED_UNITS[match[2]], match[2]


def _check_drive(where: Path, joint: Joint) -> None:
    """The drive figures of a joint of a dynamic robot fit together (torque and speed may come from the URDF)."""
    label = f"{where}: joint {joint.name}: "
    if joint.motor_rated_speed is not None and joint.gear_ratio is None:
        raise PtpError(f"{label}gear_ratio is missing (needed to derive its limits); motor_rated_speed is in motor rpm")
    if joint.motor_inertia > 0 and joint.gear_ratio is None:
        raise PtpError(f"{label}gear_ratio is missing (needed to reflect motor_inertia to the joint)")
    reflected = joint.motor_inertia * (joint.gear_ratio or 0.0) * (joint.gear_ratio or 0.0)
    if not reflected <= LIMIT_RANGE[1]:
        raise PtpError(
            f"{label}motor_inertia {joint.motor_inertia:g} kg m^2 times gear_ratio {joint.gear_ratio:g} squared "
            f"reflects {reflected:.4g} to the joint, beyond {LIMIT_RANGE[1]:g}; check both (motor_inertia is at the "
            "motor, in kg m^2)"
        )


def _locked(where: Path, index: int, raw: Any) -> LockedJoint:
    if not isinstance(raw, dict) or "name" not in raw or "position" not in raw:
        raise PtpError(f"{where}: locked[{index}] needs a name and a position ([[locked]] name = ..., position = ...)")
    name = str(raw["name"])
    _no_unknown(where, f"locked joint {name}", raw, {"name", "position"})
    return LockedJoint(name, _number(where, f"locked joint {name}: position", raw["position"]))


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
    payload = Payload(
        mass=_number(where, "payload.mass", raw.get("mass", 0.0), low=0.0, physical=True),
        com=_vector(where, "payload.com", raw.get("com", [0.0, 0.0, 0.0]), 3, physical=True),
        inertia=_vector(where, "payload.inertia", raw.get("inertia", [0.0] * 6), 6, physical=True),
    )
    problem = inertia_problem(payload.inertia)
    if problem:
        raise PtpError(f"{where}: payload.inertia (ixx, iyy, izz, ixy, ixz, iyz) {problem}")
    return payload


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
    where: Path, what: str, value: Any, *, positive: bool = False, low: float | None = None, below: float | None = None,
    physical: bool = False,
) -> float:
    """A finite float from the sheet, or an error naming the key and the rule it breaks.

    `physical`: a drive or payload figure, at most LIMIT_RANGE's top in size, so that the limits
    derived from it (products, squares) stay numbers the planner computes with."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PtpError(f"{where}: {what} must be a finite number, got {value!r}")
    if physical and abs(value) > LIMIT_RANGE[1]:
        raise PtpError(f"{where}: {what} = {value:g} is beyond {LIMIT_RANGE[1]:g}, the range the planner computes "
                       "with; check its units")
    if positive and value <= 0:
        raise PtpError(f"{where}: {what} must be positive, got {value!r}")
    if low is not None and value < low:
        raise PtpError(f"{where}: {what} must be at least {low}, got {value!r}")
    if below is not None and value >= below:
        raise PtpError(f"{where}: {what} must be below {below}, got {value!r}")
    return float(value)


def _vector(
    where: Path, what: str, value: Any, n: int, positive: bool = False, physical: bool = False
) -> np.ndarray:
    if not isinstance(value, list) or len(value) != n:
        raise PtpError(f"{where}: {what} must be a list of {n} numbers, got {value!r}")
    return np.array([_number(where, f"{what}[{i}]", x, positive=positive, physical=physical) for i, x in enumerate(value)])
