"""The terminal UI: the session without a UI, the app through Textual's Pilot, and `ptp tui` in a pseudo-terminal."""

import asyncio
import os
import pty
import select
import sys
import time

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import ROOT, TABLE6
from helpers import settle
from ptp_tui.api import plan_robot
from ptp_tui.cli import app as cli
from ptp_tui.errors import PtpError
from ptp_tui.results import trajectory_from_segments
from ptp_tui.robot import load_robot
from ptp_tui.dataset_read import read_results
from ptp_tui.tui.plot import curves, limit_lines, quantities
from ptp_tui.tui.session import Session
from ptp_tui.waypoints import read_waypoints

runner = CliRunner()


@pytest.fixture(scope="module")
def puma():
    return load_robot("puma560")


def example() -> Session:
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C")
    return session


def on_puma(puma, methods=("proposed", "reference")) -> Session:
    session = Session()
    session.add_waypoints(TABLE6, puma, methods=methods)
    return session


# -- the session: planning, what-if, saving and reading back, without any UI ----------------


def test_example_plans_every_method_like_the_library(paper6):
    session = example()
    points = read_waypoints(TABLE6, paper6.joint_names, paper6.position_limits).positions
    assert [r.method for r in session.runs] == ["proposed", "reference", "continuous"]
    for run in session.runs:
        expected = plan_robot(paper6, points, run.method, "C")
        np.testing.assert_array_equal(run.trajectory.durations, expected.durations)
        assert run.config == "C" and run.original is None


def test_whatif_config_replans_and_changing_back_restores_the_original(paper6):
    session = example()
    opened = session.runs[0]
    changed = session.change(0, config="A")
    expected = plan_robot(paper6, opened.trajectory.waypoints, "proposed", "A")
    np.testing.assert_array_equal(changed.trajectory.durations, expected.durations)
    assert changed.original is opened and changed.trajectory.total_time != opened.trajectory.total_time
    assert session.change(0, config="C") is opened  # all settings back: the run as opened
    assert session.change(0, method="proposed") is opened  # no change at all: nothing re-planned


def test_whatif_torque_margin_and_accel_time_change_durations_on_a_dynamic_robot(puma):
    session = on_puma(puma)
    opened = session.runs[0].trajectory
    tighter = session.change(0, torque_margin=0.4).trajectory
    assert tighter.total_time > opened.total_time  # less torque for acceleration: slower
    assert session.runs[0].robot.torque_margin == 0.4
    slower_jerk = session.change(0, accel_time=0.3).trajectory
    assert slower_jerk.total_time > tighter.total_time  # jerk = a / t: a longer time, a smaller jerk
    session.reset(0)
    assert session.runs[0].trajectory is opened


@pytest.mark.parametrize(
    "changes, words",
    [
        ({"torque_margin": 1.0}, "torque margin"),
        ({"torque_margin": -0.1}, "torque margin"),
        ({"torque_margin": "lots"}, "not a number"),
        ({"accel_time": 0.0}, "acceleration time"),
        ({"accel_time": float("nan")}, "finite"),
        ({"method": "fastest"}, "unknown"),
        ({"config": "Z"}, "no configuration 'Z'"),
    ],
)
def test_bad_whatif_values_are_one_clear_error_and_change_nothing(changes, words):
    session = example()
    before = session.runs[0]
    with pytest.raises(PtpError, match=words):
        session.change(0, **changes)
    assert session.runs[0] is before


