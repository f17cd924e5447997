"""`ptp robot init`: a first drive sheet written from a URDF, every number marked as read or to be filled.

Nothing is invented: torque and speed lines stay commented out (so the URDF's
<limit effort velocity> stands in for them, labelled as such) until the datasheet's
figures are filled in. Gripper joints are suggested as locked.
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from ptp_tui.errors import PtpError
from ptp_tui.urdf import UrdfJoint, build_model, read_urdf, urdf_joints

GRIPPER = re.compile(r"finger|gripper|grip|jaw|claw", re.IGNORECASE)
HEADER = """\
# Drive sheet of {name}, written by `ptp robot init` from {source}.
# [URDF] marks a number read from the URDF; TO FILL marks one to take from the drives' datasheets.
# A commented-out rating is not used: the URDF's <limit effort> (torque) and <limit velocity> (speed)
# stand in for it, and `ptp limits` and runs.parquet say so. `ptp robot check FOLDER` lists what is left.
# max_speed takes a number in rad/s (m/s for prismatic joints) or text with a unit: "180 deg/s", "30 rpm".

name = "{name}"
description = "{name}, from its URDF"  # TO FILL
urdf = "{urdf}"  # copied from {source}
torque_margin = 0.2  # fraction of rated torque kept back for Coriolis, friction (paper Sec. IV.B); project default, assumed
accel_time = 0.1  # s to reach constant acceleration (paper Sec. IV.C); project default, assumed
gravity = [0.0, 0.0, -9.81]  # m/s^2 in the base frame: floor mounting, assumed
home = [{home}]  # the URDF's zero pose, moved inside each joint's limits [URDF]; TO FILL with the arm's home
"""


def init_folder(urdf: Path, out: Path | None) -> Path:
    """Write OUT/robot.toml and a copy of the URDF (default OUT: robots/<the URDF's robot name>); nothing is replaced."""
    if not urdf.is_file():
        raise PtpError(f"{urdf}: no such URDF file")
    root = read_urdf(urdf)
    info = urdf_joints(root, urdf)
    if not info:
        raise PtpError(f"{urdf}: no movable joint (revolute, continuous or prismatic) to plan")
    text = urdf.read_text(encoding="utf-8")
    name = root.get("name") or urdf.stem
    folder = out if out is not None else Path("robots") / name
    sheet, copy = folder / "robot.toml", folder / urdf.name
    for path in (sheet, copy):
        if path.exists():
            raise PtpError(f"{path}: already exists; give another --out folder (nothing was written)")
    model = build_model(urdf, root)
    joints = [info[n] for n in model.names[1:]]  # chain (depth-first) order
    locked = suggested_locks(joints, [int(p) for p in model.parents[1:]])
    body = sheet_text(name, urdf, joints, locked)
    folder.mkdir(parents=True, exist_ok=True)
    _write_new(copy, text)
    _write_new(sheet, body)
    return folder


def suggested_locks(joints: list[UrdfJoint], parents: list[int]) -> set[str]:
    """Joints to lock: mimic and gripper-named joints, then any movable joint off the longest remaining chain."""
    locked = {j.name for j in joints if j.mimic is not None or GRIPPER.search(j.name)}
    depth = [0] * len(joints)
    for i, (j, parent) in enumerate(zip(joints, parents)):
        depth[i] = (depth[parent - 1] if parent else 0) + (j.name not in locked)
    arm, i = set(), max(range(len(joints)), key=lambda k: depth[k], default=-1)
    while i >= 0:
        arm.add(joints[i].name)
        i = parents[i] - 1
    return locked | {j.name for j in joints if j.name not in arm}


def sheet_text(name: str, urdf: Path, joints: list[UrdfJoint], locked: set[str]) -> str:
    """The drive sheet: the planned joints in chain order, then the locked ones."""
    planned = [j for j in joints if j.name not in locked]
    home = ", ".join(f"{_home(j):.6g}" for j in planned)
    parts = [HEADER.format(name=name, source=urdf.resolve(), urdf=urdf.name, home=home)]
    parts += [joint_text(j) for j in planned]
    parts += [locked_text(j) for j in joints if j.name in locked]
    return "\n".join(parts)


def joint_text(j: UrdfJoint) -> str:
    """One [[joints]] table: what the URDF gives as comments, the datasheet figures to fill in."""
    torque, speed, text = ("N", "m/s", "mm/s") if j.kind == "prismatic" else ("N m", "rad/s", "deg/s")
    limits = "none" if j.kind == "continuous" else f"{j.lower:g} .. {j.upper:g}"
    effort = f"the URDF's effort {j.effort:g} {torque} [URDF]" if j.effort > 0 else "nothing: the URDF gives no effort"
    velocity = f"the URDF's velocity {j.velocity:g} {speed} [URDF]" if j.velocity > 0 else "nothing: the URDF gives none"
    return (
        "[[joints]]\n"
        f'name = "{j.name}"  # {j.kind}, position limits {limits} [URDF]\n'
        f"# rated_torque = 0.0  # TO FILL: {torque} continuous at the joint; until then {effort}\n"
        f"# max_speed = 0.0  # TO FILL: max joint speed, {speed} or \"... {text}\"; until then {velocity}\n"
        "# peak_torque, gear_ratio, motor_rated_speed, gearbox_max_output_speed, motor_inertia: TO FILL if published\n"
    )


def locked_text(j: UrdfJoint) -> str:
    """One [[locked]] table: a gripper or extra joint held at a position inside its URDF limits."""
    unit = "m" if j.kind == "prismatic" else "rad"
    why = f"mimics {j.mimic}" if j.mimic else "not part of the arm's chain (a gripper or extra joint)"
    return (
        f"[[locked]]  # {j.kind}, {why}: held still while planning\n"
        f'name = "{j.name}"\n'
        f"position = {_home(j):g}  # {unit}, inside its URDF limits {j.lower:g} .. {j.upper:g} [URDF]; TO FILL with "
        "the position the motion runs with\n"
    )


def _home(j: UrdfJoint) -> float:
    """0, moved inside the joint's URDF limits."""
    return min(max(0.0, j.lower), j.upper)


def _write_new(path: Path, text: str) -> None:
    """Write a file that must not exist yet, whole or not at all: a temporary file, then a hard link to it."""
    with tempfile.NamedTemporaryFile("w", encoding="utf-8", dir=path.parent, prefix=f".{path.name}.", delete=False) as tmp:
        tmp.write(text)
    try:
        os.link(tmp.name, path)
    except FileExistsError:
        raise PtpError(f"{path}: already exists; give another --out folder") from None
    finally:
        os.unlink(tmp.name)
