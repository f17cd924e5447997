"""The Joints view's table (also on the wide Browse view): every joint of the chosen segment."""

from __future__ import annotations

from typing import Hashable

from rich.text import Text

from ptp_tui.tui.tables import Table, factor, limit, number, use
from ptp_tui.tui.view import Chosen, View
from ptp_tui.verify import VerifyReport

MAX_JOINT = "bold cyan"


class JointsTable(View, Table):
    """One row per joint of the chosen segment: displacement, the limits planned against, then DSF and the
    scale factors (point-to-point) or the passing velocity, acceleration and deviation at the segment's end
    (continuous), and the positions; with a dynamic model the peak torque over rated torque comes right after
    the joint, so it stays in sight on a narrow terminal."""

    POINT_TO_POINT = ("joint", "Δq rad", "DSF", "v lim", "a lim", "j lim", "VSF", "ASF", "JSF")
    UNEVEN = ("joint", "Δq rad", "DSF", "v lim", "a lim", "brake a", "j lim", "VSF", "ASF", "JSF")  # --torque-fastest
    CONTINUOUS = ("joint", "Δq rad", "v lim", "a lim", "j lim", "end q'", "end q''", "end dev")
    TORQUE = ("τ/rated",)
    POSITIONS = ("q0 rad", "q1 rad")

    def __init__(self, id: str, classes: str | None = None) -> None:
        super().__init__(*self.POINT_TO_POINT, *self.POSITIONS, id=id, classes=classes)

    def key(self, chosen: Chosen) -> Hashable:
        return chosen.run, chosen.segment, chosen.checked  # the torque column waits for the verification

    def draw(self, chosen: Chosen) -> None:
        run, k = chosen.run, chosen.segment
        traj = run.trajectory
        report = run.verification if chosen.checked else None
        torque = run.has_torque
        braking = None if run.continuous else traj.braking  # the braking halves' own limits (uneven profiles)
        head = self.CONTINUOUS if run.continuous else self.POINT_TO_POINT if braking is None else self.UNEVEN
        self.set_columns((head[0], *(self.TORQUE if torque else ()), *head[1:], *self.POSITIONS))
        lim = traj.limits
        rows = []
        for i, name in enumerate(traj.joint_names):
            brake = [] if braking is None else [limit(braking.acceleration[k, i])]
            limits = [limit(lim.velocity[k, i]), limit(lim.acceleration[k, i]), *brake, limit(lim.jerk[k, i])]
            if run.continuous:
                end = traj.passing
                middle = [
                    number(traj.displacement[k, i]), *limits, number(end.qd[k + 1, i], 3),
                    number(end.qdd[k + 1, i], 2), number(traj.deviation[k + 1, i], 6),
                ]
                label = Text(name)
            else:
                middle = [
                    number(traj.displacement[k, i]), number(traj.dsf[k, i], 3), *limits,
                    factor(traj.vsf[k, i]), factor(traj.asf[k, i]), factor(traj.jsf[k, i]),
                ]
                label = Text(name, style=MAX_JOINT if i == traj.max_joint[k] else "")
            tau = [_torque_use(report, k, i)] if torque else []
            rows.append([label, *tau, *middle, number(traj.waypoints[k, i]), number(traj.waypoints[k + 1, i])])
        self.fill(rows, self.cursor_row)


def _torque_use(report: VerifyReport | None, segment: int, joint: int) -> Text:
    """The joint's peak torque over rated torque in the segment; "…" while verification runs."""
    if report is None or "torque" not in report.quantities:
        return Text("…", justify="right")
    return use(report.utilisation[report.row("torque"), segment, joint])
