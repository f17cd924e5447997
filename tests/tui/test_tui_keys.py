"""What users expect of the TUI (issues 13, 17, 18): no terminal, no start; number fields within range; keys that
work from any field or say why they do nothing; the open dialog's degrees and completion; 80x24 keeps the
failing segment and the torque column; plot colours, legend and zoom; a long runs table in pages."""

import asyncio
import html
import re
import subprocess
import sys
import time

import numpy as np
import pytest
from typer.testing import CliRunner

from conftest import ROOT, TABLE6
from helpers import settle
from ptp_tui.cli import app as cli
from ptp_tui.tui.plot import COLORS, clip, curves, legend, segment_window
from ptp_tui.tui.screens import complete_path
from ptp_tui.tui.session import Session
from ptp_tui.waypoints import read_waypoints

runner = CliRunner()
UR5E_FILE = ROOT / "jobs" / "generated" / "ur5e_001.csv"  # with --accel paper it exceeds rated torque in segment 5


def drive(session: Session, steps, size=(80, 24)) -> None:
    from ptp_tui.tui.app import PtpApp

    async def main():
        app = PtpApp(session)
        app.animation_level = "none"
        async with app.run_test(size=size) as pilot:
            await settle(app, pilot)
            await steps(app, pilot)

    asyncio.run(main())


def screen_text(app) -> str:
    """The screen as plain text (from its SVG screenshot)."""
    svg = app.export_screenshot()
    return html.unescape(re.sub(r"<[^>]+>", "", svg)).replace("\xa0", " ")


def notes(app) -> list[str]:
    return [n.message for n in app._notifications]


def ur5e_session(accel="coupled", methods=("proposed",)) -> Session:
    session = Session()
    session.add_waypoints(UR5E_FILE, "ur5e", methods=methods, accel=accel)
    return session


# -- no terminal --------------------------------------------------------------------------------------


def test_tui_without_a_terminal_refuses_at_once_with_one_line():
    start = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "ptp_tui", "tui"], stdin=subprocess.DEVNULL, capture_output=True,
                          text=True, cwd=ROOT, timeout=60)
    assert done.returncode == 2 and done.stdout == ""
    assert done.stderr.count("\n") == 1 and "needs a terminal" in done.stderr
    assert time.monotonic() - start < 20  # nothing planned or loaded first
    result = runner.invoke(cli, ["tui", str(UR5E_FILE), "-r", "ur5e"])
    assert result.exit_code == 2 and "needs a terminal" in result.output


# -- the what-if form: ranges, keys from inside fields ----------------------------------------------


def test_number_fields_stop_at_their_valid_range():
    session = ur5e_session()
    opened = session.runs[0]

    async def steps(app, pilot):
        await pilot.press("5")
        margin, time_field = app.query_one("#wi-margin"), app.query_one("#wi-time")
        margin.value = "0.05"
        margin.focus()
        await pilot.press("down", "down", "down")
        await settle(app, pilot)
        assert margin.value == "0" and session.runs[0].robot.torque_margin == 0.0
        margin.value = "0.8"
        await pilot.press("up", "up", "up", "up", "up")
        assert margin.value == "0.95"  # and no further (0.95 leaves too little torque for the UR5e: an error)
        await settle(app, pilot)
        time_field.value = "0.02"
        time_field.focus()
        await pilot.press("down", "down", "down")
        await settle(app, pilot)
        assert time_field.value == "0.01" and session.runs[0].robot.accel_time == 0.01
        await pilot.press("r")  # from inside the field: every change undone
        await settle(app, pilot)
        assert session.runs[0] is opened

    drive(session, steps)


def test_whatif_offers_torque_safe_blend_and_tolerance():
    session = ur5e_session(accel="paper")  # beyond rated torque in segment 5

    async def steps(app, pilot):
        await pilot.press("5")
        assert "FAILS torque" in str(app.query_one("#context").render())
        app.query_one("#wi-safe").value = True
        await settle(app, pilot)
        safe = session.runs[0]
        assert safe.torque_safe and safe.original is not None and safe.total_time > safe.original.total_time
        assert "verified" in str(app.query_one("#context").render())
        app.query_one("#wi-method").value = "continuous"
        await settle(app, pilot)
        assert session.runs[0].method == "continuous" and not app.query_one("#wi-blend").disabled
        app.query_one("#wi-blend").value = "zone"
        await settle(app, pilot)
        assert "needs a tolerance" in str(app.query_one("#whatif-error").render())  # nothing re-planned yet
        assert session.runs[0].blend == "through"
        field = app.query_one("#wi-tolerance")
        assert app.focused is field and not field.disabled
        await pilot.press(*"0.05", "enter")
        await settle(app, pilot)
        assert session.runs[0].tolerance == "0.05"
        await pilot.press("end", "backspace", "backspace", "backspace", "backspace", *"10%", "enter")
        await settle(app, pilot)
        run = session.runs[0]
        assert (run.method, run.blend, run.tolerance) == ("continuous", "zone", "10%")
        assert np.abs(run.trajectory.deviation).max() > 0

    drive(session, steps)


def test_keys_that_do_nothing_here_say_why():
    session = Session()
    session.add_waypoints(TABLE6, "paper6", methods=("proposed",))

    async def steps(app, pilot):
        await pilot.press("t")
        assert app.quantity == "velocity"
        assert any("paper6 has no dynamic model" in n for n in notes(app))
        await pilot.press("r")
        assert any("nothing to reset" in n for n in notes(app))
        await pilot.press("right_curly_bracket")
        assert any("one trajectory" in n for n in notes(app))

    drive(session, steps)


