"""Continuous motion: trajectories that do not stop at intermediate waypoints (the paper's Fig. 4).

Robot-free, like `ptp_tui.planner`: `motion` holds the exact constant-jerk segment motions
and the trajectory made of them, `usage` the torque look at candidate motions, `through` the search for the states each waypoint is
passed with, `zone` corner rounding within a tolerance and `plan` the choice between them.
The robot's rated torque is brought in from above (`ptp_tui.torque_safe.plan_on_robot`).
"""

from ptp_tui.continuous.motion import ContinuousTrajectory, Motions
from ptp_tui.continuous.plan import BLENDS, plan_continuous
from ptp_tui.continuous.through import MARGIN
from ptp_tui.continuous.usage import CLEAR
from ptp_tui.continuous.zone import Zone, parse_zone

__all__ = ["BLENDS", "CLEAR", "MARGIN", "ContinuousTrajectory", "Motions", "Zone", "parse_zone", "plan_continuous"]
