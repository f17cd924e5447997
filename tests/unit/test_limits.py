"""Limits from dynamics: closed forms, pinocchio's RNEA and CRBA as oracles, hand calculations, torque properties."""

import json
import math
import subprocess
import sys

import numpy as np
import pinocchio as pin
import polars as pl
import pytest
from hypothesis import given
from hypothesis import strategies as st
from typer.testing import CliRunner

from ptp_tui.api import plan_robot
from ptp_tui.cli import app
from ptp_tui import dynamics
from ptp_tui.errors import PtpError
from ptp_tui.limits import (
    configuration_limits,
    segment_limits,
    usable_torque,
    velocity_limits,
)
from ptp_tui.robot import load_robot
from helpers import BUNDLED, ROBOTS, variant

G = 9.81
RPM = 2 * math.pi / 60
runner = CliRunner()

ROBOT_NAMES = (*BUNDLED, "planar2", "arm7")
LOADED = {name: load_robot(name if name in BUNDLED else ROBOTS / name) for name in ROBOT_NAMES}


def configurations(name: str, min_size: int = 1, max_size: int = 1):
    """Hypothesis: a list of configurations of robot `name`, each within its position limits."""
    low, high = LOADED[name].position_limits
    point = st.tuples(*(st.floats(lo, hi, allow_nan=False) for lo, hi in zip(low, high))).map(np.array)
    return st.lists(point, min_size=min_size, max_size=max_size).map(np.array)


def planar2_gravity(q):
    """Closed form for tests/data/robots/planar2 (see its URDF): m1 3 kg at 0.2 m, m2 2 kg at 0.15 m, l1 0.5 m."""
    c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
    return np.array([(3 * 0.2 + 2 * 0.5) * G * c1 + 2 * 0.15 * G * c12, 2 * 0.15 * G * c12])


def planar2_inertia(q):
    """Closed-form B(q) of planar2, with armature 0.2 and 0.05 kg m^2 from the sheet's motor inertia and gears."""
    i1, i2, m1, m2, lc1, lc2, l1 = 0.05, 0.02, 3.0, 2.0, 0.2, 0.15, 0.5
    c2 = math.cos(q[1])
    b11 = i1 + i2 + m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2) + 0.2
    b12 = i2 + m2 * (lc2**2 + l1 * lc2 * c2)
    b22 = i2 + m2 * lc2**2 + 0.05
    return np.array([[b11, b12], [b12, b22]])