def test_saved_whatif_run_reads_back_exactly_with_its_parameters(tmp_path, puma):
    session = on_puma(puma)
    changed = session.change(0, torque_margin=0.3, accel="coupled")
    written = session.save(0, tmp_path / "whatif")
    assert {p.name for p in written.parent.iterdir()} == {"segments.parquet", "samples.parquet", "verify.parquet"}
    frame = pl.read_parquet(written)
    assert frame["torque_margin"].unique().to_list() == [0.3]
    assert frame["accel"].unique().to_list() == ["coupled"]
    back = trajectory_from_segments(frame)
    np.testing.assert_array_equal(back.durations, changed.trajectory.durations)
    reopened = Session()
    run = reopened.add_results(tmp_path / "whatif")[0]
    assert run.robot.name == "puma560" and run.robot.torque_margin == 0.3 and run.accel == "coupled"
    # the same parameters plan the same trajectory again
    again = reopened.change(0, method="reference")
    assert again.trajectory.total_time == pytest.approx(session.comparison(0)[1].trajectory.total_time, rel=1e-15)


def test_save_into_a_file_is_an_error(tmp_path):
    target = tmp_path / "taken"
    target.write_text("not a folder")
    with pytest.raises(PtpError, match="not a folder"):
        example().save(0, target)
    assert target.read_text() == "not a folder"


def test_comparison_plans_the_other_methods_with_the_runs_settings(paper6):
    session = example()
    session.change(0, config="B")
    proposed, reference, continuous = session.comparison(0)
    assert proposed is session.runs[0]
    for run in (reference, continuous):
        expected = plan_robot(paper6, proposed.trajectory.waypoints, run.method, "B")
        np.testing.assert_array_equal(run.trajectory.durations, expected.durations)
    assert reference.trajectory.total_time > proposed.trajectory.total_time > continuous.trajectory.total_time


def test_continuous_run_keeps_its_zone_through_whatif(paper6):
    from ptp_tui.continuous import Zone

    session = Session()
    zone = Zone(radians=(0.05,))
    session.add_waypoints(TABLE6, paper6, "C", ("continuous",), blend="zone", tolerance="0.05")
    run = session.change(0, config="B")
    assert run.blend == "zone" and run.zone == zone and run.tolerance == "0.05" and run.trajectory.blend == "zone"
    expected = plan_robot(paper6, run.trajectory.waypoints, "continuous", "B", blend="zone", zone=zone)
    np.testing.assert_array_equal(run.trajectory.durations, expected.durations)
    assert np.abs(run.trajectory.deviation).max() <= 0.05 + 1e-12


def test_results_folder_with_nested_files_and_a_broken_one(tmp_path):
    for name, methods in (("a", ["proposed"]), ("deep/b", ["proposed", "reference"])):
        args = ["plan", str(TABLE6), "-r", "paper6", "--rate", "0", "--no-verify", "--out", str(tmp_path / name)]
        result = runner.invoke(cli, args + [x for m in methods for x in ("-m", m)])
        assert result.exit_code == 0, result.output
    (tmp_path / "segments-broken.parquet").write_bytes(b"not parquet")
    session = Session()
    runs = session.add_results(tmp_path)
    assert [r.method for r in runs] == ["proposed", "proposed", "reference"]
    assert len(session.notes) == 1 and "segments-broken.parquet" in session.notes[0]
    assert all(r.robot is not None and r.robot.name == "paper6" and r.config == "C" for r in runs)


