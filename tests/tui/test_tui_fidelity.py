"""The TUI opens exactly the run asked for (issue 12): every method and acceleration mode, from waypoints and
from folders written by `ptp plan --out` and `ptp batch`, shows its own settings and is never re-planned
until the user changes one."""

import asyncio

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import ROOT
from helpers import settle
from ptp_tui.api import plan_robot
from ptp_tui.cli import app as cli
from ptp_tui.results import trajectory_from_segments
from ptp_tui.robot import load_robot
from ptp_tui.tui.session import Session
from ptp_tui.continuous import parse_zone

runner = CliRunner()
UR5E_FILE = ROOT / "jobs" / "generated" / "ur5e_001.csv"
# (method, blend, tolerance): every way the CLI plans
METHODS = [("proposed", "through", None), ("reference", "through", None), ("continuous", "through", None),
           ("continuous", "zone", "0.05")]
ACCELS = ["paper", "coupled"]


@pytest.fixture(scope="module")
def ur5e():
    return load_robot("ur5e")


def opened(session: Session, check) -> None:
    """Run the app on `session` at 80x24, let it settle with no key pressed, then `check(app)`."""
    from ptp_tui.tui.app import PtpApp

    async def main():
        app = PtpApp(session)
        app.animation_level = "none"
        async with app.run_test(size=(80, 24)) as pilot:
            await settle(app, pilot)
            await pilot.press("5")
            await settle(app, pilot)
            check(app)

    asyncio.run(main())


def assert_form_shows(app, run) -> None:
    """The What-if form holds the run's own method, accel mode, margin, accel time, blend, tolerance, torque-safe."""
    form = {wid: app.query_one(f"#wi-{wid}").value for wid in ("method", "accel", "margin", "time", "blend", "tolerance", "safe")}
    assert form == {
        "method": run.method, "accel": run.accel, "margin": f"{run.robot.torque_margin:g}",
        "time": f"{run.robot.accel_time:g}", "blend": run.blend, "tolerance": run.tolerance or "",
        "safe": run.torque_safe,
    }
    context = str(app.query_one("#context").render())
    assert context.startswith(f"{run.method} · {run.total_time:.4f} s · ") and "what-if" not in context


@pytest.mark.parametrize("accel", ACCELS)
@pytest.mark.parametrize("method, blend, tolerance", METHODS, ids=lambda v: str(v))
def test_waypoints_open_as_planned(ur5e, method, blend, tolerance, accel):
    session = Session()
    session.add_waypoints(UR5E_FILE, ur5e, methods=(method,), accel=accel, blend=blend, tolerance=tolerance)
    (run,) = session.runs
    zone = parse_zone(tolerance) if tolerance else None
    points = run.trajectory.waypoints
    expected = plan_robot(ur5e, points, method, None, accel, *((blend, zone) if method == "continuous" else ()))
    np.testing.assert_array_equal(run.trajectory.durations, expected.durations)

    def check(app):
        assert session.runs == [run] and session.runs[0] is run and run.original is None
        assert run.is_checked  # verified in a worker, the run itself untouched
        assert_form_shows(app, run)

    opened(session, check)


@pytest.mark.parametrize("accel", ACCELS)
@pytest.mark.parametrize("method, blend, tolerance", METHODS, ids=lambda v: str(v))
def test_plan_out_folder_opens_unchanged(tmp_path, method, blend, tolerance, accel):
    args = ["plan", str(UR5E_FILE), "-r", "ur5e", "-m", method, "--accel", accel, "--rate", "0", "--out", str(tmp_path)]
    args += ["--blend", blend] + (["--tolerance", tolerance] if tolerance else [])
    result = runner.invoke(cli, args)
    assert result.exit_code in (0, 1), result.output  # 1: verification failed, the results are written all the same
    written = trajectory_from_segments(pl.read_parquet(tmp_path / "segments.parquet"))
    session = Session()
    (run,) = session.add_results(tmp_path)

    def check(app):
        assert session.runs[0] is run and run.original is None
        np.testing.assert_array_equal(run.trajectory.durations, written.durations)
        assert (run.method, run.accel, run.blend) == (method, accel, blend)
        assert_form_shows(app, run)

    opened(session, check)