@given(configurations("planar2", 1, 5))
def test_planar2_gravity_and_inertia_match_closed_forms(qs):
    robot = LOADED["planar2"]
    np.testing.assert_allclose(dynamics.gravity(robot, qs), [planar2_gravity(q) for q in qs], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(dynamics.inertia(robot, qs), [planar2_inertia(q) for q in qs], rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("name", ROBOT_NAMES)
@given(data=st.data())
def test_gravity_is_rnea_at_rest_and_inertia_is_crba(name, data):
    robot = LOADED[name]
    qs = data.draw(configurations(name, 1, 4))
    model, scratch = robot.model, robot.model.createData()
    zero = np.zeros(robot.n_joints)
    gravity, inertia = dynamics.gravity(robot, qs), dynamics.inertia(robot, qs)
    for q, g, b in zip(qs, gravity, inertia):
        np.testing.assert_allclose(g, pin.rnea(model, scratch, q, zero, zero), rtol=1e-12, atol=1e-12)
        upper = np.triu(pin.crba(model, scratch, q))
        np.testing.assert_allclose(b, upper + np.triu(upper, 1).T, rtol=1e-12, atol=1e-14)
        np.testing.assert_array_equal(b, b.T)
    np.testing.assert_array_equal(dynamics.gravity(robot, qs[0]), gravity[0])  # one configuration in, one out


def test_puma560_matches_the_robotics_toolbox_published_values():
    # petercorke/robotics-toolbox-python tests/test_DHRobot.py, test_gravload and test_inertia, at the
    # toolbox's nominal pose qn = (0, pi/4, pi, 0, pi/4, 0); its inertia includes Jm G^2, as ours does.
    robot = LOADED["puma560"]
    qn = np.array([0, math.pi / 4, math.pi, 0, math.pi / 4, 0])
    np.testing.assert_allclose(dynamics.gravity(robot, qn), [0, 31.6399, 6.0351, 0, 0.0283, 0], atol=5e-5)
    toolbox = [
        [3.6594, -0.4044, 0.1006, -0.0025, 0.0000, -0.0000],
        [-0.4044, 4.4137, 0.3509, 0.0000, 0.0024, 0.0000],
        [0.1006, 0.3509, 0.9378, 0.0000, 0.0015, 0.0000],
        [-0.0025, 0.0000, 0.0000, 0.1925, 0.0000, 0.0000],
        [0.0000, 0.0024, 0.0015, 0.0000, 0.1713, 0.0000],
        [-0.0000, 0.0000, 0.0000, 0.0000, 0.0000, 0.1941],
    ]
    np.testing.assert_allclose(dynamics.inertia(robot, qn), toolbox, atol=5e-5)


def test_inertia_includes_the_reflected_motor_inertia():
    robot = LOADED["puma560"]
    bare = robot.model.copy()
    bare.armature[:] = 0.0
    q = robot.home
    reflected = [j.motor_inertia * j.gear_ratio**2 for j in robot.joints]
    diag = np.diag(dynamics.inertia(robot, q)) - np.diag(pin.crba(bare, bare.createData(), q))
    np.testing.assert_allclose(diag, reflected, rtol=1e-12)


def test_velocity_limits_by_hand():
    np.testing.assert_allclose(velocity_limits(LOADED["planar2"]), [25 * RPM, 60 * RPM], rtol=1e-15)
    arm7 = velocity_limits(LOADED["arm7"])
    assert arm7[0] == pytest.approx(12 / 60, rel=1e-15)  # lift: min(3000 / 200, 12) m/min in m/s
    np.testing.assert_allclose(arm7[1:], [25 * RPM, 25 * RPM, 30 * RPM, 50 * RPM, 50 * RPM, 50 * RPM], rtol=1e-15)
    # PUMA: motor max speed (rad/s, Corke 1996) / |G|, the sheet's documented joint limits
    puma = velocity_limits(LOADED["puma560"])
    np.testing.assert_allclose(puma, np.array([120, 163, 129, 406, 366, 440]) / np.array(
        [62.6111, 107.815, 53.7063, 76.0364, 71.923, 76.686]), rtol=1e-12)
    np.testing.assert_allclose(velocity_limits(LOADED["ur5e"]), [math.pi] * 6, rtol=1e-15)


def test_paper_acceleration_by_hand_at_a_fixed_configuration():
    robot = LOADED["planar2"]
    q = np.array([0.3, -0.4])
    c1, c12, c2 = math.cos(0.3), math.cos(-0.1), math.cos(-0.4)
    g1 = (0.6 + 1.0) * 9.81 * c1 + 0.3 * 9.81 * c12
    g2 = 0.3 * 9.81 * c12
    b11 = 0.05 + 0.02 + 3 * 0.04 + 2 * (0.25 + 0.0225 + 2 * 0.5 * 0.15 * c2) + 0.2
    b22 = 0.02 + 2 * 0.0225 + 0.05
    limits = configuration_limits(robot, q)
    expected = [(60 - 0.2 * 60 - g1) / b11, (20 - 0.2 * 20 - g2) / b22]
    np.testing.assert_allclose(limits.acceleration, expected, rtol=1e-12)
    np.testing.assert_allclose(limits.jerk, np.array(expected) / 0.1, rtol=1e-12)
    np.testing.assert_allclose(limits.margin, [12.0, 4.0], rtol=1e-15)


def test_paper_segment_limits_take_the_smaller_end():
    robot = LOADED["planar2"]
    wp = np.array([[0.0, 0.0], [1.2, -0.5], [1.2, -0.5], [-0.3, 1.0]])
    limits = segment_limits(robot, wp, accel="paper")
    at = np.array([configuration_limits(robot, q).acceleration for q in wp])
    np.testing.assert_array_equal(limits.acceleration, np.minimum(at[:-1], at[1:]))
    np.testing.assert_array_equal(limits.jerk, limits.acceleration / 0.1)
    np.testing.assert_array_equal(limits.velocity, np.tile(velocity_limits(robot), (3, 1)))


def peak_torque_use(robot, traj):
    """Per segment: max over joints and both ends of |RNEA(q_end, 0, planned peak acceleration)| / usable torque."""
    model, scratch = robot.model, robot.model.createData()
    usable = usable_torque(robot)
    zero = np.zeros(robot.n_joints)
    out = []
    for k in range(traj.n_segments):
        start, end, tj = traj.start_times[k], traj.start_times[k] + traj.durations[k], traj.profiles.t_jerk[k]
        if traj.max_joint[k] < 0:
            out.append(0.0)
            continue
        qdd = traj.evaluate(np.array([start + tj, end - tj])).qdd  # the peak acceleration, then the peak deceleration
        q0, q1 = traj.waypoints[k], traj.waypoints[k + 1]
        use = [np.abs(pin.rnea(model, scratch, q, zero, a)) / usable for q, a in ((q0, qdd[0]), (q1, qdd[1]))]
        out.append(float(np.max(use)))
    return np.array(out)


@pytest.mark.parametrize("name", ROBOT_NAMES)
@given(data=st.data())
def test_coupled_limits_keep_rest_torques_within_rated_minus_margin(name, data):
    robot = LOADED[name]
    wp = data.draw(configurations(name, 2, 5))
    try:
        traj = plan_robot(robot, wp, accel="coupled")
    except PtpError as exc:  # a configuration where some joint cannot even hold itself
        assert "cannot hold itself against gravity" in str(exc)
        return
    use = peak_torque_use(robot, traj)
    assert (use <= 1 + 1e-9).all()
    # the coupled limit is the largest: a segment that holds its peak acceleration uses some joint's full torque
    full = traj.profiles.reaches_acceleration & (traj.max_joint >= 0)
    np.testing.assert_allclose(use[full], 1.0, rtol=1e-9)


def test_coupled_limits_plan_exactly_the_path_acceleration():
    robot = LOADED["ur5e"]
    wp = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.3, -1.2, 0.8, 0.0, 0.5, 2.0], [0.3, -1.2, 0.8, 0.0, 0.5, 2.0]])
    limits = segment_limits(robot, wp, accel="coupled")
    a = limits.acceleration[0, 0]
    np.testing.assert_array_equal(limits.acceleration[0], a)  # every joint, moving or not, gets the path's A
    np.testing.assert_array_equal(limits.jerk[0], a / 0.1)
    for method in ("proposed", "reference"):
        traj = plan_robot(robot, wp, method, accel="coupled")
        assert (traj.asf == 1.0).all() and (traj.jsf == 1.0).all()
        assert traj.planned.acceleration[0, 0] == a and traj.planned.jerk[0, 0] == a / 0.1
    # the repeated waypoint's segment moves nothing: paper limits, duration zero
    np.testing.assert_array_equal(limits.acceleration[1], segment_limits(robot, wp, accel="paper").acceleration[1])
    assert traj.durations[1] == 0.0


