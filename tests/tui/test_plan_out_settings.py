"""`ptp plan --out` records --torque-safe and the zone tolerance with the run's other parameters, as a batch's
runs.parquet does, so `ptp tui` on the folder shows them in the What-if form (and a saved run keeps them)."""

import asyncio

import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import ROOT
from helpers import settle
from ptp_tui.cli import app as cli
from ptp_tui.tui.app import PtpApp

runner = CliRunner()
UR5E_FILE = ROOT / "jobs" / "generated" / "ur5e_001.csv"
PLANS = {  # the flags of a plan, and the tolerance and torque-safe setting its folder must show
    "proposed, torque-safe": (["-m", "proposed", "--torque-safe"], None, True),
    "zone 10 %, torque-safe": (["-m", "continuous", "--blend", "zone", "--tolerance", "10%", "--torque-safe"], "10%", True),
    "zone per joint": (["-m", "continuous", "--blend", "zone", "--tolerance", "0.01,0.02,0.01,0.02,0.01,0.02"],
                       "0.01,0.02,0.01,0.02,0.01,0.02", False),
}


def planned(folder, flags) -> pl.DataFrame:
    """`ptp plan UR5E_FILE -r ur5e FLAGS --out folder` (samples off), its segments read back with polars."""
    result = runner.invoke(cli, ["plan", str(UR5E_FILE), "-r", "ur5e", "--rate", "0", "--out", str(folder), *flags])
    assert result.exit_code in (0, 1), result.output  # 1: verification failed, the results are written all the same
    return pl.read_parquet(folder / "segments.parquet")


def form_in_tui(folder, monkeypatch) -> dict:
    """The What-if form's tolerance and torque-safe fields once `ptp tui folder` has opened and settled."""
    opened = []
    monkeypatch.setattr(PtpApp, "run", lambda self: opened.append(self))
    monkeypatch.setattr("ptp_tui.tui.has_terminal", lambda: True)  # the runner has none
    result = runner.invoke(cli, ["tui", str(folder)])
    assert result.exit_code == 0, result.output
    (app,) = opened
    app.animation_level = "none"
    form = {}

    async def main():
        async with app.run_test(size=(80, 24)) as pilot:
            await settle(app, pilot)
            await pilot.press("5")
            await settle(app, pilot)
            form.update(tolerance=app.query_one("#wi-tolerance").value, safe=app.query_one("#wi-safe").value)
            form["context"] = str(app.query_one("#context").render())

    asyncio.run(main())
    return form


@pytest.mark.parametrize("plan", PLANS)
def test_the_folder_records_tolerance_and_torque_safe_and_the_tui_shows_them(tmp_path, monkeypatch, plan):
    flags, tolerance, safe = PLANS[plan]
    segments = planned(tmp_path, flags)
    assert segments["tolerance"].to_list() == [tolerance] * segments.height
    assert segments["torque_safe"].to_list() == [safe] * segments.height
    verify = pl.read_parquet(tmp_path / "verify.parquet")
    assert set(verify["tolerance"].to_list()) == {tolerance} and set(verify["torque_safe"].to_list()) == {safe}
    form = form_in_tui(tmp_path, monkeypatch)
    assert (form["tolerance"], form["safe"]) == (tolerance or "", safe)
    assert "what-if" not in form["context"]  # opened as written, not re-planned


def test_a_folder_written_before_these_columns_opens_with_them_unknown(tmp_path, monkeypatch):
    segments = planned(tmp_path, PLANS["proposed, torque-safe"][0])
    segments.drop("tolerance", "torque_safe").write_parquet(tmp_path / "segments.parquet")
    (tmp_path / "verify.parquet").unlink()
    form = form_in_tui(tmp_path, monkeypatch)
    assert (form["tolerance"], form["safe"]) == ("", False)


def test_a_run_saved_from_the_tui_keeps_them(tmp_path):
    from ptp_tui.tui.session import Session

    planned(tmp_path / "a", PLANS["zone 10 %, torque-safe"][0])
    session = Session()
    session.add_results(tmp_path / "a")
    session.save(0, tmp_path / "b", rate=0)
    again = pl.read_parquet(tmp_path / "b" / "segments.parquet")
    assert set(again["tolerance"].to_list()) == {"10%"} and set(again["torque_safe"].to_list()) == {True}


def test_ptp_verify_write_keeps_them(tmp_path):
    planned(tmp_path, PLANS["zone 10 %, torque-safe"][0])
    result = runner.invoke(cli, ["verify", str(tmp_path), "--write", "--brief"])
    assert result.exit_code in (0, 1), result.output
    again = pl.read_parquet(tmp_path / "verify.parquet")
    assert set(again["tolerance"].to_list()) == {"10%"} and set(again["torque_safe"].to_list()) == {True}
