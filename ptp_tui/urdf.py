"""URDF robots: build the pinocchio model of a serial arm and fit it to its drive sheet.

The URDF gives geometry, masses and position limits; the drive sheet gives the drives.
Here they meet: the URDF's movable joints, less those the sheet locks, must be the
sheet's joints in chain order, each revolute, continuous or prismatic. Continuous joints
become revolute joints bounded by the sheet's position limits (or none). The reflected
motor inertia becomes the model's armature, the sheet's gravity and flange payload go
into the model, and the sheet's position limits override the URDF's where given; where
the sheet gives no torque or speed, the URDF's <limit effort velocity> is used.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin

from ptp_tui.errors import PtpError
from ptp_tui.planner import LIMIT_RANGE
from ptp_tui.robot_types import LINEAR_UNITS, Joint, LockedJoint, Payload, Robot, inertia_problem

REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
PRISMATIC = {"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"}
FLANGE = "tool0"  # the flange frame's name in ROS-Industrial URDFs (REP 199)
MOVABLE = {"revolute", "continuous", "prismatic"}
INERTIA_KEYS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")


@dataclass(frozen=True)
class UrdfJoint:
    """What the URDF says of one movable joint: its kind, position limits, effort and velocity (0 if none)."""

    name: str
    kind: str  # revolute, continuous or prismatic
    lower: float
    upper: float
    effort: float
    velocity: float
    mimic: str | None  # the joint it mimics


def attach_model(robot: Robot, urdf_path: Path, sheet_path: Path) -> Robot:
    """`robot` with the pinocchio model of `urdf_path`, checked against the sheet's joints."""
    root = read_urdf(urdf_path)
    info = urdf_joints(root, urdf_path)
    check_locked(robot.locked, info, urdf_path, sheet_path)
    model = lock(build_model(urdf_path, root), robot.locked)
    prismatic = joint_kinds(model, urdf_path)
    check_joint_names(model, robot.joint_names, urdf_path, sheet_path)
    joints = tuple(_fit_joint(j, p, info[j.name], urdf_path, sheet_path) for j, p in zip(robot.joints, prismatic))
    model.gravity = pin.Motion(np.asarray(robot.gravity, float), np.zeros(3))
    model.armature = np.array([reflected_inertia(j) for j in joints])
    model.lowerPositionLimit = np.array([j.position_min for j in joints])
    model.upperPositionLimit = np.array([j.position_max for j in joints])
    if robot.payload is not None:
        attach_payload(model, robot.payload)
    _check_home(robot.home, joints, sheet_path)
    return replace(robot, model=model, joints=joints, urdf=urdf_path)


def read_urdf(path: Path) -> ElementTree.Element:
    """The URDF's XML root, its links' inertials checked; a missing or malformed file is a PtpError naming it."""
    if not path.is_file():
        raise PtpError(f"{path}: no such URDF file (the drive sheet's `urdf` names it, relative to the robot folder)")
    try:
        root = ElementTree.parse(path).getroot()
    except ElementTree.ParseError as exc:
        line, column = exc.position
        raise PtpError(f"{path}: line {line}, column {column}: not well-formed XML") from None
    except OSError as exc:
        raise PtpError(f"{path}: cannot read: {exc.strerror or exc}") from None
    for link in root.iter("link"):
        check_inertial(link, path)
    return root


def check_inertial(link: ElementTree.Element, path: Path) -> None:
    """A link's mass is a finite number >= 0 and its inertia a rigid body's (positive semi-definite)."""
    name = link.get("name", "?")
    inertial = link.find("inertial")
    if inertial is None:
        return
    mass = inertial.find("mass")
    values = [_attribute(mass, "value", path, f"link {name}: mass")] if mass is not None else []
    if values and not (math.isfinite(values[0]) and values[0] >= 0):
        raise PtpError(f"{path}: link {name}: mass {values[0]} must be a finite number, at least 0")
    tensor = inertial.find("inertia")
    if tensor is None:
        return
    components = np.array([_attribute(tensor, k, path, f"link {name}: inertia {k}") for k in INERTIA_KEYS])
    for key, value in zip(INERTIA_KEYS, components):
        if not math.isfinite(value):
            raise PtpError(f"{path}: link {name}: inertia {key} = {value} is not a finite number")
    problem = inertia_problem(components)
    if problem:
        raise PtpError(f"{path}: link {name}: inertia {problem}; no rigid body has it")


def _attribute(element: ElementTree.Element, key: str, path: Path, what: str) -> float:
    text = element.get(key, "0")
    try:
        return float(text)
    except ValueError:
        raise PtpError(f"{path}: {what} = {text!r} is not a number") from None