@given(st.floats(-2.0, 2.0), st.floats(1e-300, 1e-3))
def test_coupled_limits_survive_joints_that_barely_move(shoulder, tiny):
    robot = LOADED["planar2"]
    wp = np.array([[shoulder, 0.0], [shoulder + 0.5, tiny]])
    limits = segment_limits(robot, wp, accel="coupled")
    assert limits.acceleration[0, 0] == limits.acceleration[0, 1] > 0
    assert plan_robot(robot, wp, accel="coupled").total_time >= 0


def test_paper_mode_can_exceed_torque_where_coupled_does_not():
    # UR5e stretched out horizontally: the elbow alone may accelerate 106 rad/s^2 by eq. 17 (57.7 before it
    # reaches pi rad/s), but folding it down that fast needs more shoulder torque than the shoulder has (B_12).
    robot = LOADED["ur5e"]
    wp = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.5, 0.0, 0.0, 0.0]])
    paper, coupled = (peak_torque_use(robot, plan_robot(robot, wp, accel=a))[0] for a in ("paper", "coupled"))
    assert paper > 1.5 and coupled == pytest.approx(1.0, rel=1e-9)


def test_alone_is_the_largest_single_joint_acceleration_within_torque():
    robot = LOADED["arm7"]
    q = robot.home
    limits = configuration_limits(robot, q)
    model, scratch, zero = robot.model, robot.model.createData(), np.zeros(7)
    usable = usable_torque(robot)
    for i, a in enumerate(limits.alone):
        unit = np.eye(7)[i]
        use = max(np.max(np.abs(pin.rnea(model, scratch, q, zero, s * a * unit)) / usable) for s in (1, -1))
        assert use == pytest.approx(1.0, rel=1e-12)
    assert limits.alone[0] == pytest.approx((120 - 64.8833) / 64.8833 * G, rel=1e-4)  # lifting loads the shoulder