def test_batch_folder_opens_every_run_as_written(tmp_path):
    """A coupled, verified batch of both methods: nothing re-planned, each trajectory read when first shown."""
    out = tmp_path / "out"
    inputs = [str(ROOT / "jobs" / "generated" / f"ur5e_00{i}.csv") for i in (1, 2)]
    args = ["batch", *inputs, "-r", "ur5e", "-m", "proposed", "-m", "reference", "--accel", "coupled", "--rate", "0"]
    result = runner.invoke(cli, [*args, "--out", str(out)])
    assert result.exit_code in (0, 1), result.output
    session = Session()
    runs = session.add_results(out)
    assert sorted(r.method for r in runs) == ["proposed", "proposed", "reference", "reference"]
    assert not any("trajectory" in r.__dict__ for r in runs)  # listed from runs.parquet, nothing read yet
    frame = pl.read_parquet(out / "runs.parquet")

    def check(app):
        for i, run in enumerate(session.runs):
            assert run is runs[i] and run.original is None and run.accel == "coupled"
        first = session.runs[0]
        assert_form_shows(app, first)
        row = frame.filter((pl.col("source") == first.source) & (pl.col("method") == first.method))
        assert first.trajectory.total_time == row["total_time"][0]
        assert "trajectory" not in session.runs[-1].__dict__  # the runs not shown stay unread

    opened(session, check)


def test_a_change_in_the_form_replans_in_a_worker_and_reset_restores(ur5e):
    session = Session()
    session.add_waypoints(UR5E_FILE, ur5e, methods=("proposed",), accel="coupled")
    opened_run = session.runs[0]
    from ptp_tui.tui.app import PtpApp

    async def main():
        app = PtpApp(session)
        app.animation_level = "none"
        async with app.run_test(size=(80, 24)) as pilot:
            await settle(app, pilot)
            await pilot.press("5")
            app.query_one("#wi-accel").value = "paper"  # the user's choice
            await settle(app, pilot)
            changed = session.runs[0]
            assert changed.accel == "paper" and changed.original is opened_run
            assert "proposed (what-if)" in str(app.query_one("#context").render())
            app.query_one("#wi-margin").focus()
            await pilot.press("r")  # resets even from inside a number field
            await settle(app, pilot)
            assert session.runs[0] is opened_run

    asyncio.run(main())


def test_a_batch_folder_missing_a_part_opens_the_rest_and_says_so(tmp_path):
    out = tmp_path / "out"
    inputs = [str(ROOT / "jobs" / "generated" / f"ur5e_00{i}.csv") for i in (1, 2)]
    result = runner.invoke(cli, ["batch", *inputs, "-r", "ur5e", "--rate", "0", "--no-verify", "--out", str(out)])
    assert result.exit_code == 0, result.output
    sorted(out.glob("segments-*.parquet"))[0].unlink()
    session = Session()
    runs = session.add_results(out)
    assert len(runs) == 1 and len(session.notes) == 1 and "segments part is missing" in session.notes[0]


def test_a_resumed_batch_opens_its_skipped_runs_too_unread(tmp_path, monkeypatch):
    """A rerun records its unchanged inputs as skipped: they are results all the same, listed from runs.parquet
    like the rest, and no part file is read to open the folder."""
    out = tmp_path / "out"
    inputs = [str(ROOT / "jobs" / "generated" / f"ur5e_00{i}.csv") for i in (1, 2, 3)]
    flags = ["-r", "ur5e", "-m", "proposed", "-m", "reference", "--rate", "0", "--no-verify", "--out", str(out)]
    assert runner.invoke(cli, ["batch", *inputs[:2], *flags]).exit_code == 0
    assert runner.invoke(cli, ["batch", *inputs, *flags]).exit_code == 0  # the first two: skipped
    assert set(pl.read_parquet(out / "runs.parquet")["status"]) == {"ok", "skipped"}

    def no_read(*args, **kwargs):
        raise AssertionError("a part file was read to open the folder")

    monkeypatch.setattr("ptp_tui.dataset_read.read_file", no_read)
    runs = Session().add_results(out)
    assert sorted((r.source.rsplit("/", 1)[-1], r.method) for r in runs) == [
        (f"ur5e_00{i}.csv", m) for i in (1, 2, 3) for m in ("proposed", "reference")]
