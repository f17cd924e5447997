"""`ptp plot`: one quantity of a written trajectory against time, per joint, with its limits drawn and the
waypoints marked, as PNG and SVG (matplotlib, the field's plotting library, on its Agg canvas: no display)."""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ptp_tui.errors import PtpError
from ptp_tui.export.grid import QUANTITIES as MOTION, evaluate_at, unit, unit_scale
from ptp_tui.export.written import Written
from ptp_tui.planner import limit_envelope

QUANTITIES = (*MOTION, "torque")
# Okabe and Ito's colour-blind-safe palette, its darkest six first (the yellow is too light on white).
COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442")
SIZE = (10.0, 5.0)  # inches; at DPI a 1500 x 750 pixel PNG
DPI = 150
POINTS = 4000  # grid points along the motion, on top of every phase boundary


def check_plot(item: Written, quantity: str, joints: list[str] | None) -> list[int]:
    """The indices of the joints to draw; refuse an unknown quantity or joint, or torque without a model."""
    if quantity not in QUANTITIES:
        raise PtpError(f"--quantity {quantity!r} is unknown; expected one of {', '.join(QUANTITIES)}")
    if quantity == "torque" and not item.robot.has_dynamics:
        raise PtpError(f"--quantity torque: robot {item.robot.name} has no dynamic model (tabulated limits only)")
    names = item.trajectory.joint_names
    unknown = [j for j in joints or [] if j not in names]
    if unknown:
        raise PtpError(f"--joint {unknown[0]}: {item.source} has joints {', '.join(names)}")
    return [names.index(j) for j in joints] if joints else list(range(len(names)))


def figure(item: Written, quantity: str, joints: list[int], degrees: bool) -> Figure:
    """The plot of `quantity` for the `joints` of `item`, legend to the right of the axes."""
    traj, robot = item.trajectory, item.robot
    t = traj.sample_times(POINTS / max(traj.total_time, 1e-9))
    values, limits, label = _series(item, quantity, t, degrees)
    fig = Figure(figsize=SIZE, dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    at_waypoints = np.searchsorted(t, traj.waypoint_times).clip(max=len(t) - 1)
    for j in joints:
        colour = COLOURS[j % len(COLOURS)]  # by joint, so a joint keeps its colour in every plot
        ax.plot(t, values[:, j], color=colour, linewidth=1.4, label=robot.joint_names[j])
        ax.plot(t[at_waypoints], values[at_waypoints, j], "o", color=colour, markersize=3.5)
        if limits is not None:
            lt, low, high = limits
            ax.step(lt, high[:, j], where="post", color=colour, linewidth=0.8, linestyle="--", alpha=0.7)
            ax.step(lt, low[:, j], where="post", color=colour, linewidth=0.8, linestyle="--", alpha=0.7)
    for k, w in enumerate(traj.waypoint_times):
        ax.axvline(w, color="0.6", linewidth=0.6, linestyle=":")
        ax.annotate("start" if k == 0 else f"WP{k}", (w, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(2, 2), textcoords="offset points", fontsize=7, color="0.35")
    ax.set_xlabel("time (s)")
    ax.set_ylabel(label)
    ax.set_xlim(0.0, max(traj.total_time, 1e-9))
    ax.set_title(f"{quantity} of {item.source} ({item.method}), limits dashed", fontsize=10, pad=14)
    ax.grid(True, linewidth=0.3, alpha=0.5)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
    return fig


def _series(item: Written, quantity: str, t: np.ndarray, degrees: bool) -> tuple:
    """The values (n_t, n_joints), the limits as (step times, low, high) or None, and the axis label."""
    traj, robot = item.trajectory, item.robot
    samples = evaluate_at(item, t) if quantity == "torque" else None
    if samples is not None:
        rated = np.array([np.inf if j.rated_torque is None else j.rated_torque for j in robot.joints])
        return samples.torque, _steady(traj.total_time, -rated, rated), "joint torque (N m), rated dashed"
    order = MOTION.index(quantity)
    state = traj.evaluate(t)
    scale = unit_scale(robot.prismatic, degrees)
    values = (state.q, state.qd, state.qdd, state.qddd)[order] * scale
    units = sorted({unit(p, degrees, order) for p in robot.prismatic})
    label = f"{quantity} ({', '.join(units)})"
    if order == 0:
        low, high = robot.position_limits
        return values, _steady(traj.total_time, low * scale, high * scale), label
    if traj.n_segments == 0:
        return values, None, label
    bound = limit_envelope(traj).quantities()[order - 1] * scale  # uneven profiles: the larger half's
    edges = traj.waypoint_times
    return values, (edges, -_last_again(bound), _last_again(bound)), label


def _steady(total: float, low: np.ndarray, high: np.ndarray) -> tuple:
    """Limits that hold along the whole motion, as two steps; infinite ones are not drawn."""
    return np.array([0.0, total]), np.vstack([_finite(low)] * 2), np.vstack([_finite(high)] * 2)


def _finite(x: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(x), x, np.nan)


def _last_again(per_segment: np.ndarray) -> np.ndarray:
    """Per-segment limits with the last row repeated, for a step plot over the waypoint times."""
    return np.vstack([per_segment, per_segment[-1:]])