def test_a_joint_that_cannot_hold_itself_is_named(tmp_path):
    weak = load_robot(variant(tmp_path, "planar2", {"rated_torque = 60.0               # made up": "rated_torque = 10.0"}))
    wp = np.array([[1.5, 0.0], [0.0, 0.0]])
    for accel in ("paper", "coupled"):
        with pytest.raises(PtpError) as info:
            segment_limits(weak, wp, accel=accel)
        message = str(info.value)
        assert "joint shoulder cannot hold itself against gravity" in message
        assert "shoulder=0 rad (0.00 deg), elbow=0 rad (0.00 deg)" in message
        assert "gravity needs 18.64 N m, rated 10 minus the 20% margin leaves 8" in message


def test_tabulated_robots_keep_their_limits(paper6):
    wp = np.zeros((3, 6))
    for accel in ("paper", "coupled"):
        limits = segment_limits(paper6, wp, "A", accel)
        np.testing.assert_array_equal(limits.acceleration, np.tile(paper6.config("A").acceleration, (2, 1)))


def test_mode_and_config_errors():
    robot = LOADED["planar2"]
    with pytest.raises(PtpError, match="unknown acceleration mode 'fast'"):
        segment_limits(robot, np.zeros((2, 2)), accel="fast")
    with pytest.raises(PtpError, match="--config applies to tabulated robots"):
        segment_limits(robot, np.zeros((2, 2)), config="A")


