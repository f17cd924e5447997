"""The ptp_tui terminal application: one App over a `Session`, keyboard-driven, 80x24 and up.

What is chosen (trajectory, segment, plot quantity, joint, zoom) is reactive state; its
watchers ask every view to sync with it once the key's handler is done, and each view
redraws only if it is shown and what it draws changed. Planning, verifying and comparing
run in workers (child processes) that post their results as messages; the session plans.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from textual import events, work
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.message import Message
from textual.reactive import reactive
from textual.widgets import ContentSwitcher, DataTable, Header, TabbedContent, TabPane

from ptp_tui.api import METHODS
from ptp_tui.errors import PtpError
from ptp_tui.tui.bars import ContextLine, KeyFooter
from ptp_tui.tui.browse import RunsTable, SegmentsTable
from ptp_tui.tui.collector import TICK, IdleCollector
from ptp_tui.tui.compare import CompareTable
from ptp_tui.tui.joints import JointsTable
from ptp_tui.tui.offload import offload
from ptp_tui.tui.plot import TrajectoryPlot, quantities
from ptp_tui.tui.screens import HelpScreen, PathPrompt
from ptp_tui.tui.session import Run, Session, replan
from ptp_tui.tui.tables import PagedTable, short_source
from ptp_tui.tui.view import Chosen, View
from ptp_tui.tui.whatif import WhatIfPanel, WhatIfTable

VIEWS = ("browse", "joints-view", "plot-view", "compare-view", "whatif-view")
FOCUS = {"browse": "#segments", "joints-view": "#joints", "plot-view": "#plot", "compare-view": "#compare"}
SEGMENT = Binding.Group("Segment", compact=True)
RUN = Binding.Group("Run", compact=True)
PLOT = Binding.Group("Plot", compact=True)


@dataclass
class Planned(Message):
    """A pending method was planned (or could not be: `run` is why)."""

    run: Run | str


@dataclass
class Verified(Message):
    """`run` was verified: the report, or None and why not."""

    run: Run
    checked: tuple


@dataclass
class Replanned(Message):
    """Run `index`, which was `run`, re-planned with what-if changes as `new` (or not: `new` is why)."""

    index: int
    run: Run
    new: Run | str


@dataclass
class Compared(Message):
    """`run` and its waypoints planned with the other methods (or not: `runs` is why)."""

    run: Run
    runs: tuple[Run, ...] | str


class PtpApp(App[None]):
    """Browse runs, segments and joints, plot the motion, compare methods, and try what-if changes."""

    CSS_PATH = "ptp.tcss"
    # From 140x40 the Browse view also shows the chosen segment's joints and the plot.
    HORIZONTAL_BREAKPOINTS = [(0, "-narrow"), (140, "-wide")]
    VERTICAL_BREAKPOINTS = [(0, "-short"), (40, "-tall")]
    TITLE = "ptp_tui"
    ENABLE_COMMAND_PALETTE = False
    BINDINGS = [
        Binding("q", "quit", "Quit"),
        Binding("question_mark", "help", "Help"),
        Binding("left_square_bracket", "segment(-1)", "prev", group=SEGMENT),
        Binding("right_square_bracket", "segment(1)", "next", group=SEGMENT),
        Binding("left_curly_bracket", "run(-1)", "prev", group=RUN),
        Binding("right_curly_bracket", "run(1)", "next", group=RUN),
        Binding("p", "quantity('position')", "position", group=PLOT),
        Binding("v", "quantity('velocity')", "velocity", group=PLOT),
        Binding("a", "quantity('acceleration')", "acceleration", group=PLOT),
        Binding("k", "quantity('jerk')", "jerk", group=PLOT),
        Binding("t", "quantity('torque')", "torque", group=PLOT),
        Binding("z", "zoom", "zoom", group=PLOT),
        Binding("j", "joint(1)", "Joint"),
        Binding("J", "joint(-1)", "Joint", show=False),
        Binding("w", "view('whatif-view')", "What-if", show=False),
        Binding("r", "reset", "Reset", show=False),  # whatever has focus: no field of the main screen takes an r
        Binding("s", "save", "Save"),
        Binding("o", "open", "Open"),
        *(Binding(str(i + 1), f"view('{v}')", v, show=False) for i, v in enumerate(VIEWS)),
    ]

    current = reactive(0, init=False)  # index of the chosen run
    segment = reactive(0, init=False)  # index of the chosen segment of that run
    quantity = reactive("velocity", init=False)
    joint: reactive[int | None] = reactive(None, init=False)  # None: every joint
    zoom = reactive(False, init=False)  # the plot shows the chosen segment only
    doing: reactive[dict[str, str]] = reactive(dict, init=False, always_update=True)  # by worker group

    def __init__(self, session: Session) -> None:
        super().__init__()
        self.session = session
        self.compared: tuple[Run, tuple[Run, ...]] | None = None  # the last comparison and the run it is of
        self.verifying: Run | None = None  # the run a worker verifies now
        self.comparing: Run | None = None  # the run a worker compares now
        self.stale = False  # a sync of the views is scheduled
        self.collector = IdleCollector()  # collects garbage while the user pauses

    @property
    def run_now(self) -> Run:
        return self.session.runs[self.current]

    def compose(self) -> ComposeResult:
        yield Header()
        yield ContextLine(id="context")
        with TabbedContent(initial="browse"):
            with TabPane("1 Browse", id="browse"):
                with Horizontal(id="browse-top"):
                    with Vertical(id="browse-tables"):
                        yield RunsTable()
                        yield SegmentsTable()
            # the views the first screen does not show are mounted just after it (`warm_up`)
            yield TabPane("2 Joints", id="joints-view")
            yield TabPane("3 Plot", id="plot-view")
            yield TabPane("4 Compare", id="compare-view")
            yield TabPane("5 What-if", id="whatif-view")
        yield KeyFooter()

    def on_mount(self) -> None:
        self.readable(self.run_now, tell=True)
        self.sync_views()
        for note in self.session.notes:
            self.notify(note, title="could not read", severity="warning", timeout=10)
        self.query_one(RunsTable).focus()
        self.start_pending()
        self.call_after_refresh(self.warm_up)
        self.set_interval(TICK, self.collector.tick)

    @work(group="warm-up", description="mount and draw the views not on the first screen")
    async def warm_up(self) -> None:
        """Mount the views the first screen does not show and draw what they will show first (the Joints, Plot
        and What-if views, the costliest first appearances), one at a time: a key is answered in between."""
        later = (
            ("#browse-top", JointsTable(id="browse-joints", classes="wide-only")),
            ("#browse", TrajectoryPlot(id="browse-plot", classes="wide-only")),
            ("#joints-view", JointsTable(id="joints")), ("#plot-view", TrajectoryPlot(id="plot")),
            ("#compare-view", CompareTable()), ("#whatif-view", WhatIfPanel()),
        )
        for parent, view in later:
            await self.query_one(parent).mount(view)
        plot = self.query_one("#plot", TrajectoryPlot)
        plot.expect(self.query_one(ContentSwitcher).size)  # the size every view's pane gets
        for view in (plot, self.query_one(WhatIfPanel), self.query_one(WhatIfTable), self.query_one("#joints", View)):
            if self.readable(self.run_now):  # a key may have chosen another run meanwhile
                view.prepare(self.chosen())
            await asyncio.sleep(0)  # a key waiting is answered
        self.collector.tick()  # freezes the heap as it is now

    async def on_event(self, event: events.Event) -> None:
        if isinstance(event, events.InputEvent):
            self.collector.touch()  # no collection while keys come
        await super().on_event(event)

    # -- the state, and the views following it ----------------------------------------------

    def watch_current(self) -> None:
        run = self.run_now
        if self.readable(run, tell=True):
            self.segment = min(self.segment, run.n_segments - 1)
            if self.quantity not in quantities(run):
                self.quantity = "velocity"
            if self.joint is not None and self.joint >= len(run.trajectory.joint_names):
                self.joint = None
        self.changed()

    def changed(self) -> None:
        """Sync the views once the handler under way is done (a key may change several things: one redraw)."""
        if not self.stale:
            self.stale = True
            self.call_next(self.sync_views)

    watch_segment = watch_quantity = watch_joint = watch_zoom = watch_doing = changed

    def sync_views(self) -> None:
        """Bring every view in line with the state (those hidden or already showing it do nothing), and start
        the workers the chosen run still needs."""
        self.stale = False
        if not self.screen_stack or not self.screen_stack[0].query(RunsTable):
            return  # the app is closing
        self.query_one(RunsTable).sync(self.session.runs, self.current)
        run = self.run_now
        if not self.readable(run):  # the views keep the last readable run
            return
        self.sub_title = run.robot.name + (f" {run.config}" if run.config else "") if run.robot else ""
        comparing = self.query_one(TabbedContent).active == "compare-view"
        chosen = self.chosen()
        compared = chosen.compared
        for view in self.screen_stack[0].walk_children():  # the later views are mounted after the first screen
            if isinstance(view, View) and view.is_mounted:
                view.sync(chosen)
        if not run.is_checked and self.verifying is not run:
            self.verifying = run
            self.verify_run(run)
        if comparing and compared is None and self.comparing is not run:
            self.comparing = run
            self.compare(self.current, run)

    def chosen(self) -> Chosen:
        """The state as the views draw it."""
        run = self.run_now
        compared = self.compared[1] if self.compared and self.compared[0] is run else None
        return Chosen(run, self.segment, self.quantity, self.joint, self.zoom, run.is_checked, compared,
                      tuple(self.doing.values()))

    def readable(self, run: Run, tell: bool = False) -> bool:
        """Whether `run`'s trajectory can be read (written results are read when first shown); `tell` says why not."""
        try:
            run.trajectory
        except PtpError as exc:
            if tell:
                self.notify(str(exc), title="could not read", severity="error", timeout=10)
            return False
        return True

    def set_busy(self, group: str, doing: str | None) -> None:
        """Show (or, with None, clear) what a worker group is doing, in the context line."""
        busy = {**self.doing, group: doing}
        self.doing = {g: d for g, d in busy.items() if d}

    # -- workers: planning and verification in child processes, never blocking a key ------
    # (each names itself: Textual's default description is the repr of its arguments, whole trajectories)

    def start_pending(self) -> None:
        """Plan the first of the methods left for later, unless that is under way."""
        if self.session.pending and "pending" not in self.doing:
            plan = self.session.pending[0]
            self.set_busy("pending", f"planning {plan.args[3]}…")
            self.plan_pending(plan)

    @work(group="pending", description="plan a pending method")
    async def plan_pending(self, plan: Callable[[], Run]) -> None:
        """Plan one pending method in a child process."""
        try:
            self.post_message(Planned(await offload(plan)))
        except PtpError as exc:
            self.post_message(Planned(str(exc)))

    def on_planned(self, message: Planned) -> None:
        self.session.pending.pop(0)
        self.set_busy("pending", None)
        if isinstance(message.run, str):
            self.notify(message.run, title="could not plan", severity="error", timeout=10)
        else:
            self.session.runs.append(message.run)
            self.query_one(RunsTable).sync(self.session.runs, self.current)
        self.start_pending()

    @work(exclusive=True, group="verify", description="verify the chosen run")
    async def verify_run(self, run: Run) -> None:
        """Verify `run` in a child process (seconds on a long motion); verifying another run cancels it."""
        try:
            checked = await offload(lambda: run.checked)
        except PtpError as exc:
            checked = (None, str(exc))
        self.post_message(Verified(run, checked))

    def on_verified(self, message: Verified) -> None:
        message.run.keep_check(message.checked)
        self.verifying = None if self.verifying is message.run else self.verifying
        if message.run is self.run_now:
            self.changed()

    @work(exclusive=True, group="replan", description="re-plan with what-if changes")
    async def replan_run(self, index: int, run: Run, changes: dict) -> None:
        """Re-plan run `index` with the what-if `changes` in a child process; a newer request cancels this one."""
        self.set_busy("replan", "re-planning…")
        try:
            new: Run | str = await offload(lambda: replan(run, **changes))
        except PtpError as exc:
            new = str(exc)
        finally:
            self.set_busy("replan", None)
        self.post_message(Replanned(index, run, new))

    def on_replanned(self, message: Replanned) -> None:
        panel = self.query_one(WhatIfPanel)
        if isinstance(message.new, str):
            panel.show(self.run_now)  # the form back to the run's own values
            panel.show_error(message.new)
        elif self.session.runs[message.index] is message.run:  # not replaced meanwhile
            self.session.runs[message.index] = self.session.adopt(message.run, message.new)
            self.changed()

    @work(exclusive=True, group="compare", description="plan the other methods")
    async def compare(self, index: int, run: Run) -> None:
        """Plan the other methods of run `index` for the comparison view, in a child process."""
        self.set_busy("compare", "comparing methods…")
        try:
            runs: tuple[Run, ...] | str = tuple(await offload(lambda: self.session.comparison(index)))
        except PtpError as exc:
            runs = str(exc)
        finally:
            self.set_busy("compare", None)
        self.post_message(Compared(run, runs))

    def on_compared(self, message: Compared) -> None:
        self.comparing = None if self.comparing is message.run else self.comparing
        if isinstance(message.runs, str):
            self.notify(message.runs, title="comparison", severity="error")
        else:
            self.compared = (message.run, message.runs)
            self.changed()

    # -- events from the views ------------------------------------------------------------

    def on_data_table_row_highlighted(self, event: DataTable.RowHighlighted) -> None:
        table = event.data_table
        if table.id == "runs":
            self.current = self.query_one(RunsTable).index_at(event.cursor_row)
        elif isinstance(table, PagedTable) and table.index_at(event.cursor_row) < self.run_now.n_segments:
            self.segment = table.index_at(event.cursor_row)  # segments, compare (its last row: the total), what-if

    def on_paged_table_turn(self, event: PagedTable.Turn) -> None:
        if event.table.id == "runs":
            self.action_run(event.step)
        else:
            self.action_segment(event.step)

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        if event.data_table.id == "runs":
            self.query_one(SegmentsTable).focus()
        elif event.data_table.id == "segments":
            self.action_view("joints-view")

    def on_view_stale(self) -> None:
        self.changed()  # draws the view just mounted or resized (from 140x40 Browse shows the joints and plot)

    def on_tabbed_content_tab_activated(self) -> None:
        self.changed()  # the view shown syncs

    def on_what_if_panel_request(self, request: WhatIfPanel.Request) -> None:
        if self.run_now.robot is None:
            self.query_one(WhatIfPanel).show_error(f"what-if needs the robot: {self.run_now.note}")
            return
        self.query_one(WhatIfPanel).show_busy()
        self.replan_run(self.current, self.run_now, request.changes)

    # -- actions --------------------------------------------------------------------------

    def action_help(self) -> None:
        self.push_screen(HelpScreen())

    def action_view(self, view: str) -> None:
        """Show a view and focus inside it (a focus left in a hidden view would switch back to it)."""
        self.query_one(TabbedContent).active = view
        if view in FOCUS:
            self.query_one(FOCUS[view]).focus()
        else:
            next(w for w in self.query_one(f"#{view}", TabPane).query("*") if w.focusable).focus()

    def action_segment(self, step: int) -> None:
        if self.run_now.n_segments == 1:
            self.notify("this trajectory has one segment")
        self.segment = (self.segment + step) % self.run_now.n_segments

    def action_run(self, step: int) -> None:
        if len(self.session.runs) == 1:
            self.notify("one trajectory is open; o opens more")
        self.current = (self.current + step) % len(self.session.runs)

    def action_quantity(self, quantity: str) -> None:
        run = self.run_now
        if quantity == "torque" and not run.has_torque:
            why = f"{run.robot.name} has no dynamic model" if run.robot else f"the robot is unknown ({run.note})"
            self.notify(f"no joint torques to plot: {why}", title="t")
            return
        self.quantity = quantity
        self.action_view("plot-view")

    def action_zoom(self) -> None:
        """Zoom the plot to the chosen segment, or back out to the whole motion."""
        self.zoom = not self.zoom
        self.action_view("plot-view")

    def action_joint(self, step: int) -> None:
        """Cycle the plotted joint through all joints (None) and each joint in turn."""
        choices = [None, *range(len(self.run_now.trajectory.joint_names))]
        self.joint = choices[(choices.index(self.joint) + step) % len(choices)]
        self.action_view("plot-view")

    def action_reset(self) -> None:
        if self.run_now.original is None:
            self.notify("nothing to reset: the trajectory is as opened", title="r")
            return
        self.session.reset(self.current)
        self.changed()

    def action_save(self) -> None:
        run = self.run_now
        default = f"out/tui/{Path(run.source).stem}-{run.method}"
        self.push_screen(
            PathPrompt(f"Save {short_source(run.source)} {run.method} into the folder:", default, self._save),
            self._done,
        )

    def action_open(self) -> None:
        bot = self.run_now.robot
        on = f", planned on {bot.name}" if bot else ""
        prompt = PathPrompt(f"Open results (a folder) or waypoints (a file{on}):", "", self._open, degrees=True)
        self.push_screen(prompt, self._done)

    def _save(self, folder: str, degrees: bool = False) -> str:
        if not folder:
            raise PtpError("give a folder to save into")
        return f"wrote {self.session.save(self.current, folder)}"

    def _open(self, path: str, degrees: bool = False) -> str:
        """Open results (a folder) or plan a waypoint file (in degrees or rad) on the chosen run's robot with
        its settings; choose the first new run."""
        if not path:
            raise PtpError("give a results folder or a waypoint file")
        before, notes = len(self.session.runs), len(self.session.notes)
        if Path(path).is_dir():
            added = self.session.add_results(path)
            for note in self.session.notes[notes:]:
                self.notify(note, title="could not read", severity="warning", timeout=10)
        else:
            run = self.run_now
            if run.robot is None:
                raise PtpError(f"{path}: no robot to plan it on ({run.note}); start with `ptp tui {path} --robot R`")
            added = self.session.add_waypoints(
                path, run.robot, run.config, METHODS, run.accel, degrees, run.blend, run.tolerance, run.torque_safe,
                later=True,
            )
        self.current = before
        self.start_pending()
        more = f", {len(self.session.pending)} more planning" if self.session.pending else ""
        return f"opened {len(added)} trajectories from {path}{more}"

    def _done(self, message: str | None) -> None:
        if message:
            self.notify(message)
