"""Write jobs/generated/: 50 waypoint files of 5 to 20 random reachable UR5e configurations.

Reachable here means inside the joint ranges below (a subset of the URDF's +/-360 deg) and
with every link origin past the shoulder and the tool flange at least 5 cm above the
mounting plane (forward kinematics of robots/ur5e/ur5e.urdf with pinocchio). Self-collision
is not checked.
The seed makes the files reproducible: run `python jobs/generate.py` from the repository.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

SEED = 20240601
FILES = 50
POINTS = (5, 20)  # fewest and most waypoints per file
CLEARANCE = 0.05  # m above the mounting plane (z = 0 of the base)
# Sampling ranges, rad: shoulder lift keeps the upper arm above horizontal, the elbow stays off its stop.
LOW = np.array([-np.pi, -np.pi, -0.9 * np.pi, -np.pi, -np.pi, -np.pi])
HIGH = np.array([np.pi, 0.0, 0.9 * np.pi, np.pi, np.pi, np.pi])
HERE = Path(__file__).resolve().parent
URDF = HERE.parent / "robots" / "ur5e" / "ur5e.urdf"


def reachable(model: pin.Model, data: pin.Data, q: np.ndarray) -> bool:
    """Every frame that the shoulder lift moves (link origins and the flange) clears the mounting plane."""
    pin.framesForwardKinematics(model, data, q)
    return min(data.oMf[i].translation[2] for i, f in enumerate(model.frames) if f.parentJoint >= 2) >= CLEARANCE


def waypoints(rng: np.random.Generator, model: pin.Model, data: pin.Data, n: int) -> np.ndarray:
    """`n` reachable configurations, drawn uniformly in the ranges and kept if they clear the plane."""
    points = []
    while len(points) < n:
        q = rng.uniform(LOW, HIGH)
        if reachable(model, data, q):
            points.append(q)
    return np.array(points)


def main() -> None:
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    names = list(model.names)[1:]
    rng = np.random.default_rng(SEED)
    folder = HERE / "generated"
    folder.mkdir(exist_ok=True)
    for k in range(1, FILES + 1):
        q = waypoints(rng, model, data, int(rng.integers(POINTS[0], POINTS[1] + 1)))
        lines = [f"# UR5e waypoints, rad: file {k} of {FILES} written by jobs/generate.py (seed {SEED})", ",".join(names)]
        lines += [",".join(f"{x:.6f}" for x in row) for row in q]
        (folder / f"ur5e_{k:03d}.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
