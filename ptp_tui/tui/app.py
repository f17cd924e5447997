"""The ptp_tui terminal application: one App over a `Session`, keyboard-driven, 80x24 and up.

The app holds what is chosen (trajectory, segment, plot quantity and joint) and
tells each view to show it; the views format, the session plans.
"""

from __future__ import annotations

from pathlib import Path

from rich.text import Text
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.widgets import DataTable, Footer, Header, Static, TabbedContent, TabPane

from ptp_tui.api import METHODS
from ptp_tui.errors import PtpError
from ptp_tui.tui.plot import TrajectoryPlot, quantities
from ptp_tui.tui.screens import HelpScreen, PathPrompt
from ptp_tui.tui.session import Run, Session
from ptp_tui.tui.tables import CompareTable, JointsTable, RunsTable, SegmentsTable, short_source, verdict
from ptp_tui.tui.whatif import WhatIfPanel

VIEWS = ("browse", "joints-view", "plot-view", "compare-view", "whatif-view")
FOCUS = {"browse": "#segments", "joints-view": "#joints", "plot-view": "#plot", "compare-view": "#compare"}
SEGMENT = Binding.Group("Segment", compact=True)
RUN = Binding.Group("Run", compact=True)
PLOT = Binding.Group("Plot", compact=True)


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
        Binding("j", "joint(1)", "Joint"),
        Binding("J", "joint(-1)", "Joint", show=False),
        Binding("w", "view('whatif-view')", "What-if", show=False),
        Binding("r", "reset", "Reset", show=False),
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
        self.compared: tuple[Run, list[Run]] | None = None  # the last comparison and the run it is of
        self.shown_torque = False  # whether the footer offers the torque plot

    @property
    def run_now(self) -> Run:
        return self.session.runs[self.current]

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Offer the torque plot only for robots with a dynamic model."""
        if action == "quantity" and parameters == ("torque",):
            return self.run_now.has_torque
        return True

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

    # -- showing the chosen run and segment ---------------------------------------------

    def show_runs(self) -> None:
        """Refresh the runs table, then everything about the chosen run."""
        self.query_one(RunsTable).show(self.session.runs, self.current)
        self.show_run()

    def show_run(self) -> None:
        """Refresh the views of the chosen run (its segments, what-if form, comparison)."""
        run = self.run_now
        self.segment = min(self.segment, run.trajectory.n_segments - 1)
        self.sub_title = run.robot.name + (f" {run.config}" if run.config else "") if run.robot else ""
        if self.quantity not in quantities(run):
            self.quantity = "velocity"
        if self.joint is not None and self.joint >= len(run.trajectory.joint_names):
            self.joint = None
        self.query_one(SegmentsTable).show(run, self.segment)
        self.query_one(WhatIfPanel).show(run)
        if self.shown_torque != run.has_torque:  # the footer offers `t` only where torque can be plotted
            self.shown_torque = run.has_torque
            self.refresh_bindings()
        self.show_segment()

    def show_segment(self) -> None:
        """Refresh what depends on the chosen segment: context line, joints, plot, comparison."""
        run = self.run_now
        traj = run.trajectory
        k = self.segment
        self.query_one("#context", Static).update(
            Text.assemble(
                f"{short_source(run.source)} · {run.method}{' (what-if)' if run.original else ''} · "
                f"{traj.total_time:.4f} s · ",
                *verdict(run),
                f"segment {k + 1}/{traj.n_segments}: {traj.durations[k]:.4f} s",
            )
        )
        self.query_one(SegmentsTable).move_to(k)
        for table in self.query(JointsTable):
            table.show(run, k)
        for plot in self.query(TrajectoryPlot):
            plot.draw(run, k, self.quantity, self.joint)
        if self.query_one(TabbedContent).active == "compare-view":
            self.show_comparison()

    def show_comparison(self) -> None:
        """Compare the chosen run with the other methods (planned once per run, then kept)."""
        run = self.run_now
        if self.compared is None or self.compared[0] is not run:
            try:
                self.compared = (run, self.session.comparison(self.current))
            except PtpError as exc:
                self.notify(str(exc), title="comparison", severity="error")
                return
        self.query_one(CompareTable).show(self.compared[1], self.segment)

    # -- events from the views ------------------------------------------------------------

    def on_data_table_row_highlighted(self, event: DataTable.RowHighlighted) -> None:
        row = event.cursor_row
        if event.data_table.id == "runs" and row != self.current:
            self.current = row
            self.show_run()
        elif event.data_table.id in ("segments", "compare") and row != self.segment:
            if row < self.run_now.trajectory.n_segments:  # the comparison's last row is the total
                self.segment = row
                self.show_segment()

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        if event.data_table.id == "runs":
            self.query_one(SegmentsTable).focus()
        elif event.data_table.id == "segments":
            self.action_view("joints-view")

    def on_tabbed_content_tab_activated(self, event: TabbedContent.TabActivated) -> None:
        if event.pane.id == "compare-view":
            self.show_comparison()

    def on_what_if_panel_request(self, request: WhatIfPanel.Request) -> None:
        panel = self.query_one(WhatIfPanel)
        before = self.run_now
        try:
            after = self.session.change(self.current, **request.changes)
        except PtpError as exc:
            panel.show_error(str(exc))
            return
        if after is before:  # nothing changed (a field left as it was)
            panel.show_error("")
            return
        self.query_one(RunsTable).show(self.session.runs, self.current)
        self.show_run()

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
        self.segment = (self.segment + step) % self.run_now.trajectory.n_segments
        self.show_segment()

    def action_run(self, step: int) -> None:
        self.current = (self.current + step) % len(self.session.runs)
        self.query_one(RunsTable).move_to(self.current)
        self.show_run()

    def action_quantity(self, quantity: str) -> None:
        self.quantity = quantity
        self.action_view("plot-view")
        self.show_segment()

    def action_joint(self, step: int) -> None:
        """Cycle the plotted joint through all joints (None) and each joint in turn."""
        choices = [None, *range(len(self.run_now.trajectory.joint_names))]
        self.joint = choices[(choices.index(self.joint) + step) % len(choices)]
        self.action_view("plot-view")
        self.show_segment()

    def action_reset(self) -> None:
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
        self.push_screen(PathPrompt(f"Open results (a folder) or waypoints (a file{on}):", "", self._open), self._done)

    def _save(self, folder: str) -> str:
        if not folder:
            raise PtpError("give a folder to save into")
        return f"wrote {self.session.save(self.current, folder)}"

    def _open(self, path: str) -> str:
        """Open results (a folder) or plan a waypoint file on the chosen run's robot; choose the first new run."""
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
                path, run.robot, run.config, METHODS, run.accel, blend=run.blend, zone=run.zone
            )
        self.current = before
        self.show_runs()
        return f"opened {len(added)} trajectories from {path}"

    def _done(self, message: str | None) -> None:
        if message:
            self.notify(message)
