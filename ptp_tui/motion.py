"""What every planned trajectory offers (point-to-point `planner.Trajectory` and continuous ones alike).

Verification, sampling, the parquet writer and the API take a `Motion`, not one class: the
members below are all they may use without asking which method planned it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from ptp_tui.planner import SegmentLimits, State


@runtime_checkable
class Motion(Protocol):
    """A planned joint motion through waypoints: exact, evaluable at any time, in SI units."""

    joint_names: tuple[str, ...]
    waypoints: np.ndarray  # (n_points, n_joints)
    method: str
    limits: SegmentLimits  # the limits each segment was planned against

    @property
    def blend(self) -> str | None:
        """How the waypoints are passed in motion ("through" or "zone"); None where the motion stops at each."""
        ...

    @property
    def n_segments(self) -> int: ...

    @property
    def durations(self) -> np.ndarray: ...

    @property
    def start_times(self) -> np.ndarray: ...

    @property
    def total_time(self) -> float: ...

    @property
    def waypoint_times(self) -> np.ndarray: ...

    @property
    def phase_times(self) -> np.ndarray: ...

    def segment_at(self, t: np.ndarray) -> np.ndarray: ...

    def evaluate(self, t: np.ndarray) -> State: ...

    def sample_times(self, rate: float) -> np.ndarray: ...
