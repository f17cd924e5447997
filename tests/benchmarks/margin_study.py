"""Was the paper's fixed 20 % torque margin right? Random waypoint sets on the bundled real robots.

The paper (Sec. IV.B) plans acceleration on rated torque minus a fixed margin h (20 %)
minus gravity, and leaves the margin for the Coriolis, centrifugal and friction torques
it does not compute. Here every segment of every plan is verified with the full inverse
dynamics (RNEA + the drive sheet's friction) and its peak torque utilisation u (the
largest |torque| / rated torque of any joint at any instant of the segment) is sorted:

- margin too small: u > 1, the motion needs more than rated torque;
- margin too large: u < 0.9, more than half of a 20 % margin was never used, on any joint;
- about right: in between.

Then `--torque-safe` repairs the plans; the time that costs and the mean total time of
the repaired plans are reported. The same seed draws the same waypoint sets, so runs
with different `--margin` compare the same motions.

    python tests/benchmarks/margin_study.py [--sets 200] [--waypoints 6] [--seed 11] [--margin H]
                                           [--robots puma560 ur5e] [--json PATH]
"""

from __future__ import annotations

import argparse
from collections import Counter
from dataclasses import replace

import numpy as np

from benchlib import report
from ptp_tui.errors import PtpError
from ptp_tui.limits import segment_limits
from ptp_tui.planner import plan
from ptp_tui.robot import load_robot
from ptp_tui.torque_safe import torque_safe
from ptp_tui.verify import verify

ROBOTS = ("puma560", "ur5e")
MODES = ("paper", "coupled")
TOO_LARGE = 0.9  # peak utilisation below this: more than half of a 20 % margin unused
SPAN = 3.0  # rad: waypoints are uniform within the position limits, clipped to +-SPAN


def study(name: str, accel: str, sets: int, n_points: int, seed: int, margin: float | None) -> dict:
    """One robot and acceleration mode: peak torque use of every segment, and what torque-safe costs."""
    robot = load_robot(name)
    if margin is not None:
        robot = replace(robot, torque_margin=margin)
    rng = np.random.default_rng(seed)
    low, high = (np.clip(x, -SPAN, SPAN) for x in robot.position_limits)
    peaks, over_joints, costs, times, refused = [], Counter(), [], [], 0
    for _ in range(sets):
        wp = low + rng.uniform(size=(n_points, robot.n_joints)) * (high - low)
        try:
            limits = segment_limits(robot, wp, None, accel)
        except PtpError:  # a joint cannot hold itself at a waypoint: not a plan at all
            refused += 1
            continue
        traj = plan(wp, limits, robot.joint_names)
        report_ = verify(traj, robot, limits)
        use = report_.utilisation[report_.row("torque")]  # (n_segments, n_joints)
        peaks.extend(use.max(axis=1))
        over_joints.update(robot.joint_names[j] for j in np.flatnonzero((use > 1.0 + report_.tolerance).any(axis=0)))
        safe = torque_safe(robot, traj, limits)
        costs.append(safe.time_cost / safe.time_before)
        times.append(safe.trajectory.total_time)
    u = np.array(peaks)
    costs_ = np.array(costs)
    worst = ", ".join(f"{j} {n}" for j, n in over_joints.most_common(3)) or "-"
    return {
        "robot": name, "accel": accel, "margin": robot.torque_margin, "sets": sets - refused, "segments": int(u.size),
        "too_small_%": 100 * float(np.mean(u > 1.0 + 1e-9)), "about_right_%": 100 * float(np.mean((u >= TOO_LARGE) & (u <= 1.0 + 1e-9))),
        "too_large_%": 100 * float(np.mean(u < TOO_LARGE)),
        "u_p5": float(np.percentile(u, 5)), "u_median": float(np.median(u)), "u_p95": float(np.percentile(u, 95)),
        "u_max": float(u.max()), "sets_over_%": 100 * float(np.mean(costs_ > 0)),
        "safe_cost_mean_%": 100 * float(costs_.mean()), "safe_cost_max_%": 100 * float(costs_.max()),
        "safe_time_mean_s": float(np.mean(times)),
        "joints_over": worst,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", type=int, default=200, help="random waypoint sets per robot and mode")
    parser.add_argument("--waypoints", type=int, default=6, help="waypoints per set")
    parser.add_argument("--seed", type=int, default=11)
    parser.add_argument("--margin", type=float, default=None, help="torque margin to plan with (default: each sheet's)")
    parser.add_argument("--robots", nargs="+", default=list(ROBOTS), choices=ROBOTS)
    parser.add_argument("--json", default=None, help="where to write the JSON (default results/margin_study.json)")
    args = parser.parse_args()
    rows = [study(name, accel, args.sets, args.waypoints, args.seed, args.margin) for name in args.robots for accel in MODES]
    columns = {
        "robot": "", "accel": "", "margin": ".2f", "sets": "d", "segments": "d", "too_small_%": ".1f", "about_right_%": ".1f",
        "too_large_%": ".1f", "u_p5": ".3f", "u_median": ".3f", "u_p95": ".3f", "u_max": ".3f",
        "sets_over_%": ".1f", "safe_cost_mean_%": ".2f", "safe_cost_max_%": ".2f", "safe_time_mean_s": ".4f",
        "joints_over": "",
    }
    title = (f"Peak torque use u per segment with a fixed torque margin, {args.sets} random sets of "
             f"{args.waypoints} waypoints per robot and mode (too small: u > 1; too large: u < {TOO_LARGE})")
    report("margin_study", title, rows, columns, {"too_large_below": TOO_LARGE, "seed": args.seed}, args.json)


if __name__ == "__main__":
    main()
