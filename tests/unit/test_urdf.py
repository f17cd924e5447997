"""ptp_tui.urdf: the pinocchio model fitted to the drive sheet (kinds, armature, gravity, payload, limits, errors)."""

import math

import numpy as np
import pinocchio as pin
import pytest

from ptp_tui.errors import PtpError
from ptp_tui import dynamics
from ptp_tui.robot import load_robot
from helpers import ROBOTS, variant

G = 9.81
PAYLOAD = '[[joints]]\nname = "shoulder"'  # the sheet text a payload table goes before


@pytest.fixture(scope="module")
def planar2():
    return load_robot(ROBOTS / "planar2")


def planar2_elbow_gravity(q, gravity=G, extra_mass=0.0, extra_reach=0.0):
    """Closed form: elbow gravity torque of planar2 (m2 = 2 kg at lc2 = 0.15 m), plus a point mass at `extra_reach`."""
    return (2.0 * 0.15 + extra_mass * extra_reach) * gravity * math.cos(q[0] + q[1])


def test_planar2_model_takes_kinds_armature_gravity_and_limits(planar2):
    assert planar2.joint_names == ("shoulder", "elbow")
    assert [j.prismatic for j in planar2.joints] == [False, False]
    np.testing.assert_allclose(planar2.model.armature, [2e-5 * 100**2, 2e-5 * 50**2], rtol=1e-15)
    np.testing.assert_array_equal(planar2.model.gravity.linear, [0.0, 0.0, -9.81])
    low, high = planar2.position_limits
    np.testing.assert_array_equal(low, [-3.0, -2.5])  # both from the URDF
    np.testing.assert_array_equal(high, [3.0, 2.0])  # the elbow's 2.0 overrides the URDF's 2.5
    np.testing.assert_array_equal(planar2.model.upperPositionLimit, high)


def test_prismatic_lift_reflects_its_motor_through_the_screw():
    arm7 = load_robot(ROBOTS / "arm7")
    assert arm7.n_joints == 7
    assert [j.prismatic for j in arm7.joints] == [True] + [False] * 6
    # 200 motor turns per metre = 400 pi rad/m; armature in kg
    assert arm7.model.armature[0] == pytest.approx(1e-5 * (2 * math.pi * 200) ** 2, rel=1e-15)


def test_lift_carries_every_mass_and_the_payload():
    arm7 = load_robot(ROBOTS / "arm7")
    rng = np.random.default_rng(7)
    low, high = arm7.position_limits
    for q in rng.uniform(low, high, (20, 7)):
        assert dynamics.gravity(arm7, q)[0] == pytest.approx((25.3 + 2.0) * G, rel=1e-12)


def test_sheet_gravity_goes_into_the_model(tmp_path):
    mars = load_robot(variant(tmp_path, "planar2", {"gravity = [0.0, 0.0, -9.81]": "gravity = [0.0, 0.0, -3.71]"}))
    q = np.array([0.4, -1.1])
    assert dynamics.gravity(mars, q)[1] == pytest.approx(planar2_elbow_gravity(q, 3.71), rel=1e-12)


def test_payload_hangs_at_the_flange_frame(tmp_path):
    table = '[payload]\nmass = 1.5\ncom = [0.05, 0.0, 0.0]\ninertia = [0.001, 0.001, 0.001, 0.0, 0.0, 0.0]\n\n'
    loaded = load_robot(variant(tmp_path, "planar2", {PAYLOAD: table + PAYLOAD}))
    rng = np.random.default_rng(3)
    for q in rng.uniform([-3, -2.5], [3, 2], (20, 2)):
        # tool0 is 0.3 m along link 2, the payload's centre of mass 0.05 m beyond it
        assert dynamics.gravity(loaded, q)[1] == pytest.approx(planar2_elbow_gravity(q, G, 1.5, 0.35), rel=1e-12)


def test_payload_without_tool0_hangs_at_the_last_link(tmp_path):
    urdf = (ROBOTS / "planar2" / "planar2.urdf").read_text()
    start = urdf.index('  <joint name="tool0_joint"')
    urdf = urdf[:start] + urdf[urdf.index("</robot>") :]
    table = '[payload]\nmass = 1.5\ncom = [0.05, 0.0, 0.0]\n\n'
    loaded = load_robot(variant(tmp_path, "planar2", {PAYLOAD: table + PAYLOAD}, urdf=urdf))
    q = np.array([0.2, 0.9])
    assert dynamics.gravity(loaded, q)[1] == pytest.approx(planar2_elbow_gravity(q, G, 1.5, 0.05), rel=1e-12)


