"""The TUI's views follow its reactive state: a hidden view is drawn once by the warm-up after the first
screen and then only when shown, a key redraws only what it changes, the compare and what-if tables come in pages, the plot has two points per canvas column, the
footer is rebuilt only when its keys change, and the what-if form checks options as `ptp plan` does."""

from __future__ import annotations

import pytest

from conftest import TABLE6
from helpers import settle
from ptp_tui.errors import PtpError
from ptp_tui.options import PlanOptions, check_options
from ptp_tui.tui.session import Session, plan_options
from test_tui_keys import drive


def example(methods=("proposed", "reference", "continuous")) -> Session:
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", methods)
    return session


def count_draws(monkeypatch, cls) -> list:
    """Record (widget id, segment) for every `draw` of the views of class `cls`."""
    drawn: list = []
    original = cls.draw

    def draw(self, chosen):
        drawn.append((self.id, chosen.segment))
        original(self, chosen)

    monkeypatch.setattr(cls, "draw", draw)
    return drawn


def test_a_hidden_view_is_drawn_when_shown_and_a_key_redraws_only_what_it_changes(monkeypatch):
    from ptp_tui.tui.joints import JointsTable
    from ptp_tui.tui.plot import TrajectoryPlot

    joints, plots = count_draws(monkeypatch, JointsTable), count_draws(monkeypatch, TrajectoryPlot)

    async def steps(app, pilot):
        await settle(app, pilot)  # the warm-up after the first screen draws the hidden Joints and Plot views once
        assert joints == [("joints", 0)] and plots == [("plot", 0)]
        await pilot.press("right_square_bracket", "right_square_bracket")  # Browse at 80x24: no joints, no plot
        await pilot.pause()
        assert joints == [("joints", 0)] and plots == [("plot", 0)]
        await pilot.press("2")
        await pilot.pause()
        assert joints == [("joints", 0), ("joints", 2)]
        await pilot.press("tab", "shift+tab", "1", "2")  # focus and views move, the segment stays: nothing new
        await pilot.pause()
        assert joints == [("joints", 0), ("joints", 2)] and plots == [("plot", 0)]
        await pilot.press("3", "z", "z")
        await pilot.pause()
        assert plots == [("plot", 0)] + [("plot", 2)] * 3 and joints == [("joints", 0), ("joints", 2)]

    drive(example(), steps)


def test_compare_table_pages_with_the_total_on_every_page(monkeypatch):
    from ptp_tui.tui.compare import CompareTable

    monkeypatch.setattr(CompareTable, "PAGE", 3)
    session = example()

    async def steps(app, pilot):
        await pilot.press("4")
        await settle(app, pilot)  # the other methods are planned in a child process
        table = app.query_one("#compare")
        runs = app.compared[1]
        assert table.row_count == 4 and str(table.get_row_at(3)[0]) == "total"
        total = [str(c) for c in table.get_row_at(3)]
        ratio = runs[1].total_time / runs[0].total_time
        assert total[2] == f"{runs[1].total_time:.4f}" and total[4] == f"{ratio:.3f}"
        table.focus()
        await pilot.press("down", "down", "down")  # onto the total row: no segment is chosen
        await pilot.pause()
        assert app.segment == 2 and table.cursor_row == 3
        await pilot.press("down")  # past the page: the next page, the total row again last
        await pilot.pause()
        assert app.segment == 3 and table.first == 3 and str(table.get_row_at(0)[0]) == "4"
        assert str(table.get_row_at(table.row_count - 1)[0]) == "total"
        await pilot.press("right_square_bracket", "right_square_bracket", "right_square_bracket")
        await pilot.pause()
        assert app.segment == 6 and table.first == 6 and table.row_count == 3  # segments 7 and 8, the total

    drive(session, steps)


def test_whatif_table_pages_and_follows_the_chosen_segment(monkeypatch):
    from ptp_tui.tui.whatif import WhatIfTable

    monkeypatch.setattr(WhatIfTable, "PAGE", 3)
    session = example(("proposed",))

    async def steps(app, pilot):
        await pilot.press("5")
        await pilot.pause()
        table = app.query_one("#whatif-segments")
        assert table.row_count == 3 and table.first == 0
        await pilot.press("right_square_bracket", "right_square_bracket", "right_square_bracket", "right_square_bracket")
        await pilot.pause()
        assert app.segment == 4 and table.first == 3 and table.cursor_row == 1
        times = app.run_now.trajectory.durations
        assert str(table.get_row_at(1)[1]) == f"{times[4]:.4f}"

    drive(session, steps)


def test_plot_has_two_points_per_canvas_column(monkeypatch):
    import ptp_tui.tui.plot as plot

    asked: list[int] = []
    original = plot.curves

    def curves(run, quantity, samples=plot.SAMPLES, window=None):
        asked.append(samples)
        return original(run, quantity, samples, window)

    monkeypatch.setattr(plot, "curves", curves)

    async def steps(app, pilot):
        await pilot.press("3")
        await pilot.pause()
        width = app.query_one("#plot").canvas.size.width
        assert asked == [2 * width] and 60 < width <= 80

    drive(example(("proposed",)), steps)


def test_footer_is_rebuilt_only_when_its_keys_change(monkeypatch):
    from ptp_tui.tui.bars import KeyFooter

    rebuilt: list[int] = []
    original = KeyFooter.recompose

    async def recompose(self):
        rebuilt.append(1)
        await original(self)

    monkeypatch.setattr(KeyFooter, "recompose", recompose)

    async def steps(app, pilot):
        await pilot.pause()
        before = len(rebuilt)
        await pilot.press("tab", "shift+tab", "2", "4", "1")  # tables take focus: the same keys shown
        await pilot.pause()
        assert len(rebuilt) == before
        footer = app.query_one(KeyFooter)
        assert "Quit" in " ".join(str(k.render()) for k in footer.query("FooterKey"))

    drive(example(("proposed",)), steps)


@pytest.mark.parametrize(
    "settings",
    [
        ("fastest", "C", "paper", "through", None, False),
        ("continuous", "C", "paper", "zone", None, False),
        ("continuous", "C", "paper", "zone", "lots", False),
        ("proposed", "C", "warp", "through", None, False),
    ],
)
def test_whatif_options_are_checked_by_the_one_check_of_ptp_plan(settings):
    method, config, accel, blend, tolerance, safe = settings
    with pytest.raises(PtpError) as ours:
        plan_options(*settings)
    options = PlanOptions((method,), config, accel, blend, tolerance if blend == "zone" else None, torque_safe=safe)
    with pytest.raises(PtpError) as theirs:
        check_options(options, where="what-if")
    assert str(ours.value) == str(theirs.value) and str(ours.value).startswith("what-if: ")


def test_whatif_form_shows_a_refused_option_and_plans_nothing():
    session = example(("continuous",))
    opened = session.runs[0]

    async def steps(app, pilot):
        await pilot.press("5")
        await pilot.pause()
        app.query_one("#wi-blend").value = "zone"  # no tolerance typed yet
        await settle(app, pilot)
        error = str(app.query_one("#whatif-error").render())
        assert error.startswith("what-if: blend zone needs a tolerance") and session.runs[0] is opened
        field = app.query_one("#wi-tolerance")
        assert field.has_focus
        await pilot.press(*"1%%", "enter")  # not a tolerance: check_options says why, nothing re-planned
        await settle(app, pilot)
        assert "zone tolerance" in str(app.query_one("#whatif-error").render()) and session.runs[0] is opened
        assert "replan" not in app.doing

    drive(session, steps)
