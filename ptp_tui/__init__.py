"""ptp_tui: jerk-limited point-to-point trajectories for industrial robots, under joint limits.

The names below load lazily, so that `ptp --help` and the CLI start fast.
"""

from importlib import import_module
from typing import Any

__version__ = "0.2.0"  # as in pyproject.toml

_EXPORTS = {
    "load_robot": "ptp_tui.robot_folder",
    "read_waypoints": "ptp_tui.waypoints",
    "segment_limits": "ptp_tui.limits",
    "plan": "ptp_tui.planner",
    "plan_robot": "ptp_tui.api",
    "plan_checked": "ptp_tui.api",
    "CheckedPlan": "ptp_tui.api",
    "PlanOptions": "ptp_tui.options",
    "SegmentLimits": "ptp_tui.planner",
    "trajectory_summary": "ptp_tui.api",
    "samples_frame": "ptp_tui.results",
    "segments_frame": "ptp_tui.results",
    "trajectory_from_segments": "ptp_tui.results",
    "PtpError": "ptp_tui.errors",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    if name in _EXPORTS:
        return getattr(import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'ptp_tui' has no attribute {name!r}")
