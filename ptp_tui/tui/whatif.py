"""The what-if panel: change method, configuration, acceleration mode, torque margin, acceleration time,
torque-safe, blend or zone tolerance.

A choice in a list, or a number confirmed with enter (or by leaving its field, or
stepped with up and down), is posted as a `WhatIfPanel.Request`; the app re-plans
through the session and shows the new run everywhere. Invalid values are shown in
red under the form and change nothing.
"""

from __future__ import annotations

from typing import Any, Hashable

import numpy as np
from rich.text import Text
from textual import events, on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Grid, Horizontal, Vertical
from textual.message import Message
from textual.widgets import Button, Input, Label, Select, Static

from ptp_tui.api import METHODS, segment_summary
from ptp_tui.errors import PtpError
from ptp_tui.names import ACCEL_NAMES, BLEND_NAMES
from ptp_tui.tui.session import Run, plan_options
from ptp_tui.tui.tables import SegmentPages, factor, number, short_source
from ptp_tui.tui.view import Chosen, View


class Field(Input):
    """An input that takes only the characters in CHARACTERS, so the app's letter keys (r, s, q, ...) still
    work while it has focus."""

    CHARACTERS = "0123456789.,%eE+-"

    def check_consume_key(self, key: str, character: str | None) -> bool:
        return character is not None and character in self.CHARACTERS

    def _on_key(self, event: events.Key) -> None:
        if event.is_printable and event.character not in self.CHARACTERS:
            event.prevent_default()  # Input's own handler would swallow it: let it bubble to the app's bindings


class NumberField(Field):
    """A number input that up and down step by `step` within [low, high] and submit at once."""

    CHARACTERS = "0123456789.eE+-"
    BINDINGS = [Binding("up", "step(1)", "more", show=False), Binding("down", "step(-1)", "less", show=False)]

    def __init__(self, step: float, low: float, high: float, id: str) -> None:
        super().__init__(type="number", compact=True, id=id)
        self.step, self.low, self.high = step, low, high

    def action_step(self, sign: int) -> None:
        try:
            value = float(self.value) + sign * self.step
        except ValueError:
            return
        self.value = f"{round(min(max(value, self.low), self.high), 6):g}"
        self.post_message(self.Submitted(self, self.value))


SELECTS = {
    "wi-method": "method", "wi-config": "config", "wi-accel": "accel", "wi-blend": "blend", "wi-safe": "torque_safe",
}
FASTEST = "fastest"  # the torque-safe field's third value: --torque-fastest
TORQUE_MODES = [("off", False), ("on", True), ("fastest", FASTEST)]
TEXTS = {"wi-margin": "torque_margin", "wi-time": "accel_time", "wi-tolerance": "tolerance"}


class WhatIfTable(SegmentPages):
    """Per segment of a what-if run, a page at a time: its time against the run as opened, and its operational
    factors."""

    def __init__(self) -> None:
        super().__init__("seg", "time s", "was s", "change", "VSF_o", "ASF_o", "JSF_o", id="whatif-segments")

    def segment_rows(self, run: Run, take: np.ndarray) -> list[list]:
        before = (run.original or run).trajectory.durations
        out = []
        for s in segment_summary(run.trajectory, take):
            k = s.segment - 1
            change = (s.duration / before[k] - 1.0) * 100.0 if before[k] > 0 else 0.0
            out.append([
                k + 1, number(s.duration), number(before[k]), Text(f"{change:+.2f} %", justify="right"),
                *(factor(getattr(s, key, None)) for key in ("vsf_o", "asf_o", "jsf_o")),
            ])
        return out


