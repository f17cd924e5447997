"""The summaries the terminal tables, `--json` and the TUI show: of a plan per segment, of the methods' times
side by side, of a robot's limits and of what torque-safe slowing changed.

Plain frozen dataclasses of Python numbers and names (no numpy), built in api.py and torque_safe.py; `json()`
gives each as the JSON document `ptp plan --json` or `ptp limits --json` prints.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class SegmentRow:
    """One point-to-point segment: its timing, max-displacement joint, operational factors, the limits of that
    joint it was planned at and, per reached limit (v, a, j), the joint that sets it."""

    segment: int  # counted from 1
    start_time: float
    duration: float
    max_joint: str | None  # None: no joint moves
    displacement: float
    vsf_o: float
    asf_o: float
    jsf_o: float
    planned_velocity: float
    planned_acceleration: float
    planned_jerk: float
    limited_by: dict[str, str]  # "v", "a", "j" -> joint name


@dataclass(frozen=True)
class ContinuousSegmentRow:
    """One continuous segment: its timing and, per joint, how it passes the waypoint it ends on."""

    segment: int
    start_time: float
    duration: float
    displacement: float  # the largest joint's
    end_velocity: dict[str, float]  # joint name -> velocity there
    end_acceleration: dict[str, float]
    end_deviation: dict[str, float]  # joint name -> deviation left there (zone blending)


@dataclass(frozen=True)
class TrajectorySummary:
    """One method's plan: its total time and a row per segment (all, or those picked for a terminal table)."""

    source: str
    method: str
    blend: str | None  # continuous plans only
    total_time: float
    n_segments: int
    segments: tuple[SegmentRow, ...] | tuple[ContinuousSegmentRow, ...]

    def json(self) -> dict[str, Any]:
        """As `ptp plan --json` prints it (no blend key for a point-to-point plan)."""
        head: dict[str, Any] = {"source": self.source, "method": self.method}
        if self.blend is not None:
            head["blend"] = self.blend
        rows = list(map(vars, self.segments))  # each row's own fields, read only by the encoder
        return {**head, "total_time": self.total_time, "n_segments": self.n_segments, "segments": rows}


@dataclass(frozen=True)
class SegmentTimes:
    """One segment's time under every method compared, and each over the first method's (None if that is 0)."""

    segment: int
    times: dict[str, float]
    ratios: dict[str, float | None]


@dataclass(frozen=True)
class Comparison:
    """The methods' times side by side, per segment and in total, with the ratios to the first method."""

    methods: tuple[str, ...]
    segments: tuple[SegmentTimes, ...]
    total: dict[str, float]
    total_ratio: dict[str, float | None]

    def json(self) -> dict[str, Any]:
        """As `ptp plan --json` prints it: each segment's ratios under "ratio_to_<first method>"."""
        key = "ratio_to_" + self.methods[0]
        rows = [{"segment": s.segment, "times": s.times, key: s.ratios} for s in self.segments]
        return {"methods": list(self.methods), "segments": rows, "total": self.total, "total_ratio": self.total_ratio}


@dataclass(frozen=True)
class TabulatedJointLimits:
    """A joint's limits in one named configuration of a tabulated robot."""

    name: str
    rated_torque: float | None
    max_velocity: float
    max_acceleration: float
    max_jerk: float


@dataclass(frozen=True)
class JointLimits:
    """A joint of a dynamic robot at one configuration: the quantities of the paper's Tables 2 to 5."""

    name: str
    prismatic: bool
    inertia: float  # B_ii
    gravity_torque: float
    rated_torque: float
    margin_torque: float
    max_velocity: float
    max_acceleration: float | None  # None where no limit exists (NaN)
    max_acceleration_alone: float | None
    max_jerk: float | None
    holds: bool  # rated torque holds the joint against gravity there
    from_urdf: tuple[str, ...]  # the sheet keys taken from the URDF's <limit>
    problem: str | None  # why it cannot hold itself, if it cannot


@dataclass(frozen=True)
class TabulatedConfiguration:
    """One named configuration of a tabulated robot."""

    name: str
    joints: tuple[TabulatedJointLimits, ...]


@dataclass(frozen=True)
class DynamicConfiguration:
    """One configuration q of a dynamic robot (home, or an --at)."""

    name: str
    q: tuple[float, ...]
    joints: tuple[JointLimits, ...]


@dataclass(frozen=True)
class LimitsSummary:
    """Every joint's limits, as `ptp limits` shows them: per named configuration (tabulated) or per q (dynamic)."""

    robot: str
    torque_margin: float
    accel_time: float
    kind: str  # "tabulated" or "dynamic"
    configurations: tuple[TabulatedConfiguration, ...] | tuple[DynamicConfiguration, ...]

    def json(self) -> dict[str, Any]:
        """As `ptp limits --json` prints it."""
        return asdict(self)


@dataclass(frozen=True)
class SlowedSegment:
    """A segment torque-safe slowing changed, by the factors of its velocity, acceleration and jerk."""

    segment: int  # counted from 1
    velocity_factor: float
    acceleration_factor: float
    jerk_factor: float


@dataclass(frozen=True)
class TorqueChange:
    """What a torque mode made of one method's plan: its time before and after (fields first in the JSON)."""

    method: str
    time_before: float
    time_after: float

    def json(self) -> dict[str, Any]:
        """As `ptp plan --json` prints it under the mode's key."""
        return asdict(self)


@dataclass(frozen=True)
class TorqueSafeSummary(TorqueChange):
    """What `--torque-safe` changed in one method's plan: its time before and after and every slowed segment."""

    time_cost: float
    slowed: tuple[SlowedSegment, ...]


@dataclass(frozen=True)
class FastSegment:
    """A segment planned as fast as rated torque allows: its factors on the margin-free bounds and its
    max-displacement joint's bounds in each half (the velocity and jerk are both halves')."""

    segment: int  # counted from 1
    velocity_factor: float
    speeding_factor: float  # on the accelerating half's acceleration bound
    braking_factor: float  # on the braking half's
    joint: str | None  # the max-displacement joint (None: no joint moves)
    velocity: float
    speeding_acceleration: float
    braking_acceleration: float
    jerk: float


@dataclass(frozen=True)
class TorqueFastestSummary(TorqueChange):
    """What `--torque-fastest` made of one method's plan: the paper's time, its own, and its bounds per segment."""

    segments: tuple[FastSegment, ...]