def urdf_joints(root: ElementTree.Element, path: Path) -> dict[str, UrdfJoint]:
    """The URDF's movable joints by name, as its <joint> elements describe them."""
    out = {}
    for joint in root.iter("joint"):
        kind, name = joint.get("type", ""), joint.get("name", "?")
        if kind not in MOVABLE:
            continue
        limit = joint.find("limit")
        limit = ElementTree.Element("limit") if limit is None else limit
        value = {key: _attribute(limit, key, path, f"joint {name}: limit {key}") for key in limit.attrib}
        bounded = kind != "continuous"
        mimic = joint.find("mimic")
        out[name] = UrdfJoint(
            name, kind, value.get("lower", -math.inf) if bounded else -math.inf,
            value.get("upper", math.inf) if bounded else math.inf, value.get("effort", 0.0), value.get("velocity", 0.0),
            None if mimic is None else mimic.get("joint", "?"),
        )
    return out


def check_locked(locked: tuple[LockedJoint, ...], info: dict[str, UrdfJoint], urdf: Path, where: Path) -> None:
    """Locked joints are movable joints of the URDF, within its limits; mimic joints must be locked."""
    names = {j.name for j in locked}
    for j in locked:
        if j.name not in info:
            raise PtpError(f"{where}: locked joint {j.name} is not a movable joint of {urdf} "
                           f"(its movable joints: {', '.join(info) or 'none'})")
        u = info[j.name]
        if not u.lower <= j.position <= u.upper:
            raise PtpError(f"{where}: locked joint {j.name}: position {j.position} is outside its URDF limits "
                           f"{u.lower} .. {u.upper}")
    for u in info.values():
        if u.mimic is not None and u.name not in names:
            raise PtpError(
                f"{urdf}: joint {u.name} mimics joint {u.mimic}, which cannot be planned; lock it in the drive "
                f"sheet ([[locked]] name = \"{u.name}\", position = ...) or make it fixed"
            )


def build_model(path: Path, root: ElementTree.Element) -> pin.Model:
    """The pinocchio model of a URDF read by `read_urdf`, its continuous joints made revolute (in `root` too;
    their limits are set later)."""
    for joint in root.iter("joint"):
        if joint.get("type") == "continuous":
            joint.set("type", "revolute")
            limit = joint.find("limit")
            limit = ElementTree.SubElement(joint, "limit") if limit is None else limit
            limit.attrib.update({"lower": "0", "upper": "0", "effort": limit.get("effort", "0"),
                                 "velocity": limit.get("velocity", "0")})
    with _stderr_lines() as lines:
        try:
            return pin.buildModelFromXML(ElementTree.tostring(root, encoding="unicode"))
        except (ValueError, RuntimeError) as exc:
            error = exc
    said = [ln.removeprefix("Error:").strip() for ln in lines if ln.startswith("Error:")]
    raise PtpError(f"{path}: not a valid URDF: {said[0] if said else error}")


@contextmanager
def _stderr_lines() -> Iterator[list[str]]:
    """Collect what C++ code (urdfdom) writes to file descriptor 2, instead of letting it reach the terminal."""
    lines: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield lines
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            lines.extend(sink.read().decode("utf-8", "replace").splitlines())


def lock(model: pin.Model, locked: tuple[LockedJoint, ...]) -> pin.Model:
    """The model with the locked joints fixed at their positions (a gripper becomes part of the last link)."""
    if not locked:
        return model
    q = pin.neutral(model)
    ids = [model.getJointId(j.name) for j in locked]
    for i, j in zip(ids, locked):
        q[model.joints[i].idx_q] = j.position
    return pin.buildReducedModel(model, ids, q)


def joint_kinds(model: pin.Model, path: Path) -> list[bool]:
    """Whether each joint is prismatic, after checking the model is one serial chain of 1-dof joints."""
    names = list(model.names)
    kinds = []
    for i in range(1, model.njoints):
        parent = model.parents[i]
        if parent != i - 1:
            raise PtpError(
                f"{path}: not a serial chain: joint {names[i]} hangs from "
                f"{names[parent] if parent else 'the base'}, not from {names[i - 1]}; "
                "only single serial arms can be planned (make side branches fixed joints)"
            )
        short = model.joints[i].shortname()
        if short not in REVOLUTE | PRISMATIC:
            raise PtpError(f"{path}: joint {names[i]} is {_urdf_kind(short)}; only revolute and prismatic joints work")
        kinds.append(short in PRISMATIC)
    return kinds


def _urdf_kind(short: str) -> str:
    if "FreeFlyer" in short:
        return "floating"
    if "Planar" in short:
        return "planar"
    return f"of pinocchio type {short}"


def check_joint_names(model: pin.Model, sheet: tuple[str, ...], urdf: Path, where: Path) -> None:
    """The sheet lists exactly the URDF's movable joints, in chain order."""
    chain = tuple(model.names[1:])
    listed = ", ".join(chain) or "none"
    for name in sheet:
        if name not in chain:
            raise PtpError(f"{where}: joint {name} is not a movable joint of {urdf} (its movable joints: {listed})")
    missing = [n for n in chain if n not in sheet]
    if missing:
        raise PtpError(f"{where}: {urdf} has movable joint(s) {', '.join(missing)} that the sheet does not list")
    if sheet != chain:
        raise PtpError(f"{where}: joints are listed as {', '.join(sheet)}; list them in chain order: {listed}")