# -- the open dialog ------------------------------------------------------------------------------------


def test_path_completion(tmp_path):
    (tmp_path / "waypoints_deg.csv").write_text("x")
    (tmp_path / "results").mkdir()
    (tmp_path / ".hidden").write_text("x")
    assert complete_path(f"{tmp_path}/way") == f"{tmp_path}/waypoints_deg.csv"
    assert complete_path(f"{tmp_path}/res") == f"{tmp_path}/results/"
    assert complete_path(f"{tmp_path}/") == f"{tmp_path}/results/"  # sorted, hidden ones left out
    assert complete_path(f"{tmp_path}/nothing") is None
    assert complete_path(f"{tmp_path}/no/such/folder/x") is None
    assert complete_path(f"{tmp_path}/waypoints_deg.csv") is None  # complete already


def test_open_dialog_completes_the_path_and_reads_degrees(tmp_path, paper6):
    radians = read_waypoints(TABLE6, paper6.joint_names, paper6.position_limits).positions
    degrees = tmp_path / "table6_degrees.csv"
    lines = [",".join(paper6.joint_names), *(",".join(f"{x:.15g}" for x in row) for row in np.degrees(radians))]
    degrees.write_text("\n".join(lines) + "\n")
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", methods=("proposed",))

    async def steps(app, pilot):
        await pilot.press("o")
        field = app.screen.query_one("#prompt-path")
        field.value = f"{tmp_path}/table6_d"
        field.cursor_position = len(field.value)
        await pilot.pause(0.2)  # the suggestion is looked up in a worker
        await pilot.press("tab")
        assert field.value == str(degrees)
        app.screen.query_one("#prompt-degrees").value = True
        field.focus()
        await pilot.press("enter")
        await settle(app, pilot)
        added = [r for r in session.runs if r.source == str(degrees)]
        assert [r.method for r in added] == ["proposed", "reference", "continuous"]  # the slow ones in a worker
        np.testing.assert_allclose(added[0].trajectory.waypoints, radians, rtol=0, atol=1e-12)

    drive(session, steps)


# -- 80x24 keeps what matters -----------------------------------------------------------------------------


@pytest.mark.parametrize("size", [(80, 24), (160, 48)], ids=["80x24", "160x48"])
def test_header_and_joints_keep_the_failing_segment_and_the_torque_column(size):
    session = ur5e_session(accel="paper")

    async def steps(app, pilot):
        text = screen_text(app)
        assert "FAILS torque shoulder_lift_joint" in text and "in segment 5" in text
        await pilot.press("2")
        text = screen_text(app)
        assert "τ/rated" in text and "shoulder_lift_joint" in text
        rated = next(line for line in text.splitlines() if "τ/rated" in line)
        assert rated.index("τ/rated") < size[0]

    drive(session, steps, size)


# -- plots ------------------------------------------------------------------------------------------------


def test_six_joints_get_six_distinct_colours_and_a_legend_above_the_curves(paper6):
    assert len(set(COLORS)) == 6
    names = paper6.joint_names
    text = legend(names, [0, 1, 2, 3, 4, 5])
    assert text.plain.split() == [part for n in names for part in ("━━", n)]
    assert len({str(span.style) for span in text.spans}) == 6
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", methods=("proposed",))

    async def steps(app, pilot):
        await pilot.press("3")
        plot = app.query_one("#plot")
        key = plot.query_one(".legend")
        canvas = plot.query_one("Curves")
        assert key.region.bottom <= canvas.region.y  # above the canvas, never over a curve
        assert "J1" in str(key.render()) and "J6" in str(key.render())

    drive(session, steps)


def test_zoom_to_the_selected_segment(paper6):
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", methods=("proposed",))
    run = session.runs[0]
    traj = run.trajectory
    start, end = segment_window(run, 2)
    assert (start, end) == (traj.waypoint_times[2], traj.waypoint_times[3])
    t, qd = curves(run, "velocity", window=(start, end))
    assert t[0] == start and t[-1] == end and np.all(np.diff(t) > 0)
    np.testing.assert_array_equal(qd, traj.evaluate(t).qd)
    steps = np.repeat(traj.waypoint_times, 2)[1:-1], np.repeat(traj.limits.velocity[:, 0], 2)
    lt, lv = clip(*steps, start, end)  # a step line clipped to segment 3 holds segment 3's limit only
    assert lt.tolist() == [start, end] and lv.tolist() == [traj.limits.velocity[2, 0]] * 2

    async def steps(app, pilot):
        await pilot.press("right_square_bracket", "right_square_bracket", "z")
        assert app.zoom and app.query_one(TabbedContent).active == "plot-view"
        assert "(zoom)" in screen_text(app)
        await pilot.press("z")
        assert not app.zoom

    from textual.widgets import TabbedContent

    drive(session, steps)


# -- a long runs table ---------------------------------------------------------------------------------------


def test_runs_table_pages_and_turns_at_its_edges(monkeypatch):
    from ptp_tui.tui.browse import RunsTable

    monkeypatch.setattr(RunsTable, "PAGE", 2)
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C")  # three runs: pages of two

    async def steps(app, pilot):
        table = app.query_one("#runs")
        assert table.row_count == 2
        await pilot.press("down")
        assert app.current == 1
        await pilot.press("down")  # past the page's last row: the next page
        assert app.current == 2 and table.first == 2 and table.row_count == 1
        assert str(table.get_row_at(0)[0]) == "3"
        await pilot.press("up")
        assert app.current == 1 and table.first == 0 and table.cursor_row == 1

    drive(session, steps)
