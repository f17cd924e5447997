"""`ptp tui` on a folder `ptp plan --torque-fastest --out` wrote: the run's mode in the runs table and the What-if
form, each half's acceleration bound in the Joints view, verification against the bounds it was planned under;
What-if switches between the modes, and a saved run keeps its mode and its uneven profile."""

import asyncio

import numpy as np
import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import TABLE6
from helpers import settle
from ptp_tui.cli import app as cli
from ptp_tui.errors import PtpError
from ptp_tui.tui.session import Session, plan_options
from ptp_tui.tui.whatif import FASTEST

runner = CliRunner()


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("fastest")
    result = runner.invoke(cli, ["plan", str(TABLE6), "-r", "puma560", "--torque-fastest", "--rate", "0", "-o", str(out)])
    assert result.exit_code == 0, result.output
    return out


def test_a_written_run_opens_in_its_mode_verified_against_its_bounds(folder, tmp_path):
    session = Session()
    (run,) = session.add_results(folder)
    assert run.torque_fastest and not run.torque_safe and run.parameters().torque_fastest
    assert run.verification.ok and "braking_acceleration" in run.verification.quantities
    session.save(0, tmp_path, rate=0)
    again = pl.read_parquet(tmp_path / "segments.parquet")
    assert again.equals(pl.read_parquet(folder / "segments.parquet"))  # the mode and the uneven profile, to the bit


def test_whatif_leaves_the_mode_and_comes_back_to_it(folder):
    session = Session()
    (run,) = session.add_results(folder)
    plain = session.change(0, torque_fastest=False)
    assert not plain.torque_fastest and plain.trajectory.braking is None and plain.original is run
    safe = session.change(0, torque_safe=True)
    assert safe.torque_safe and safe.total_time > run.total_time  # torque-safe keeps the margin
    back = session.change(0, torque_safe=False, torque_fastest=True)
    assert back is run
    with pytest.raises(PtpError, match="what-if: torque_safe and torque_fastest exclude each other"):
        plan_options("proposed", None, "paper", "through", None, True, True)


def test_the_app_shows_the_mode_the_braking_bounds_and_the_form(folder):
    from ptp_tui.tui.app import PtpApp

    session = Session()
    (run,) = session.add_results(folder)
    seen = {}

    async def main():
        app = PtpApp(session)
        app.animation_level = "none"
        async with app.run_test(size=(160, 48)) as pilot:
            await settle(app, pilot)
            seen["method"] = str(app.query_one("#runs").get_row_at(0)[2])
            await pilot.press("2")
            await settle(app, pilot)
            joints = app.query_one("#joints")
            seen["columns"] = [str(c.label) for c in joints.columns.values()]
            seen["row"] = [str(c) for c in joints.get_row_at(0)]
            await pilot.press("5")
            await settle(app, pilot)
            seen["form"] = app.query_one("#wi-safe").value

    asyncio.run(main())
    assert seen["method"] == "proposed fastest" and seen["form"] == FASTEST
    at = seen["columns"].index("brake a")
    assert seen["columns"][at - 1] == "a lim"
    braking = run.trajectory.braking.acceleration[0, 0]
    assert float(seen["row"][at]) == pytest.approx(braking, rel=1e-3)
    assert not np.array_equal(run.trajectory.limits.acceleration, run.trajectory.braking.acceleration)


def test_the_plot_bounds_hold_both_halves(folder):
    from ptp_tui.tui.plot import curves, limit_lines

    session = Session()
    (run,) = session.add_results(folder)
    traj = run.trajectory
    for joint in range(len(traj.joint_names)):
        t, qdd = curves(run, "acceleration")
        (lt, upper), _ = limit_lines(run, "acceleration", joint)
        bound = np.interp(t, lt, upper)  # the dashed bound under every sample, inside each segment
        inside = ~np.isin(t, traj.waypoint_times)
        assert np.all(np.abs(qdd[inside, joint]) <= bound[inside] * (1 + 1e-9))
    assert np.any(upper > np.repeat(traj.limits.acceleration[:, joint], 2))  # the braking half's bound is drawn
