"""The through search's shortcuts change no bit: a line-search trial that skips one of its segments (its lower
bound already reaches the best time) picks exactly what the full trial picks, on random paths of bundled
robots and the 7-joint test arm, with and without the torque check."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ptp_tui.continuous.through as through
from ptp_tui.api import plan_robot
from test_through_optimum import EXAMPLES, ROBOTS, config_of, mixed_paths


def arrays(traj) -> list[np.ndarray]:
    m = traj.motions
    return [traj.waypoint_times, m.start, m.duration, m.p0, m.v0, m.a0, m.t, m.j]


def full_trials(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every trial solves both of its segments (the search as it was before the shortcut)."""
    original = through.PassingSearch.trial

    def trial(self, k, i, q, v, a, beat=np.inf, floors=(0.0, 0.0)):
        return original(self, k, i, q, v, a)

    monkeypatch.setattr(through.PassingSearch, "trial", trial)


@pytest.mark.parametrize("name", sorted(ROBOTS))
@settings(max_examples=max(3, EXAMPLES // 10), deadline=None)
@given(data=st.data())
def test_skipping_hopeless_second_segments_changes_no_bit(name, data):
    robot = ROBOTS[name]
    waypoints = data.draw(mixed_paths(robot, 5))
    fast = plan_robot(robot, waypoints, "continuous", config_of(robot))
    with pytest.MonkeyPatch.context() as patch:
        full_trials(patch)
        slow = plan_robot(robot, waypoints, "continuous", config_of(robot))
    for a, b in zip(arrays(fast), arrays(slow)):
        assert np.array_equal(a, b)


def test_table6_is_the_same_with_full_trials(paper6, table6, monkeypatch):
    fast = plan_robot(paper6, table6, "continuous", "C")
    full_trials(monkeypatch)
    slow = plan_robot(paper6, table6, "continuous", "C")
    assert all(np.array_equal(a, b) for a, b in zip(arrays(fast), arrays(slow)))
