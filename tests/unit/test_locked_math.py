"""Hypothesis over configurations and lock positions: a robot with locked joints has the dynamics of the
whole URDF tree with those joints held (pinocchio RNEA and CRBA on the full model as the oracle), and the
inertia check accepts every rigid body's inertia and refuses the ones no body has (closed forms)."""

import math
import tomllib

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from ptp_tui.cli import app
from ptp_tui import dynamics
from ptp_tui.robot import inertia_problem, load_robot
from urdfgen import ARM7, write_arm7

ARM = len(ARM7)
LOW = np.array([-4.0 if row[3] is None else row[3] for row in ARM7])  # the continuous base over more than a turn
HIGH = np.array([4.0 if row[4] is None else row[4] for row in ARM7])


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("locked")
    urdf = write_arm7(root / "src")
    assert CliRunner().invoke(app, ["robot", "init", str(urdf), "--out", str(root / "gen7")]).exit_code == 0
    return root / "gen7"


def with_lock(folder, opening: float):
    """The robot with both fingers locked at `opening` (m)."""
    sheet = folder / "robot.toml"
    text = sheet.read_text()
    sheet.write_text(text.replace("position = 0  # m", f"position = {opening!r}  # m"))
    try:
        return load_robot(folder)
    finally:
        sheet.write_text(text)


def full_configuration(q: np.ndarray, opening: float) -> np.ndarray:
    """q of the whole tree: the continuous base as (cos, sin), then the arm, then both fingers."""
    return np.concatenate([[math.cos(q[0]), math.sin(q[0])], q[1:], [opening, opening]])


fractions = st.lists(st.floats(0.0, 1.0), min_size=ARM, max_size=ARM)


@settings(max_examples=30, deadline=None)
@given(fractions, st.floats(0.0, 0.04))
def test_locked_fingers_give_the_full_trees_gravity_and_inertia(folder, fraction, opening):
    robot = with_lock(folder, opening)
    q = LOW + np.array(fraction) * (HIGH - LOW)
    full = pin.buildModelFromUrdf(str(folder / "gen7.urdf"))
    data = full.createData()
    x = full_configuration(q, opening)
    g = pin.computeGeneralizedGravity(full, data, x)[:ARM]
    b = pin.crba(full, data, x)
    b = np.triu(b) + np.triu(b, 1).T
    np.testing.assert_allclose(dynamics.gravity(robot, q), g, rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(dynamics.inertia(robot, q), b[:ARM, :ARM], rtol=1e-11, atol=1e-12)


def test_the_sheet_locks_what_init_suggested(folder):
    sheet = tomllib.loads((folder / "robot.toml").read_text())
    assert [j["name"] for j in sheet["locked"]] == ["finger_joint1", "finger_joint2"]


point = st.tuples(st.floats(1e-3, 10.0), *(st.floats(-1.0, 1.0) for _ in range(3)))


@given(st.lists(point, min_size=1, max_size=5))
def test_every_rigid_bodys_inertia_is_accepted(points):
    """Point masses m at r: I = sum m (|r|^2 E - r r^T), a rigid body's inertia about the origin."""
    tensor = sum(m * (np.dot(r, r) * np.eye(3) - np.outer(r, r)) for m, *r in points for r in [np.array(r)])
    six = np.array([tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]])
    assert inertia_problem(six) is None


@given(st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6), st.integers(0, 2), st.floats(1e-6, 1.0))
def test_a_negative_moment_about_an_axis_is_refused(values, axis, negative):
    """e^T I e < 0 for the axis e whose moment is negative: no body has that."""
    six = np.array(values)
    six[axis] = -negative
    assert "not positive semi-definite" in inertia_problem(six)


def test_a_non_finite_component_is_refused():
    assert "not a finite number" in inertia_problem(np.array([1.0, 1.0, 1.0, math.nan, 0.0, 0.0]))
