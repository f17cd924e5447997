"""Generated URDFs of arms no bundled robot has: a 7-DOF arm with a continuous base joint, a prismatic
axis and a two-finger gripper (the second finger mimics the first), in the ROS style third parties publish."""

from __future__ import annotations

from pathlib import Path

# (name, type, axis, lower, upper, effort, velocity, link mass kg, link length m): made-up numbers
ARM7 = (
    ("base_yaw", "continuous", "0 0 1", None, None, 400.0, 2.0, 6.0, 0.30),
    ("shoulder", "revolute", "0 1 0", -2.0, 2.0, 400.0, 2.0, 5.0, 0.40),
    ("upper_roll", "revolute", "0 0 1", -2.9, 2.9, 150.0, 2.5, 3.0, 0.10),
    ("telescope", "prismatic", "0 0 1", 0.0, 0.2, 600.0, 0.5, 2.5, 0.30),
    ("elbow", "revolute", "0 1 0", -2.5, 2.5, 120.0, 3.0, 2.0, 0.30),
    ("wrist_roll", "revolute", "0 0 1", -2.9, 2.9, 30.0, 4.0, 1.0, 0.10),
    ("wrist_pitch", "revolute", "0 1 0", -2.0, 2.0, 30.0, 4.0, 0.8, 0.10),
)


def inertial(mass: float, length: float) -> str:
    """A slender box link of `mass` along z, centre of mass at half its length."""
    side = mass * length**2 / 12.0 + 1e-4
    return (
        f'<inertial><origin xyz="0 0 {length / 2}"/><mass value="{mass}"/>'
        f'<inertia ixx="{side}" iyy="{side}" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial>'
    )


def joint_xml(name: str, kind: str, parent: str, child: str, z: float, axis: str, limit: str, extra: str = "") -> str:
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="0 0 {z}"/><axis xyz="{axis}"/>{limit}{extra}</joint>'
    )


def arm7_urdf(gripper: bool = True, mimic: bool = True) -> str:
    """The generated 7-DOF arm; with `gripper`, a hand with two prismatic fingers (the second mimicking the first)."""
    parts = ['<?xml version="1.0"?>', '<robot name="gen7">', '<link name="base_link"/>']
    parent, z = "base_link", 0.1
    for name, kind, axis, low, high, effort, velocity, mass, length in ARM7:
        child = f"{name}_link"
        bounds = "" if low is None else f'lower="{low}" upper="{high}" '
        limit = f'<limit {bounds}effort="{effort}" velocity="{velocity}"/>'
        parts.append(joint_xml(name, kind, parent, child, z, axis, limit))
        parts.append(f'<link name="{child}">{inertial(mass, length)}</link>')
        parent, z = child, length
    parts.append(joint_xml("flange", "fixed", parent, "tool0", z, "0 0 1", ""))
    parts.append('<link name="tool0"/>')
    if gripper:
        parts.append(joint_xml("hand_joint", "fixed", "tool0", "hand", 0.0, "0 0 1", ""))
        parts.append(f'<link name="hand">{inertial(0.6, 0.05)}</link>')
        finger = '<limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/>'
        parts.append(joint_xml("finger_joint1", "prismatic", "hand", "finger1", 0.05, "0 1 0", finger))
        copy = '<mimic joint="finger_joint1"/>' if mimic else ""
        parts.append(joint_xml("finger_joint2", "prismatic", "hand", "finger2", 0.05, "0 -1 0", finger, copy))
        parts += [f'<link name="finger{i}">{inertial(0.05, 0.02)}</link>' for i in (1, 2)]
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


def write_arm7(folder: Path, **options: bool) -> Path:
    """Write gen7.urdf into `folder` (created) and return its path."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "gen7.urdf"
    path.write_text(arm7_urdf(**options), encoding="utf-8")
    return path


if __name__ == "__main__":  # python tests/urdfgen.py FOLDER: the URDF of the README's "Your own robot"
    import sys

    print(write_arm7(Path(sys.argv[1])))
