"""The segments table of the TUI in pages: rows match the library's summary, the cursor turns pages at their
edges and `[`/`]` across them, and results arriving from workers leave the tables' pages alone."""

from __future__ import annotations

from conftest import TABLE6
from ptp_tui.api import segment_summary
from ptp_tui.tui.session import Session
from test_tui_keys import drive


def cells(table, row: int) -> list[str]:
    return [str(c) for c in table.get_row_at(row)]


def test_segments_table_pages_and_turns_at_its_edges(monkeypatch):
    from ptp_tui.tui.browse import SegmentsTable

    monkeypatch.setattr(SegmentsTable, "PAGE", 3)
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", ["proposed"])  # eight segments: pages of 3, 3, 2

    async def steps(app, pilot):
        table = app.query_one("#segments")
        summary = segment_summary(app.run_now.trajectory)
        assert table.row_count == 3 and table.total == 8
        table.focus()
        await pilot.press("down", "down")
        assert app.segment == 2 and table.first == 0
        await pilot.press("down")  # past the page's last row: the next page
        await pilot.pause()
        assert app.segment == 3 and table.first == 3 and table.cursor_row == 0
        assert cells(table, 0)[0] == "4" and cells(table, 0)[2] == f"{summary[3].duration:.4f}"
        await pilot.press("up")
        await pilot.pause()
        assert app.segment == 2 and table.first == 0 and table.cursor_row == 2
        await pilot.press("left_square_bracket", "left_square_bracket", "left_square_bracket")  # wraps to the last
        assert app.segment == 7 and table.first == 6 and table.row_count == 2
        assert cells(table, 1)[0] == "8"
        assert "segment 8/8" in str(app.query_one("#context").render())

    drive(session, steps)


def test_a_method_planned_later_adds_one_row_and_keeps_the_segments_page(monkeypatch):
    from ptp_tui.tui.browse import SegmentsTable

    monkeypatch.setattr(SegmentsTable, "PAGE", 3)
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", later=True)  # the first method now, the others in workers

    async def steps(app, pilot):
        runs, table = app.query_one("#runs"), app.query_one("#segments")
        table.focus()
        await pilot.press("down", "down", "down", "down")
        while session.pending:
            await pilot.pause(0.05)
        await pilot.pause()
        assert runs.row_count == len(session.runs) == runs.total > 1
        assert [cells(runs, i)[0] for i in range(runs.row_count)] == [str(i + 1) for i in range(runs.row_count)]
        assert app.current == 0 and app.segment == 4 and table.first == 3 and table.cursor_row == 1

    drive(session, steps)


def test_a_written_run_that_cannot_be_read_is_told_and_the_app_keeps_running(tmp_path):
    import polars as pl
    from typer.testing import CliRunner

    from ptp_tui.cli import app as cli
    from ptp_tui.dataset import part_name
    from ptp_tui.results import RunParameters, RunRow, runs_frame, write_atomic
    from test_tui_keys import notes

    args = ["plan", str(TABLE6), "-r", "paper6", "--rate", "0", "--no-verify", "--out", str(tmp_path)]
    result = CliRunner().invoke(cli, args + ["-m", "proposed", "-m", "reference"])
    assert result.exit_code == 0, result.output
    frame = pl.read_parquet(tmp_path / "segments.parquet")  # into a batch's layout, whose parts are read lazily
    source = frame["source"][0]
    batch = tmp_path / "batch"
    batch.mkdir()
    frame.drop("motion_q0").write_parquet(batch / f"segments-{part_name(source)}.parquet")
    run = RunParameters(robot="paper6", config="C")
    rows = [RunRow(source, m, "ok", run, n_segments=8, total_time=1.0) for m in ("proposed", "reference")]
    write_atomic(runs_frame(rows), batch / "runs.parquet")
    session = Session()
    session.add_results(batch)

    async def steps(app, pilot):
        await pilot.press("right_square_bracket", "down", "3", "1")
        await pilot.pause()
        assert any("motion_q0" in n for n in notes(app))
        assert app.is_running

    drive(session, steps)