@pytest.mark.parametrize("name", ["planar2", "arm7"])
@pytest.mark.parametrize("accel", ["paper", "coupled"])
def test_two_and_seven_joint_robots_plan_from_the_command_line(tmp_path, name, accel):
    robot = LOADED[name]
    low, high = robot.position_limits
    wp = np.random.default_rng(11).uniform(low, high, (6, robot.n_joints))
    path = tmp_path / "wp.csv"
    path.write_text(",".join(robot.joint_names) + "\n" + "\n".join(",".join(repr(float(x)) for x in row) for row in wp) + "\n")
    out = tmp_path / "out"
    args = ["plan", str(path), "-r", str(ROBOTS / name), "--accel", accel, "-o", str(out), "--json", "--no-verify"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    traj = plan_robot(robot, wp, accel=accel)
    assert summary["accel"] == accel
    assert summary["trajectories"][0]["total_time"] == traj.total_time > 0
    frame = pl.read_parquet(out / "segments.parquet").sort("segment", "joint_index")
    limits = segment_limits(robot, wp, accel=accel)
    np.testing.assert_array_equal(frame["a_limit"].to_numpy().reshape(5, -1), limits.acceleration)
    np.testing.assert_array_equal(frame["j_limit"].to_numpy().reshape(5, -1), limits.jerk)
    np.testing.assert_array_equal(frame["v_limit"].to_numpy().reshape(5, -1), limits.velocity)


def test_limits_command_matches_the_library():
    result = runner.invoke(app, ["limits", "ur5e", "--json", "--at", "0,-90,0,-90,0,0", "--at", "10,20,30,40,50,60", "--degrees"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    robot = LOADED["ur5e"]
    assert data["kind"] == "dynamic" and [c["name"] for c in data["configurations"]] == ["--at 1", "--at 2"]
    second = data["configurations"][1]
    q = np.radians([10, 20, 30, 40, 50, 60])
    np.testing.assert_allclose(second["q"], q, rtol=1e-15)
    expected = configuration_limits(robot, q)
    for i, joint in enumerate(second["joints"]):
        assert joint["name"] == robot.joint_names[i]
        assert joint["inertia"] == expected.inertia[i] and joint["gravity_torque"] == expected.gravity[i]
        assert joint["max_acceleration"] == expected.acceleration[i] and joint["max_jerk"] == expected.jerk[i]
        assert joint["max_velocity"] == expected.velocity[i] and joint["margin_torque"] == expected.margin[i]
        assert joint["max_acceleration_alone"] == expected.alone[i]


def test_limits_command_prints_tables_for_home_and_tabulated_configs():
    result = runner.invoke(app, ["limits", "puma560"])
    assert result.exit_code == 0, result.output
    assert "home: q = (0, 1.5708, -1.5708, 0, 0, 0) rad = (0, 90, -90, 0, 0, 0) deg" in result.stdout
    rows = [line.split() for line in result.stdout.splitlines() if line.startswith("j")]
    assert [r[0] for r in rows if r[0] != "joint"] == ["j1", "j2", "j3", "j4", "j5", "j6"]
    home = configuration_limits(LOADED["puma560"], LOADED["puma560"].home)
    assert float(rows[1][6]) == pytest.approx(home.acceleration[0], abs=1e-4)
    paper = runner.invoke(app, ["limits", "paper6"])
    assert paper.exit_code == 0 and "configuration C (tabulated)" in paper.stdout and "5.6900" in paper.stdout


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["puma560", "--at", "1,2"], "2 values, expected 6 (j1, j2, j3, j4, j5, j6)"),
        (["puma560", "--at", "0,x,0,0,0,0"], "not a comma-separated list of numbers"),
        (["puma560", "--at", "0,120,0,0,0,0", "--degrees"], "joint j2 = 2.0944 is outside its position limits"),
        (["paper6", "--at", "0,0,0,0,0,0"], "--at applies to robots with a URDF"),
        (["nosuchrobot"], "no such folder, and no bundled robot of that name"),
    ],
)
def test_limits_command_errors_are_one_line(args, expected):
    run = subprocess.run([sys.executable, "-m", "ptp_tui", "limits", *args], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stdout == ""
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and expected in lines[0]


def test_limits_table_gives_prismatic_positions_in_metres():
    from ptp_tui.api import limits_summary
    from ptp_tui.report import format_limits

    text = format_limits(limits_summary(LOADED["arm7"], [np.array([0.5, 0, 0, 0, 0, 0, 0.0])]))
    assert "q = (0.5 m, 0, 0, 0, 0, 0, 0) rad = (0.5 m, 0, 0, 0, 0, 0, 0) deg" in text
    assert "prismatic (lift): q in m" in text
