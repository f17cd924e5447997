"""URDF robots: build the pinocchio model of a serial arm and fit it to its drive sheet.

The URDF gives geometry, masses and position limits; the drive sheet gives the drives.
Here they meet: the URDF's movable joints must be the sheet's joints in chain order,
each revolute or prismatic. The reflected motor inertia becomes the model's armature,
the sheet's gravity and flange payload go into the model, and the sheet's position
limits override the URDF's where given.
"""

from __future__ import annotations

import math
import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pinocchio as pin

from ptp_tui.errors import PtpError
from ptp_tui.robot import Joint, Payload, Robot

REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
PRISMATIC = {"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"}
FLANGE = "tool0"  # the flange frame's name in ROS-Industrial URDFs (REP 199)


def attach_model(robot: Robot, urdf_path: Path, sheet_path: Path) -> Robot:
    """`robot` with the pinocchio model of `urdf_path`, checked against the sheet's joints."""
    model = build_model(urdf_path)
    prismatic = joint_kinds(model, urdf_path)
    check_joint_names(model, robot.joint_names, urdf_path, sheet_path)
    joints = tuple(
        _fit_joint(j, p, model, i, urdf_path, sheet_path) for i, (j, p) in enumerate(zip(robot.joints, prismatic))
    )
    model.gravity = pin.Motion(np.asarray(robot.gravity, float), np.zeros(3))
    model.armature = np.array([reflected_inertia(j) for j in joints])
    model.lowerPositionLimit = np.array([j.position_min for j in joints])
    model.upperPositionLimit = np.array([j.position_max for j in joints])
    if robot.payload is not None:
        attach_payload(model, robot.payload)
    _check_home(robot.home, joints, sheet_path)
    return replace(robot, model=model, joints=joints)


def build_model(path: Path) -> pin.Model:
    """Parse a URDF file with pinocchio; a missing or malformed file is a PtpError naming it."""
    if not path.is_file():
        raise PtpError(f"{path}: no such URDF file (the drive sheet's `urdf` names it, relative to the robot folder)")
    try:
        ElementTree.parse(path)
    except ElementTree.ParseError as exc:
        line, column = exc.position
        raise PtpError(f"{path}: line {line}, column {column}: not well-formed XML") from None
    except OSError as exc:
        raise PtpError(f"{path}: cannot read: {exc.strerror or exc}") from None
    with _stderr_lines() as lines:
        try:
            return pin.buildModelFromUrdf(str(path))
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
    if "RUB" in short or "Unbounded" in short:
        return "continuous (give it type revolute with limits)"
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


def _fit_joint(joint: Joint, prismatic: bool, model: pin.Model, index: int, urdf: Path, where: Path) -> Joint:
    """The sheet's joint with its kind and position limits (the sheet's own where given, else the URDF's)."""
    low = joint.position_min if math.isfinite(joint.position_min) else float(model.lowerPositionLimit[index])
    high = joint.position_max if math.isfinite(joint.position_max) else float(model.upperPositionLimit[index])
    if not low < high:
        raise PtpError(
            f"{where}: joint {joint.name}: position limits {low} .. {high} (from the sheet and {urdf}) "
            "leave no range; fix position_min / position_max"
        )
    return replace(joint, position_min=low, position_max=high, prismatic=prismatic)


def reflected_inertia(joint: Joint) -> float:
    """Motor inertia seen at the joint, J_m N^2 (kg m^2), with N in motor rad per joint rad (or per m)."""
    ratio = joint.gear_ratio * (2.0 * math.pi if joint.prismatic else 1.0)
    return joint.motor_inertia * ratio**2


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
