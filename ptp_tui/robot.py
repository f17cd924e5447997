"""The robot in one import: its types (robot_types.py) and `load_robot`, which reads a robot folder
(robot_folder.py). The readers import the types from robot_types.py, so no two of these modules import each other.
"""

from ptp_tui.robot_folder import load_robot
from ptp_tui.robot_types import LINEAR_UNITS, Joint, LockedJoint, Payload, Robot, TabulatedLimits, inertia_problem

__all__ = ["LINEAR_UNITS", "Joint", "LockedJoint", "Payload", "Robot", "TabulatedLimits", "inertia_problem", "load_robot"]
