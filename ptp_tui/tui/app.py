"""The ptp_tui terminal application: one App over a `Session`, keyboard-driven, 80x24 and up.

The app holds what is chosen (trajectory, segment, plot quantity and joint) and
tells each view to show it; the views format, the session plans.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from rich.text import Text
from textual import work
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widget import Widget
from textual.widgets import DataTable, Footer, Header, Static, TabbedContent, TabPane

from ptp_tui.api import METHODS
from ptp_tui.errors import PtpError
from ptp_tui.tui.plot import TrajectoryPlot, quantities
from ptp_tui.tui.screens import HelpScreen, PathPrompt
from ptp_tui.tui.offload import offload
from ptp_tui.tui.session import Run, Session, replan
from ptp_tui.tui.tables import (
    CompareTable, JointsTable, PagedTable, RunsTable, SegmentsTable, short_source, verdict,
)
from ptp_tui.tui.whatif import WhatIfPanel

VIEWS = ("browse", "joints-view", "plot-view", "compare-view", "whatif-view")
FOCUS = {"browse": "#segments", "joints-view": "#joints", "plot-view": "#plot", "compare-view": "#compare"}
SEGMENT = Binding.Group("Segment", compact=True)
RUN = Binding.Group("Run", compact=True)
PLOT = Binding.Group("Plot", compact=True)


def shown(widget: Widget) -> bool:
    """Whether `widget` is on screen (the views not shown have no area)."""
    return widget.region.area > 0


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

    def __init__(self, session: Session) -> None:
        super().__init__()
        self.session = session
        self.current = 0  # index of the chosen run
        self.segment = 0  # index of the chosen segment of that run
        self.quantity = "velocity"
        self.joint: int | None = None  # None: every joint
        self.zoom = False  # the plot shows the chosen segment only
        self.compared: tuple[Run, list[Run]] | None = None  # the last comparison and the run it is of
        self.busy: dict[str, str] = {}  # what the workers are doing now, by worker group

    @property
    def run_now(self) -> Run:
        return self.session.runs[self.current]

    def compose(self) -> ComposeResult:
        yield Header()
        yield Static(id="context")
        with TabbedContent(initial="browse"):
            with TabPane("1 Browse", id="browse"):
                with Horizontal(id="browse-top"):
                    with Vertical(id="browse-tables"):
                        yield RunsTable()
                        yield SegmentsTable()
                    yield JointsTable(id="browse-joints", classes="wide-only")
                yield TrajectoryPlot(id="browse-plot", classes="wide-only")
            with TabPane("2 Joints", id="joints-view"):
                yield JointsTable(id="joints")
            with TabPane("3 Plot", id="plot-view"):
                yield TrajectoryPlot(id="plot")
            with TabPane("4 Compare", id="compare-view"):
                yield CompareTable()
            with TabPane("5 What-if", id="whatif-view"):
                yield WhatIfPanel()
        yield Footer()

    def on_mount(self) -> None:
        self.show_runs()
        for note in self.session.notes:
            self.notify(note, title="could not read", severity="warning", timeout=10)
        self.query_one(RunsTable).focus()
        self.start_pending()

    # -- workers: planning and verification never block a key -------------------------------

    def set_busy(self, group: str, doing: str | None) -> None:
        """Show (or, with None, clear) what a worker group is doing, in the context line."""
        if doing:
            self.busy[group] = doing
        else:
            self.busy.pop(group, None)
        if self.query("#context"):  # gone when a worker ends while the app closes
            self.show_context()

    def start_pending(self) -> None:
        """Plan the first of the methods left for later, unless that is under way."""
        if self.session.pending and "pending" not in self.busy:
            plan = self.session.pending[0]
            self.set_busy("pending", f"planning {plan.args[3]}…")
            self.plan_pending(plan)

    @work(group="pending")
    async def plan_pending(self, plan: Callable[[], Run]) -> None:
        """Plan one pending method in a child process, add the run, then start the next."""
        try:
            run: Run | str = await offload(plan)
        except PtpError as exc:
            run = str(exc)
        self.session.pending.pop(0)
        self.set_busy("pending", None)
        if isinstance(run, str):
            self.notify(run, title="could not plan", severity="error", timeout=10)
        else:
            self.session.runs.append(run)
            self.query_one(RunsTable).grow(self.session.runs)
        self.start_pending()

    @work(exclusive=True, group="verify")
    async def verify_run(self, run: Run) -> None:
        """Verify `run` in a child process (seconds on a long motion); choosing another run cancels it."""
        try:
            checked = await offload(lambda: run.checked)
        except PtpError as exc:
            checked = (None, str(exc))
        run.keep_check(checked)
        if run is self.run_now:  # only what shows the verdict: the context line and the joints' torque use
            self.show_context()
            for table in filter(shown, self.query(JointsTable)):
                table.show(run, self.segment)

    @work(exclusive=True, group="replan")
    async def replan_run(self, index: int, run: Run, changes: dict) -> None:
        """Re-plan run `index` with the what-if `changes` in a child process; a newer request cancels this one."""
        self.set_busy("replan", "re-planning…")
        panel = self.query_one(WhatIfPanel)
        try:
            new = await offload(lambda: replan(run, **changes))
        except PtpError as exc:
            panel.show(self.run_now)  # the form back to the run's own values
            panel.show_error(str(exc))
            return
        finally:
            self.set_busy("replan", None)
        if self.session.runs[index] is run:  # not replaced meanwhile
            self.session.runs[index] = self.session.adopt(run, new)
            self.query_one(RunsTable).show(self.session.runs, self.current)
            self.show_run()

    @work(exclusive=True, group="compare")
    async def compare(self, index: int, run: Run) -> None:
        """Plan the other methods of run `index` for the comparison view, in a child process."""
        self.set_busy("compare", "comparing methods…")
        try:
            runs = await offload(lambda: self.session.comparison(index))
        except PtpError as exc:
            self.notify(str(exc), title="comparison", severity="error")
            return
        finally:
            self.set_busy("compare", None)
        if run is self.run_now:
            self.compared = (run, runs)
            self.query_one(CompareTable).show(runs, self.segment)

    # -- showing the chosen run and segment ---------------------------------------------

    def show_runs(self) -> None:
        """Refresh the runs table, then everything about the chosen run."""
        self.query_one(RunsTable).show(self.session.runs, self.current)
        self.show_run()

    def show_run(self) -> None:
        """Refresh the views of the chosen run (its segments, what-if form, comparison)."""
        run = self.run_now
        if not self.readable(run, tell=True):
            return
        self.segment = min(self.segment, run.n_segments - 1)
        self.sub_title = run.robot.name + (f" {run.config}" if run.config else "") if run.robot else ""
        if self.quantity not in quantities(run):
            self.quantity = "velocity"
        if self.joint is not None and self.joint >= len(run.trajectory.joint_names):
            self.joint = None
        self.query_one(SegmentsTable).show(run, self.segment)
        self.query_one(WhatIfPanel).show(run)
        if not run.is_checked:
            self.verify_run(run)
        self.show_segment()

    def readable(self, run: Run, tell: bool = False) -> bool:
        """Whether `run`'s trajectory can be read (written results are read when first shown); `tell` says why not."""
        try:
            run.trajectory
        except PtpError as exc:
            if tell:
                self.notify(str(exc), title="could not read", severity="error", timeout=10)
            return False
        return True

    def show_segment(self) -> None:
        """Refresh what depends on the chosen segment: context line, joints, plot, comparison."""
        run = self.run_now
        if not self.readable(run):
            return
        k = self.segment
        self.show_context()
        self.query_one(SegmentsTable).go(k)
        for table in filter(shown, self.query(JointsTable)):  # a hidden view is drawn when it is shown
            table.show(run, k)
        for plot in filter(shown, self.query(TrajectoryPlot)):
            plot.draw(run, k, self.quantity, self.joint, self.zoom)
        if self.query_one(TabbedContent).active == "compare-view":
            self.show_comparison()

    def show_context(self) -> None:
        """The context line: the run, its verdict, the chosen segment, then its source and what is running
        (it wraps onto a second line on a narrow terminal rather than lose the failing segment)."""
        run = self.run_now
        if not self.readable(run):
            return
        k = self.segment
        busy = [(f" · {doing}", "italic yellow") for doing in self.busy.values() if doing]
        self.query_one("#context", Static).update(
            Text.assemble(
                f"{run.method}{' (what-if)' if run.original else ''} · {run.total_time:.4f} s · ",
                *verdict(run),
                f"segment {k + 1}/{run.n_segments}: {run.trajectory.durations[k]:.4f} s · {short_source(run.source)}",
                *busy,
            )
        )

    def show_comparison(self) -> None:
        """Compare the chosen run with the other methods (planned once per run in a worker, then kept)."""
        run = self.run_now
        if self.compared is None or self.compared[0] is not run:
            self.query_one(CompareTable).clear()
            self.compare(self.current, run)
            return
        self.query_one(CompareTable).show(self.compared[1], self.segment)

    # -- events from the views ------------------------------------------------------------

    def on_data_table_row_highlighted(self, event: DataTable.RowHighlighted) -> None:
        row = event.cursor_row
        if event.data_table.id == "runs":
            if self.query_one(RunsTable).index_at(row) != self.current:
                self.current = self.query_one(RunsTable).index_at(row)
                self.show_run()
        elif event.data_table.id == "segments":
            if self.query_one(SegmentsTable).index_at(row) != self.segment:
                self.segment = self.query_one(SegmentsTable).index_at(row)
                self.show_segment()
        elif event.data_table.id == "compare" and row != self.segment:
            if row < self.run_now.n_segments:  # the comparison's last row is the total
                self.segment = row
                self.show_segment()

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

    def on_tabbed_content_tab_activated(self, event: TabbedContent.TabActivated) -> None:
        self.call_after_refresh(self.show_segment)  # once laid out, the view's tables and plots are shown
        if event.pane.id == "whatif-view":
            self.call_after_refresh(lambda: self.query_one(WhatIfPanel).show(self.run_now))

    def on_resize(self) -> None:
        self.call_after_refresh(self.show_segment)  # from 140x40 Browse shows the joints and the plot too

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
        self.show_segment()

    def action_run(self, step: int) -> None:
        if len(self.session.runs) == 1:
            self.notify("one trajectory is open; o opens more")
        self.current = (self.current + step) % len(self.session.runs)
        self.query_one(RunsTable).go(self.session.runs, self.current)
        self.show_run()

    def action_quantity(self, quantity: str) -> None:
        run = self.run_now
        if quantity == "torque" and not run.has_torque:
            why = f"{run.robot.name} has no dynamic model" if run.robot else f"the robot is unknown ({run.note})"
            self.notify(f"no joint torques to plot: {why}", title="t")
            return
        self.quantity = quantity
        self.action_view("plot-view")
        self.show_segment()

    def action_zoom(self) -> None:
        """Zoom the plot to the chosen segment, or back out to the whole motion."""
        self.zoom = not self.zoom
        self.action_view("plot-view")
        self.show_segment()

    def action_joint(self, step: int) -> None:
        """Cycle the plotted joint through all joints (None) and each joint in turn."""
        choices = [None, *range(len(self.run_now.trajectory.joint_names))]
        self.joint = choices[(choices.index(self.joint) + step) % len(choices)]
        self.action_view("plot-view")
        self.show_segment()

    def action_reset(self) -> None:
        if self.run_now.original is None:
            self.notify("nothing to reset: the trajectory is as opened", title="r")
            return
        self.session.reset(self.current)
        self.show_runs()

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
        self.show_runs()
        self.start_pending()
        more = f", {len(self.session.pending)} more planning" if self.session.pending else ""
        return f"opened {len(added)} trajectories from {path}{more}"

    def _done(self, message: str | None) -> None:
        if message:
            self.notify(message)
