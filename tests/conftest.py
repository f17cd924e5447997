"""Shared test set-up: hypothesis profiles (bounded in CI, larger on request) and common fixtures."""

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
TABLE6 = ROOT / "jobs" / "table6.csv"
os.environ["PTP_CONFIG"] = os.devnull  # no ptp.toml of the user's or a project's changes what the tests see

# PTP_EXAMPLES raises the number of hypothesis examples, e.g. PTP_EXAMPLES=2000 for a long run.
settings.register_profile(
    "ptp",
    max_examples=int(os.environ.get("PTP_EXAMPLES", "60")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=os.environ.get("CI") == "true",
)
settings.load_profile("ptp")


@pytest.fixture(scope="session")
def paper6():
    from ptp_tui.robot import load_robot

    return load_robot("paper6")


@pytest.fixture(scope="session")
def table6(paper6):
    """The paper's Table 6 waypoints, radians, (9, 6)."""
    from ptp_tui.waypoints import read_waypoints

    return read_waypoints(TABLE6, paper6.joint_names, paper6.position_limits).positions