def _fit_joint(joint: Joint, prismatic: bool, urdf_joint: UrdfJoint, urdf: Path, where: Path) -> Joint:
    """The sheet's joint with its kind, position limits (the sheet's own where given, else the URDF's) and the
    URDF's effort and velocity where the sheet gives no torque or speed."""
    low = joint.position_min if math.isfinite(joint.position_min) else urdf_joint.lower
    high = joint.position_max if math.isfinite(joint.position_max) else urdf_joint.upper
    if not low < high:
        raise PtpError(
            f"{where}: joint {joint.name}: position limits {low} .. {high} (from the sheet and {urdf}) "
            "leave no range; fix position_min / position_max"
        )
    linear = joint.max_speed_unit in LINEAR_UNITS
    if joint.max_speed_unit and linear != prismatic:
        kind = "prismatic (give m/s or mm/s)" if prismatic else "revolute (give rad/s, deg/s or rpm)"
        raise PtpError(f"{where}: joint {joint.name}: max_speed is in {joint.max_speed_unit}, but the joint is {kind}")
    fitted = replace(joint, position_min=low, position_max=high, prismatic=prismatic,
                     continuous=urdf_joint.kind == "continuous")
    fitted = _urdf_fallback(fitted, urdf_joint, urdf, where)
    _check_speed(fitted, where)
    return fitted


def _urdf_fallback(joint: Joint, urdf_joint: UrdfJoint, urdf: Path, where: Path) -> Joint:
    """The joint with the URDF's effort as rated torque and velocity as max speed, where the sheet gives none."""
    taken = []
    if joint.rated_torque is None:
        if not urdf_joint.effort > 0:
            raise PtpError(f"{where}: joint {joint.name}: rated_torque is missing, and {urdf} gives no <limit effort> "
                           "for it either")
        joint, taken = replace(joint, rated_torque=urdf_joint.effort), ["rated_torque"]
    if not joint.speed_limits():
        if not urdf_joint.velocity > 0:
            raise PtpError(
                f"{where}: joint {joint.name}: no speed: give max_speed (rad/s, or text like \"180 deg/s\"), "
                f"gearbox_max_output_speed, or motor_rated_speed with gear_ratio; {urdf} gives no <limit velocity>"
            )
        joint, taken = replace(joint, max_speed=urdf_joint.velocity), [*taken, "max_speed"]
    if joint.peak_torque is not None and joint.peak_torque < joint.rated_torque:
        raise PtpError(f"{where}: joint {joint.name}: peak_torque {joint.peak_torque} is below the rated torque "
                       f"{joint.rated_torque} (from {urdf})")
    return replace(joint, from_urdf=tuple(taken))


def _check_speed(joint: Joint, where: Path) -> None:
    """Every speed the joint's figures give is one the planner can compute with."""
    low, high = LIMIT_RANGE
    unit = "m/s" if joint.prismatic else "rad/s"
    for source, speed in joint.speed_limits().items():
        if not low <= speed <= high:
            raise PtpError(
                f"{where}: joint {joint.name}: {source} gives a speed of {speed:.4g} {unit}, outside "
                f"[{low:g}, {high:g}]; check its units"
            )


def reflected_inertia(joint: Joint) -> float:
    """Motor inertia seen at the joint, J_m N^2 (kg m^2), with N in motor rad per joint rad (or per m)."""
    if joint.motor_inertia == 0:
        return 0.0
    ratio = joint.gear_ratio * (2.0 * math.pi if joint.prismatic else 1.0)
    return joint.motor_inertia * ratio * ratio


def flange_frame(model: pin.Model) -> pin.Frame:
    """The frame payloads attach to: `tool0` if the URDF has it on the last joint, else the last joint's link."""
    last = model.njoints - 1
    if model.existFrame(FLANGE) and model.frames[model.getFrameId(FLANGE)].parentJoint == last:
        return model.frames[model.getFrameId(FLANGE)]
    return next(f for f in model.frames if f.parentJoint == last and f.type == pin.FrameType.BODY)


def attach_payload(model: pin.Model, payload: Payload) -> None:
    """Add the payload's rigid inertia (given in the flange frame) to the last body."""
    ixx, iyy, izz, ixy, ixz, iyz = payload.inertia
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    frame = flange_frame(model)
    body = frame.placement.act(pin.Inertia(payload.mass, np.asarray(payload.com, float), tensor))
    model.inertias[frame.parentJoint] = model.inertias[frame.parentJoint] + body


def _check_home(home: np.ndarray | None, joints: tuple[Joint, ...], where: Path) -> None:
    if home is None:
        return
    for value, j in zip(home, joints):
        if not j.position_min <= value <= j.position_max:
            raise PtpError(
                f"{where}: home: joint {j.name} = {value} is outside its position limits "
                f"{j.position_min} .. {j.position_max}"
            )
