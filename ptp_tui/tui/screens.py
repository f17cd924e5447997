"""Modal screens: the help screen (`?`) and a path prompt used to save and open results."""

from __future__ import annotations

import textwrap
from functools import lru_cache
from pathlib import Path
from typing import Callable

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical, VerticalScroll
from textual.content import Content
from textual.geometry import Size
from textual.screen import ModalScreen
from textual.suggester import Suggester
from textual.widget import Widget
from textual.widgets import Checkbox, Input, Label, Static

from ptp_tui.errors import PtpError

KEYS = (
    ("1 to 5", "the views Browse, Joints, Plot, Compare, What-if"),
    ("[  ]", "previous / next segment"),
    ("{  }", "previous / next trajectory"),
    ("p v a k", "plot position, velocity, acceleration, jerk"),
    ("t", "plot joint torque (robots with a dynamic model)"),
    ("z", "zoom the plot to the chosen segment, and back"),
    ("j  J", "plot the next / previous joint, then all joints again"),
    ("w", "what-if: method, configuration, acceleration mode, torque margin, accel time, torque-safe, blend, "
          "tolerance; in a number field enter applies, up and down step within the valid range"),
    ("r", "undo every what-if change of the trajectory (whatever has focus)"),
    ("s", "save the trajectory into a folder (segments.parquet, samples.parquet, verify.parquet)"),
    ("o", "open a results folder, or a waypoint file planned on the current robot (tab completes the path)"),
    ("tab", "next table or field of a view"),
    ("?  escape", "this help / close it"),
    ("q", "quit"),
)
COLUMNS = (
    ("max", "the joint with the largest displacement in the segment; it is planned as a double-S profile "
            "and every other joint follows it in proportion (paper Section V)"),
    ("DSF", "displacement scale factor: the joint's displacement over the max joint's (eq. 18)"),
    ("VSF ASF JSF", "velocity, acceleration and jerk scale factors (eqs. 19 to 21): how much the max joint's "
                    "limit must shrink so this joint stays within its own; yellow below 1, the joint binds"),
    ("VSF_o ...", "the smallest factor of all joints, the one applied (operational)"),
    ("limited by", "which joint's velocity (v), acceleration (a) and jerk (j) limit the profile actually reaches"),
    ("v a j lim", "the limits the method planned against in that segment (the reference method uses the "
                  "smallest limit of all joints, Section VII)"),
    ("τ/rated", "the segment's largest joint torque (inverse dynamics with friction) over rated torque; "
                "red above 100 %"),
    ("end q' q'' dev", "continuous method: the velocity, acceleration and deviation with which the motion "
                       "passes the waypoint that ends the segment"),
    ("top line", "the trajectory, its total time, its verification (every limit and, with a dynamic model, "
                 "every torque checked along the whole motion) and the chosen segment"),
    ("plot", "the chosen segment lies between two vertical lines; dotted lines are the limits"),
    ("was", "in the trajectory list: the run carries what-if changes; its time as opened"),
)


@lru_cache(maxsize=4)
def help_text(width: int) -> Content:
    """The keys and the glossary as two two-column tables, wrapped to `width` cells: plain lines, built once per
    width (a Rich table measured and wrapped itself at every opening, a tenth of a second)."""
    lines: list[Content] = []
    for title, rows in (("Keys", KEYS), ("What the columns mean", COLUMNS)):
        left = max(len(key) for key, _ in rows) + 1
        lines += [Content(""), Content.styled(title, "bold")] if lines else [Content.styled(title, "bold")]
        for key, text in rows:
            wrapped = textwrap.wrap(text, max(width - left, 10)) or [""]
            lines.append(Content.assemble((key.ljust(left), "bold $accent"), wrapped[0]))
            lines += [Content(" " * left + more) for more in wrapped[1:]]
    return Content("\n").join(lines)


class HelpText(Widget):
    """The help text at the widget's width."""

    def get_content_height(self, container: Size, viewport: Size, width: int) -> int:
        return help_text(width).plain.count("\n") + 1

    def render(self) -> Content:
        return help_text(self.size.width)


class HelpScreen(ModalScreen[None]):
    """Key bindings and a glossary of the tables' columns."""

    BINDINGS = [Binding("escape,question_mark,q", "dismiss", "Close")]

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help"):
            yield HelpText()


class PathSuggester(Suggester):
    """Completes a path with the first entry of its folder that starts with what is typed (a folder gets a /)."""

    def __init__(self) -> None:
        super().__init__(use_cache=False, case_sensitive=True)

    async def get_suggestion(self, value: str) -> str | None:
        return complete_path(value)


def complete_path(value: str) -> str | None:
    """`value` completed to the first (sorted) file or folder it is the start of; None if there is none."""
    if not value:
        return None
    typed = Path(value).expanduser()
    folder, start = (typed, "") if value.endswith("/") else (typed.parent, typed.name)
    try:
        names = sorted(p.name + ("/" if p.is_dir() else "") for p in folder.iterdir() if p.name.startswith(start))
    except OSError:
        return None
    names = [n for n in names if not n.startswith(".") or start.startswith(".")]
    return value + names[0][len(start):] if names and names[0] != start else None


class PathInput(Input):
    """A path field: tab takes the completion shown in grey (as right arrow does), else moves on."""

    BINDINGS = [Binding("tab", "complete", "complete", show=False)]

    def __init__(self, value: str, id: str) -> None:
        super().__init__(value, id=id, suggester=PathSuggester())

    def action_complete(self) -> None:
        if self._suggestion and self._suggestion != self.value:
            self.value = self._suggestion
            self.cursor_position = len(self.value)
        else:
            self.screen.focus_next()


class PathPrompt(ModalScreen[str | None]):
    """Ask for a path (completed as it is typed) and, if `degrees`, whether waypoint angles are in degrees; run
    `action(path, degrees)`: a PtpError stays on screen, success closes with its message."""

    BINDINGS = [Binding("escape", "dismiss", "Cancel")]

    def __init__(self, title: str, default: str, action: Callable[[str, bool], str], degrees: bool = False) -> None:
        super().__init__()
        self.title_text = title
        self.default = default
        self.action = action
        self.degrees = degrees

    def compose(self) -> ComposeResult:
        with Vertical(id="prompt"):
            yield Label(self.title_text)
            yield PathInput(self.default, id="prompt-path")
            if self.degrees:
                yield Checkbox("waypoint angles in degrees (revolute joints)", compact=True, id="prompt-degrees")
            yield Static(id="prompt-error")
            yield Label("enter: ok   tab or →: complete   escape: cancel", classes="hint")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        degrees = self.degrees and self.query_one("#prompt-degrees", Checkbox).value
        try:
            message = self.action(event.value.strip(), degrees)
        except PtpError as exc:
            self.query_one("#prompt-error", Static).update(str(exc))
            return
        self.dismiss(message)