def test_results_without_run_parameters_open_but_refuse_whatif(tmp_path):
    result = runner.invoke(cli, ["plan", str(TABLE6), "-r", "paper6", "--rate", "0", "--no-verify", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    path = tmp_path / "segments.parquet"
    pl.read_parquet(path).drop("robot", "robot_folder").write_parquet(path)
    session = Session()
    run = session.add_results(tmp_path)[0]
    assert run.robot is None and "do not name their robot" in run.note
    with pytest.raises(PtpError, match="what-if needs the robot"):
        session.change(0, config="A")


def test_no_results_under_a_folder_is_an_error(tmp_path):
    with pytest.raises(PtpError, match="no segments"):
        read_results(tmp_path)


def test_a_run_too_long_to_verify_says_so_instead_of_failing(paper6):
    from ptp_tui.tui.tables import verdict

    session = Session()
    (run,) = session.add_waypoints(ROOT / "tests" / "data" / "bad" / "very_long_motion.csv", paper6, methods=("proposed",))
    assert run.verification is None
    assert "--no-verify" in run.verification_error
    assert verdict(run)[0][0].startswith("not verified: ")


def test_plot_curves_and_limit_lines(puma):
    session = on_puma(puma)
    run = session.runs[0]
    traj = run.trajectory
    t, qd = curves(run, "velocity")
    assert t[0] == 0.0 and t[-1] == traj.waypoint_times[-1] and np.all(np.diff(t) > 0)
    np.testing.assert_array_equal(qd, traj.evaluate(t).qd)
    (lt, upper), (_, lower) = limit_lines(run, "velocity", 1)
    mid = (traj.waypoint_times[:-1] + traj.waypoint_times[1:]) / 2
    np.testing.assert_array_equal(np.interp(mid, lt, upper), traj.limits.velocity[:, 1])
    np.testing.assert_array_equal(lower, -upper)
    low, high = puma.position_limits
    assert [v[0] for _, v in limit_lines(run, "position", 2)] == [low[2], high[2]]
    assert [v[0] for _, v in limit_lines(run, "torque", 0)] == [puma.joints[0].rated_torque, -puma.joints[0].rated_torque]
    assert "torque" in quantities(run) and "torque" not in quantities(example().runs[0])


# -- the app through Pilot --------------------------------------------------------------------


def drive(session: Session, steps, size=(80, 24)):
    """Run the app headless at `size` and await `steps(app, pilot)`."""
    from ptp_tui.tui.app import PtpApp

    async def main():
        app = PtpApp(session)
        app.animation_level = "none"  # no sliding tab underline to wait for
        async with app.run_test(size=size) as pilot:
            await pilot.pause()
            await steps(app, pilot)

    asyncio.run(main())


def cell(app, table_id: str, row: int, column: int) -> str:
    return str(app.query_one(f"#{table_id}").get_row_at(row)[column])


def test_app_opens_the_example_and_moves_through_runs_and_segments():
    session = example()

    async def steps(app, pilot):
        assert app.query_one("#runs").row_count == 3
        assert app.query_one("#segments").row_count == 8
        assert cell(app, "runs", 1, 4) == f"{session.runs[1].trajectory.total_time:.4f}"
        await pilot.press("down")  # runs table: the reference run
        assert app.current == 1 and app.run_now.method == "reference"
        assert cell(app, "segments", 0, 2) == f"{session.runs[1].trajectory.durations[0]:.4f}"
        await pilot.press("right_square_bracket", "right_square_bracket", "2")  # the Joints view, drawn when shown
        assert app.segment == 2
        traj = app.run_now.trajectory
        assert cell(app, "joints", 0, 1) == f"{traj.displacement[2, 0] + 0.0:.4f}"
        assert "segment 3/8" in str(app.query_one("#context").render())
        await pilot.press("left_curly_bracket", "1")
        assert app.current == 0 and app.segment == 2
        await pilot.press("down", "enter")  # segments table (1 focused it): next row, open its joints
        assert app.segment == 3 and app.query_one("TabbedContent").active == "joints-view"

    drive(session, steps)


def test_app_shows_a_continuous_run_by_its_passing_states():
    session = example()

    async def steps(app, pilot):
        await pilot.press("right_curly_bracket", "right_curly_bracket")
        run = app.run_now
        assert run.method == "continuous"
        headers = [str(c.label) for c in app.query_one("#segments").columns.values()]
        assert "end |q'| rad/s" in headers and "VSF_o" not in headers
        await pilot.press("right_square_bracket", "2")
        joints = [str(c.label) for c in app.query_one("#joints").columns.values()]
        assert joints[5:8] == ["end q'", "end q''", "end dev"]
        assert cell(app, "joints", 0, 5) == f"{round(run.trajectory.passing.qd[2, 0], 3) + 0.0:.3f}"

    drive(session, steps)


def test_app_switches_plot_quantities_and_joints():
    async def steps(app, pilot):
        await pilot.press("a")
        assert app.quantity == "acceleration" and app.query_one("TabbedContent").active == "plot-view"
        await pilot.press("j")
        assert app.joint == 0
        await pilot.press("J", "J")
        assert app.joint == 5
        await pilot.press("p", "k", "t")  # no torque without a dynamic model: t does nothing
        assert app.quantity == "jerk"
        await pilot.press("v")
        assert app.quantity == "velocity"

    drive(example(), steps)


def test_app_plots_torque_for_a_dynamic_robot(puma):
    async def steps(app, pilot):
        await pilot.press("t")
        assert app.quantity == "torque"
        await pilot.press("2")
        assert "τ/rated" in [str(c.label) for c in app.query_one("#joints").columns.values()]

    drive(on_puma(puma), steps)


def test_app_whatif_margin_changes_the_duration_and_bad_input_shows_an_error(puma):
    session = on_puma(puma)
    before = session.runs[0].trajectory.total_time

    async def steps(app, pilot):
        await pilot.press("5")
        margin = app.query_one("#wi-margin")
        margin.focus()
        await pilot.press("end", *["backspace"] * 5, *"0.35", "enter")
        await settle(app, pilot)
        now = session.runs[0].trajectory.total_time
        assert session.runs[0].robot.torque_margin == 0.35 and now > before
        assert cell(app, "runs", 0, 4) == f"{now:.4f}"
        assert "was" in cell(app, "runs", 0, 6)
        await pilot.press("up")  # one step of 0.05 more margin, at once
        await settle(app, pilot)
        assert session.runs[0].robot.torque_margin == 0.4 and session.runs[0].trajectory.total_time > now
        now = session.runs[0].trajectory.total_time
        await pilot.press("end", *["backspace"] * 5, *"1.5", "enter")
        await settle(app, pilot)
        error = app.query_one("#whatif-error")
        assert error.display and "[0, 1)" in str(error.render())
        assert session.runs[0].trajectory.total_time == now  # the bad value changed nothing
        await pilot.press("escape")
        app.query_one("#runs").focus()
        await pilot.press("r")
        assert session.runs[0].trajectory.total_time == before

    drive(session, steps)


def test_app_saves_the_run_and_shows_a_bad_folder_on_screen(tmp_path):
    session = example()
    session.change(0, config="A")
    taken = tmp_path / "file"
    taken.write_text("x")

    async def steps(app, pilot):
        await pilot.press("s")
        prompt = app.screen
        prompt.query_one("#prompt-path").value = str(taken)
        await pilot.press("enter")
        assert app.screen is prompt and "not a folder" in str(prompt.query_one("#prompt-error").render())
        prompt.query_one("#prompt-path").value = str(tmp_path / "saved")
        await pilot.press("enter")
        assert app.screen is not prompt

    drive(session, steps)
    back = trajectory_from_segments(pl.read_parquet(tmp_path / "saved" / "segments.parquet"))
    np.testing.assert_array_equal(back.durations, session.runs[0].trajectory.durations)


def test_app_opens_more_results_and_shows_the_comparison(tmp_path):
    result = runner.invoke(cli, ["plan", str(TABLE6), "-r", "paper6", "-c", "A", "--rate", "0", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output

    async def steps(app, pilot):
        await pilot.press("o")
        app.screen.query_one("#prompt-path").value = str(tmp_path / "missing")
        await pilot.press("enter")
        assert "no such" in str(app.screen.query_one("#prompt-error").render())
        app.screen.query_one("#prompt-path").value = str(tmp_path)
        await pilot.press("enter")
        assert app.query_one("#runs").row_count == 4 and app.current == 3
        assert app.run_now.config == "A"
        await pilot.press("4")
        await settle(app, pilot)  # the other methods are planned in a child process
        compare = app.query_one("#compare")
        assert compare.row_count == 9
        proposed, reference, continuous = app.session.comparison(3)
        for column, run in ((4, reference), (5, continuous)):
            ratio = run.trajectory.total_time / proposed.trajectory.total_time
            assert cell(app, "compare", 8, column) == f"{ratio:.3f}"

    drive(example(), steps)


def test_app_help_screen_opens_and_closes():
    async def steps(app, pilot):
        await pilot.press("question_mark")
        assert type(app.screen).__name__ == "HelpScreen"
        await pilot.press("escape")
        assert type(app.screen).__name__ == "Screen"

    drive(example(), steps)


def test_every_view_renders_at_80x24_and_160x48_and_follows_a_resize(puma):
    views = ("browse", "joints-view", "plot-view", "compare-view", "whatif-view")

    async def steps(app, pilot):
        for size, wide in (((80, 24), False), ((160, 48), True)):
            await pilot.resize_terminal(*size)
            await pilot.pause()
            assert app.query_one("#browse-plot").display == wide  # the Browse dashboard from 140x40
            for key, view in zip("12345", views):
                await pilot.press(key)
                await pilot.pause()
                assert app.query_one("TabbedContent").active == view

    drive(on_puma(puma), steps)


# -- the command ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, code, words",
    [
        (["tui", str(TABLE6)], 2, "needs --robot"),
        (["tui", "no/such/place"], 1, "no such results folder"),
        (["tui", "-c", "Z"], 2, "no configuration 'Z'"),
        (["tui", "-m", "fastest"], 2, "unknown"),
        (["tui", str(ROOT / "jobs"), "-r", "paper6"], 2, "--robot applies to a waypoint file"),
    ],
)
def test_tui_command_reports_bad_input_before_starting(args, code, words, monkeypatch):
    monkeypatch.setattr("ptp_tui.tui.has_terminal", lambda: True)
    result = runner.invoke(cli, args)
    assert result.exit_code == code
    assert words in result.output


def test_tui_command_on_a_folder_without_results(tmp_path, monkeypatch):
    monkeypatch.setattr("ptp_tui.tui.has_terminal", lambda: True)
    result = runner.invoke(cli, ["tui", str(tmp_path)])
    assert result.exit_code == 1 and "no segments*.parquet under it" in result.output


def test_tui_starts_in_a_pseudo_terminal_and_quits_with_q():
    """`ptp tui` (the bundled example) in an 80x24 pseudo-terminal: it draws, and `q` exits with 0."""
    import fcntl
    import struct
    import termios

    pid, fd = pty.fork()
    if pid == 0:  # the child: the real command, as a user starts it
        os.environ.update(TERM="xterm-256color", COLUMNS="80", LINES="24")
        os.chdir(ROOT)
        os.execv(sys.executable, [sys.executable, "-m", "ptp_tui", "tui"])
    fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 80, 0, 0))
    screen = read_until(fd, b"Browse", timeout=30)
    assert b"Browse" in screen, screen[-500:]
    os.write(fd, b"q")
    deadline = time.monotonic() + 15
    status = None
    while time.monotonic() < deadline:
        read_until(fd, b"", timeout=0.2)
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            break
    else:
        os.kill(pid, 9)
        os.waitpid(pid, 0)
        pytest.fail("ptp tui did not quit within 15 s of q")
    os.close(fd)
    assert os.waitstatus_to_exitcode(status) == 0


def read_until(fd: int, marker: bytes, timeout: float) -> bytes:
    """Read the pseudo-terminal until `marker` appears (or `timeout` s pass, or it closes)."""
    out = b""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        ready, _, _ = select.select([fd], [], [], 0.05)
        if ready:
            try:
                out += os.read(fd, 65536)
            except OSError:
                break
            if marker and marker in out:
                break
    return out