def test_payload_inertia_adds_about_the_axis(tmp_path, planar2):
    table = '[payload]\nmass = 0.0\ninertia = [0.0, 0.3, 0.0, 0.0, 0.0, 0.0]\n\n'
    loaded = load_robot(variant(tmp_path, "planar2", {PAYLOAD: table + PAYLOAD}))
    q = np.zeros(2)
    before = pin.crba(planar2.model, planar2.model.createData(), q)
    after = pin.crba(loaded.model, loaded.model.createData(), q)
    np.testing.assert_allclose(after - before, [[0.3, 0.3], [0.3, 0.3]], atol=1e-14)


def urdf_error(tmp_path, urdf: str) -> str:
    with pytest.raises(PtpError) as info:
        load_robot(variant(tmp_path, "planar2", {}, urdf=urdf))
    return str(info.value)


def test_continuous_joint_is_revolute_within_the_sheets_limits_or_none(tmp_path, planar2):
    urdf = (ROBOTS / "planar2" / "planar2.urdf").read_text().replace('name="elbow" type="revolute"', 'name="elbow" type="continuous"')
    loaded = load_robot(variant(tmp_path, "planar2", {}, urdf=urdf))
    assert [j.continuous for j in loaded.joints] == [False, True] and loaded.model.nq == 2
    low, high = loaded.position_limits
    np.testing.assert_array_equal(low, [-3.0, -math.inf])  # the URDF's 2.5 no longer applies; no sheet minimum
    np.testing.assert_array_equal(high, [3.0, 2.0])  # the sheet's position_max
    q = np.array([0.3, 7.0])  # beyond a turn
    assert dynamics.gravity(loaded, q)[1] == pytest.approx(planar2_elbow_gravity(q), rel=1e-12)


def test_malformed_xml_names_the_file_and_line(tmp_path):
    urdf = (ROBOTS / "planar2" / "planar2.urdf").read_text().replace("<link name=\"link1\">", "<link name=\"link1\"", 1)
    message = urdf_error(tmp_path, urdf)
    assert "planar2.urdf: line" in message and "not well-formed XML" in message


def test_invalid_urdf_reports_the_parser_reason_and_nothing_else(tmp_path, capfd):
    urdf = (ROBOTS / "planar2" / "planar2.urdf").read_text()
    urdf = urdf.replace('<limit lower="-2.5" upper="2.5" effort="40" velocity="6"/>', "")
    message = urdf_error(tmp_path, urdf)
    assert "not a valid URDF" in message and "Joint [elbow]" in message and "does not specify limits" in message
    captured = capfd.readouterr()
    assert captured.err == "" and captured.out == ""


def test_sheet_order_must_follow_the_chain(tmp_path):
    sheet = (ROBOTS / "planar2" / "robot.toml").read_text()
    swapped = {'name = "shoulder"': 'name = "TMP"', 'name = "elbow"': 'name = "shoulder"'}
    folder = variant(tmp_path, "planar2", swapped)
    text = (folder / "robot.toml").read_text().replace('name = "TMP"', 'name = "elbow"')
    (folder / "robot.toml").write_text(text)
    assert sheet != text
    with pytest.raises(PtpError, match=r"robot.toml: joints are listed as elbow, shoulder; list them in chain order: shoulder, elbow"):
        load_robot(folder)


def test_urdf_joint_missing_from_the_sheet(tmp_path):
    sheet = (ROBOTS / "planar2" / "robot.toml").read_text()
    folder = variant(tmp_path, "planar2", {})
    (folder / "robot.toml").write_text(sheet[: sheet.index('[[joints]]\nname = "elbow"')].replace("home = [0.0, 0.0]", ""))
    with pytest.raises(PtpError, match=r"planar2.urdf has movable joint\(s\) elbow that the sheet does not list"):
        load_robot(folder)


def test_sheet_limit_beyond_the_urdf_range_is_refused(tmp_path):
    folder = variant(tmp_path, "planar2", {"motor_inertia = 2e-5              # made up\n\n": "motor_inertia = 2e-5\nposition_min = 3.5\n\n"})
    with pytest.raises(PtpError, match=r"joint shoulder: position limits 3.5 .. 3.0 .*leave no range"):
        load_robot(folder)


def test_home_outside_the_limits_is_refused(tmp_path):
    folder = variant(tmp_path, "planar2", {"home = [0.0, 0.0]": "home = [0.0, 2.2]"})
    with pytest.raises(PtpError, match=r"home: joint elbow = 2.2 is outside its position limits -2.5 .. 2.0"):
        load_robot(folder)
