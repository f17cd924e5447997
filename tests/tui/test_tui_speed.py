"""What keeps a key cheap: the garbage collection between keys, limit lines by their corners, help wrapped once
per width, and the warm-up that draws the hidden views before their first appearance."""

from __future__ import annotations

import gc

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from conftest import TABLE6
from helpers import settle
from ptp_tui.tui import collector
from ptp_tui.tui.collector import IdleCollector
from ptp_tui.tui.plot import corners
from ptp_tui.tui.screens import COLUMNS, KEYS, help_text
from ptp_tui.tui.session import Session
from test_tui_keys import drive


class Clock:
    """Wall and CPU time standing still until moved."""

    def __init__(self) -> None:
        self.wall = self.cpu = 0.0

    def monotonic(self) -> float:
        return self.wall

    def process_time(self) -> float:
        return self.cpu


def test_the_heap_is_frozen_while_keys_come_and_collected_once_per_pause(monkeypatch):
    clock, done = Clock(), []
    monkeypatch.setattr(collector, "time", clock)
    for name in ("freeze", "unfreeze", "collect"):
        monkeypatch.setattr(gc, name, lambda name=name: done.append(name))
    idle = IdleCollector()
    for _ in range(3):  # a key every half second: frozen at each tick, never collected
        clock.wall += 0.5
        idle.touch()
        clock.wall += 0.5
        idle.tick()
    assert done == ["freeze"] * 3
    clock.wall += 1.0
    idle.tick()  # 1.5 s after the last key: not yet a pause
    clock.wall += 1.0
    clock.cpu += 0.2  # ... nor while the app still draws
    idle.tick()
    assert done == ["freeze"] * 5
    clock.wall += 1.0
    idle.tick()  # quiet: collected once
    clock.wall += 5.0
    idle.tick()  # and not again while nothing happens
    assert done == ["freeze"] * 5 + ["unfreeze", "collect", "freeze"]


@given(st.lists(st.sampled_from([-1.0, 0.0, 2.5]), min_size=2, max_size=40), st.floats(0.0, 1.0))
def test_corners_keep_the_same_line(levels, at):
    t = np.linspace(0.0, 1.0, len(levels))
    v = np.array(levels)
    ct, cv = corners(t, v)
    assert ct[0] == t[0] and ct[-1] == t[-1] and len(ct) <= len(t)
    assert np.interp(at, ct, cv) == np.interp(at, t, v)


def test_help_is_wrapped_to_its_width_and_says_everything():
    for width in (40, 72, 100):
        text = help_text(width).plain
        assert max(len(line) for line in text.splitlines()) <= width
        words = " ".join(text.split())
        for key, what in KEYS + COLUMNS:
            assert key in text and " ".join(what.split()) in words
    assert help_text(72) is help_text(72)  # built once per width


def test_the_warm_up_draws_the_hidden_plot_at_the_size_it_is_shown_with():
    session = Session()
    session.add_waypoints(TABLE6, "paper6", "C", ("proposed",))

    async def steps(app, pilot):
        await settle(app, pilot)
        plot = app.query_one("#plot")
        built = plot.canvas.built
        assert built is not None and plot.canvas.size.area == 0  # built while hidden
        await pilot.press("3")
        await pilot.pause()
        assert plot.canvas.size == built[0][1] and plot.canvas.built is built  # shown: nothing built again

    drive(session, steps)
