"""Continuous plans on robots with dynamics (issues 13 and 15): what the planner accepts the verifier passes.

A UR5e carrying 5 kg (a sheet written here, not a bundled robot) and the 7-joint test arm: the
continuous plan is confirmed with verification's own samples and torque model, so verification
passes it, and an independent per-sample RNEA (pinocchio's plain `rnea`) on its samples stays
within rated torque too.
"""

import shutil
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from conftest import ROOT
from ptp_tui.api import plan_robot
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.robot import load_robot
from ptp_tui.verify import check_times, verify

ARM7 = ROOT / "tests" / "data" / "robots" / "arm7"
PAYLOAD = """
[payload]                        # 5 kg, 10 cm beyond the flange (a test load, made up)
mass = 5.0
com = [0.0, 0.0, 0.1]
inertia = [0.01, 0.01, 0.005, 0.0, 0.0, 0.0]
"""
EXAMPLES = settings.default.max_examples


@pytest.fixture(scope="module")
def loaded_robots(tmp_path_factory):
    """The bundled UR5e with a 5 kg payload, and the 7-joint test arm."""
    folder = tmp_path_factory.mktemp("ur5e_5kg")
    shutil.copy(ROOT / "robots" / "ur5e" / "ur5e.urdf", folder / "ur5e.urdf")
    sheet = (ROOT / "robots" / "ur5e" / "robot.toml").read_text()
    (folder / "robot.toml").write_text(sheet + PAYLOAD)
    return {"ur5e_5kg": load_robot(folder), "arm7": load_robot(ARM7)}


def independent_torque_use(robot, traj) -> float:
    """Largest |RNEA + friction| / rated over verification's samples, one pinocchio `rnea` call per sample."""
    state = traj.evaluate(check_times(traj))
    data = robot.model.createData()
    viscous = np.array([j.viscous_friction for j in robot.joints])
    coulomb = np.array([j.coulomb_friction for j in robot.joints])
    rated = np.array([j.rated_torque for j in robot.joints])
    worst = 0.0
    for q, qd, qdd in zip(state.q, state.qd, state.qdd):
        tau = pin.rnea(robot.model, data, q, qd, qdd) + viscous * qd + coulomb * np.sign(qd)
        worst = max(worst, float(np.max(np.abs(tau) / rated)))
    return worst


@settings(max_examples=max(4, EXAMPLES // 10))
@given(data=st.data())
def test_continuous_plans_with_a_payload_verify_and_stay_within_rated_torque(loaded_robots, data):
    robot = loaded_robots[data.draw(st.sampled_from(sorted(loaded_robots)))]
    low, high = robot.position_limits
    low, high = np.maximum(low, -2.5), np.minimum(high, 2.5)
    n = data.draw(st.integers(3, 5))
    fractions = data.draw(hnp.arrays(float, (n, robot.n_joints), elements=st.floats(0.1, 0.9)))
    waypoints = low + fractions * (high - low)
    try:
        limits = segment_limits(robot, waypoints)
    except PtpError:  # 5 kg is more than the arm holds stretched out: such waypoints are refused, not planned
        assume(False)
    traj = plan_robot(robot, waypoints, "continuous")
    report = verify(traj, robot, limits)
    assert report.ok, [(v.quantity, v.joint, v.segment, v.utilisation) for v in report.violations()[:5]]
    assert independent_torque_use(robot, traj) <= 1.0 + 1e-9