class WhatIfPanel(View, Vertical):
    """A form over the chosen run's planning parameters (every option `ptp plan` has), with its effect on the
    total time. It shows the run's own settings; only a change the user makes, checked as `ptp plan` checks its
    options, posts a request."""

    class Request(Message):
        """The user changed a parameter to a valid value: re-plan with `changes`."""

        def __init__(self, changes: dict[str, Any]) -> None:
            super().__init__()
            self.changes = changes

    run: Run | None = None  # the run the form shows

    def compose(self) -> ComposeResult:
        yield Static(id="whatif-title")
        with Grid(id="whatif-form"):
            yield Label("method")
            yield Select([(m, m) for m in METHODS], allow_blank=False, compact=True, id="wi-method")
            yield Label("configuration")
            yield Select([], prompt="-", compact=True, id="wi-config")
            yield Label("acceleration mode")
            yield Select([(a, a) for a in ACCEL_NAMES], allow_blank=False, compact=True, id="wi-accel")
            yield Label("torque margin")
            yield NumberField(0.05, 0.0, 0.95, id="wi-margin")
            yield Label("accel time s")
            yield NumberField(0.01, 0.01, 10.0, id="wi-time")
            yield Label("torque-safe")
            yield Select(TORQUE_MODES, allow_blank=False, compact=True, id="wi-safe")
            yield Label("blend")
            yield Select([(b, b) for b in BLEND_NAMES], allow_blank=False, compact=True, id="wi-blend")
            yield Label("tolerance")
            yield Field(compact=True, restrict=r"[0-9.,%eE+-]*", placeholder="0.01 | 10%", id="wi-tolerance")
        with Horizontal(id="whatif-result-row"):
            yield Static(id="whatif-result")
            yield Button("Save (s)", compact=True, id="wi-save")
            yield Button("Reset (r)", compact=True, id="wi-reset")
        yield Static(id="whatif-error")
        yield Static(id="whatif-note")
        yield WhatIfTable()

    def key(self, chosen: Chosen) -> Hashable:
        return chosen.run

    def draw(self, chosen: Chosen) -> None:
        self.show(chosen.run)

    def sync(self, chosen: Chosen) -> None:
        """The form for the chosen run, and its table at the chosen segment."""
        super().sync(chosen)
        self.query_one(WhatIfTable).sync(chosen)

    def show(self, run: Run) -> None:
        """Fill the form with `run`'s parameters and say what its changes did."""
        self.run = run
        bot = run.robot
        self.query_one("#whatif-title", Static).update(f"What-if on {short_source(run.source)}, {run.method}")
        self.show_error("")
        config = self.query_one("#wi-config", Select)
        with self.app.prevent(Select.Changed):
            self.query_one("#wi-method", Select).value = run.method
            config.set_options([(c, c) for c in (bot.configs if bot else ())])
            if run.config and bot and run.config in bot.configs:
                config.value = run.config
            self.query_one("#wi-accel", Select).value = run.accel
            self.query_one("#wi-blend", Select).value = run.blend
            self.query_one("#wi-safe", Select).value = FASTEST if run.torque_fastest else run.torque_safe
            texts = (("#wi-margin", bot and bot.torque_margin), ("#wi-time", bot and bot.accel_time))
            for wid, value in (*texts, ("#wi-tolerance", run.tolerance)):
                field = self.query_one(wid, Input)
                if not field.has_focus:  # never rewrite what the user is typing
                    field.value = "" if value is None else value if isinstance(value, str) else f"{value:g}"
        dynamic = bool(bot and bot.has_dynamics)
        zone = run.method == "continuous" and run.blend == "zone"
        for wid, usable in (
            ("#wi-method", bot is not None), ("#wi-config", bot is not None and not dynamic),
            ("#wi-accel", dynamic), ("#wi-margin", dynamic), ("#wi-time", dynamic),
            ("#wi-safe", dynamic and run.method != "continuous"),
            ("#wi-blend", bot is not None and run.method == "continuous"), ("#wi-tolerance", bot is not None and zone),
        ):
            self.query_one(wid).disabled = not usable
        self.query_one("#whatif-note", Static).update(_note(run))
        self.query_one("#whatif-result", Static).update(_effect(run))

    def show_busy(self) -> None:
        """Say that the change is being planned (it runs in a worker; keys keep working)."""
        self.query_one("#whatif-result", Static).update("re-planning…")

    def show_error(self, message: str) -> None:
        """Show `message` in red under the form (an empty one hides the line)."""
        error = self.query_one("#whatif-error", Static)
        error.update(message)
        error.display = bool(message)

    def ask(self, **changes: Any) -> None:
        """Request a re-plan with `changes`, unless they are what the run has already; options `ptp plan` would
        refuse are shown in red instead (its own check, options.check_options)."""
        if self.run is None or self.run.has(**changes):
            return
        wanted = {**self.run.settings(), **changes}
        try:
            keys = ("method", "config", "accel", "blend", "tolerance", "torque_safe", "torque_fastest")
            plan_options(*(wanted[k] for k in keys))
        except PtpError as exc:
            self.show_error(str(exc))
            return
        self.post_message(self.Request(changes))

    def on_select_changed(self, event: Select.Changed) -> None:
        # a late message of an earlier value (the Select's own start-up, a refill) is not the user's choice
        if event.value is Select.NULL or event.value != event.select.value:
            return
        tolerance = self.query_one("#wi-tolerance", Input)
        if event.select.id == "wi-blend" and event.value == "zone" and not tolerance.value.strip():
            tolerance.disabled = False
            tolerance.focus()  # the check's message says what to type
        if event.select.id == "wi-safe":  # one field for the two modes, which exclude each other
            self.ask(torque_safe=event.value is True, torque_fastest=event.value == FASTEST)
            return
        self.ask(**{SELECTS[event.select.id]: event.value})

    @on(Input.Submitted)
    @on(Input.Blurred)
    def apply_text(self, event: Input.Submitted | Input.Blurred) -> None:
        key = TEXTS[event.input.id]
        text = event.value.strip()
        if key == "tolerance":
            blend = self.query_one("#wi-blend", Select).value
            if text or blend != "zone":  # zone without a tolerance waits for one
                self.ask(tolerance=text or None, blend=blend)
            return
        try:
            value: float | str = float(text)
        except ValueError:
            value = text  # the session says what is wrong with it
        self.ask(**{key: value})

    async def on_button_pressed(self, event: Button.Pressed) -> None:
        await self.app.run_action("save" if event.button.id == "wi-save" else "reset")


def _effect(run: Run) -> str:
    """The total time now against the run as opened."""
    now = run.total_time
    if run.original is None:
        return f"total {now:.4f} s (as opened)"
    was = run.original.total_time
    change = (now / was - 1.0) * 100.0 if was > 0 else 0.0
    return f"total {now:.4f} s, was {was:.4f} s ({change:+.2f} %)"


def _note(run: Run) -> str:
    """Which parameters apply to this run's robot, and why the others are off."""
    bot = run.robot
    if bot is None:
        return f"What-if needs the robot: {run.note}."
    if bot.has_dynamics:
        return (
            f"{bot.name} derives its limits from its model: the torque margin is the fraction of rated torque "
            "kept for the dynamics eq. 17 leaves out; jerk limits are acceleration limits over the accel time."
        )
    return (
        f"{bot.name} has tabulated limits per configuration; the torque margin and accel time "
        "apply to robots with a dynamic model."
    )
