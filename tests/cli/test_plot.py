"""`ptp plot`: a non-empty PNG and SVG of the right size, axes labelled, six joints in six colours, the legend
beside the curves, limits and waypoints drawn; what cannot be plotted is one line."""

import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from conftest import TABLE6
from ptp_tui.cli import app
from ptp_tui.export.plot import COLOURS, figure
from ptp_tui.export.written import read_written
from test_export import UR5E, plan_folder

runner = CliRunner()
SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def paper6_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("paper6")
    plan_folder(folder, "paper6", TABLE6)
    return folder


def svg_texts(path):
    return [t.text for t in ET.parse(path).iter(f"{SVG}text")]


def test_velocity_plot_png_and_svg(paper6_folder, tmp_path):
    result = runner.invoke(app, ["plot", str(paper6_folder), "--method", "proposed", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    png, svg = tmp_path / "table6.proposed.velocity.png", tmp_path / "table6.proposed.velocity.svg"
    assert result.output.splitlines() == [f"wrote {png}", f"wrote {svg}"]
    with Image.open(png) as image:
        assert image.format == "PNG" and image.size == (1500, 750)
        pixels = np.asarray(image.convert("RGB")).reshape(-1, 3)
    assert len(np.unique(pixels, axis=0)) > 50  # drawn, not blank
    root = ET.parse(svg).getroot()
    assert (root.get("width"), root.get("height")) == ("720pt", "360pt")
    texts = svg_texts(svg)
    assert {"time (s)", "velocity (rad/s)", *(f"J{i}" for i in range(1, 7))} <= set(texts)
    assert {"start", *(f"WP{k}" for k in range(1, 9))} <= set(texts)  # waypoints marked
    text = svg.read_text()
    assert all(f"stroke: {c.lower()}" in text for c in COLOURS[:6])


def test_six_colours_are_distinct_and_the_legend_is_off_the_curves(paper6_folder):
    item = next(w for w in read_written(paper6_folder) if w.method == "proposed")
    fig = figure(item, "velocity", list(range(6)), degrees=False)
    fig.canvas.draw()
    ax = fig.axes[0]
    curves = [line for line in ax.get_lines() if line.get_label() in item.trajectory.joint_names]
    assert len({line.get_color() for line in curves}) == 6
    renderer = fig.canvas.get_renderer()
    assert ax.get_legend().get_window_extent(renderer).x0 >= ax.get_window_extent(renderer).x1
    limit_lines = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
    assert len(limit_lines) == 12  # upper and lower, per joint
    top = limit_lines[0].get_ydata()
    assert np.allclose(top[:-1], item.trajectory.limits.velocity[:, 0])  # each segment's own limit


def test_torque_plot_of_a_robot_with_a_model_and_selected_joints(tmp_path):
    plan_folder(tmp_path / "ur", "ur5e", UR5E, {"proposed": ("proposed", "through", None)})
    args = ["plot", str(tmp_path / "ur"), "-q", "torque", "-j", "elbow_joint", "-j", "wrist_1_joint", "--degrees"]
    assert runner.invoke(app, args).exit_code == 0
    texts = svg_texts(tmp_path / "ur" / "plots" / "ur5e_001.proposed.torque.svg")
    assert {"elbow_joint", "wrist_1_joint", "joint torque (N m), rated dashed"} <= set(texts)
    assert "shoulder_pan_joint" not in texts


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("-q", "torque"), "--quantity torque: robot paper6 has no dynamic model"),
        (("-q", "snap"), "--quantity 'snap' is unknown"),
        (("-j", "J9"), "--joint J9: "),
        (("-m", "fastest"), "no trajectory matches --input/--method"),
    ],
)
def test_what_cannot_be_plotted_is_one_line(paper6_folder, tmp_path, args, message):
    result = runner.invoke(app, ["plot", str(paper6_folder), *args, "--out", str(tmp_path / "p")])
    assert result.exit_code == 2 and message in result.output and len(result.output.splitlines()) == 1
    assert not (tmp_path / "p").exists()


def test_plot_as_a_subprocess_keeps_stderr_clean_and_files_it_did_not_write(paper6_folder, tmp_path):
    command = [sys.executable, "-m", "ptp_tui", "plot", str(paper6_folder), "-q", "jerk", "-i", "table6",
               "-o", str(tmp_path)]
    run = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and run.stderr == "" and len(run.stdout.splitlines()) == 6
    before = (tmp_path / "table6.reference.jerk.svg").read_bytes()
    again = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert again.returncode == 1 and "exists; pass --force" in again.stderr and again.stderr.count("\n") == 1
    assert (tmp_path / "table6.reference.jerk.svg").read_bytes() == before


def test_a_joint_keeps_its_colour_when_others_are_left_out(paper6_folder):
    item = next(w for w in read_written(paper6_folder) if w.method == "proposed")
    lines = figure(item, "position", [2, 4], degrees=True).axes[0].get_lines()
    assert [line.get_color() for line in lines if line.get_label() in ("J3", "J5")] == [COLOURS[2], COLOURS[4]]
