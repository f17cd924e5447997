"""One options type with one check, and one pipeline (plan -> torque-safe -> verify): the check names flags
for `ptp plan` and keys for a job file, and plan_file gives what the stages give when called one by one."""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ptp_tui.errors import PtpError
from ptp_tui.batch.job import check_job
from ptp_tui.motion import Motion
from ptp_tui.options import PlanOptions, check_options
from ptp_tui.pipeline import plan_file, plan_robot
from ptp_tui.robot_folder import load_robot
from ptp_tui.torque_safe import torque_safe_plans
from ptp_tui.verify import verify_plans
from ptp_tui.continuous import parse_zone

PUMA_WAYPOINTS = np.array([[0, 1.5, -1.5, 0, 0, 0], [1, 1, -1, 1, 1, 1], [0, 0.5, -0.5, 0, 0, 0]])

BAD = {
    "unknown method": (PlanOptions(("fastest",)), "--method 'fastest' is unknown", "method 'fastest' is unknown"),
    "negative rate": (PlanOptions(rate=-5.0), "--rate must be a finite number of Hz, at least 0 (got -5.0)",
                      "rate must be a finite number of Hz, at least 0 (0: no samples), got -5.0"),
    "nan rate": (PlanOptions(rate=math.nan), "(got nan)", "got nan"),
    "blend without continuous": (PlanOptions(blend="zone", tolerance="0.1"),
                                 "--blend and --tolerance apply to --method continuous",
                                 "blend and tolerance apply to the continuous method"),
    "zone without tolerance": (PlanOptions(("continuous",), blend="zone"), "--blend zone needs --tolerance",
                               "blend zone needs a tolerance"),
    "tolerance with through": (PlanOptions(("continuous",), tolerance="0.1"), "--tolerance applies to --blend zone",
                               "tolerance applies to blend zone"),
    "unknown blend": (PlanOptions(("continuous",), blend="round"), "--blend 'round' is unknown", "blend 'round' is unknown"),
    "bad tolerance": (PlanOptions(("continuous",), blend="zone", tolerance="wide"), "wide", "job.toml: "),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_the_check_names_flags_or_the_file_and_its_keys(case):
    options, flag_text, key_text = BAD[case]
    with pytest.raises(PtpError) as flags:
        check_options(options)
    with pytest.raises(PtpError) as keys:
        check_options(options, "job.toml")
    assert flag_text in str(flags.value) and str(keys.value).startswith("job.toml: ") and key_text in str(keys.value)
    assert "\n" not in str(flags.value) + str(keys.value)


@pytest.mark.parametrize("case", [c for c in BAD if c != "bad tolerance"])
def test_job_files_refuse_what_the_one_check_refuses(case):
    """jobs.check_job says the same as check_options with the job file named (it calls it)."""
    options, _, key_text = BAD[case]
    fields = dict(methods=options.methods, accel=options.accel, blend=options.blend, tolerance=options.tolerance)
    if options.rate == 1000.0:
        with pytest.raises(PtpError, match="^job.toml: " + key_text.replace("(", r"\(").replace(")", r"\)")):
            check_job("job.toml", name="x", robot="paper6", inputs=("a.csv",), folder=Path("."), output=Path("out"),
                      rate=0.0, **fields)


def test_a_rate_beyond_any_motion_is_refused_in_a_file_only():
    assert check_options(PlanOptions(rate=1e7)).rate == 1e7  # ptp plan checks its motion's rows instead
    with pytest.raises(PtpError, match="^job.toml: rate 1e\\+07 Hz is more than 1e\\+06 Hz"):
        check_options(PlanOptions(rate=1e7), "job.toml")


@given(st.lists(st.sampled_from(["proposed", "reference", "continuous"]), max_size=6))
def test_methods_come_back_once_each_in_order(methods):
    got = check_options(PlanOptions(tuple(methods))).methods
    assert got == (tuple(dict.fromkeys(methods)) or ("proposed",))


def test_the_zone_is_parsed_from_the_tolerance():
    options = check_options(PlanOptions(("continuous",), blend="zone", tolerance="10%"))
    assert options.zone == parse_zone("10%") and check_options(PlanOptions()).zone is None


@pytest.fixture(scope="module")
def puma():
    return load_robot("puma560")


@settings(max_examples=5, deadline=None)
@given(torque_safe=st.booleans(), verify=st.booleans())
def test_plan_file_is_its_stages_one_by_one(puma, torque_safe, verify):
    options = check_options(PlanOptions(("proposed", "reference"), torque_safe=torque_safe, verify=verify, rate=500.0))
    runs = plan_file(puma, PUMA_WAYPOINTS, options)
    trajs = [plan_robot(puma, PUMA_WAYPOINTS, m) for m in options.methods]
    safe = torque_safe_plans(puma, trajs, None, "paper", 500.0) if torque_safe else []
    trajs = [s.trajectory for s in safe] or trajs
    for got, want in zip(runs.trajectories, trajs):
        assert isinstance(got, Motion) and got.method == want.method and got.total_time == want.total_time
    assert [s.slowed.tolist() for s in runs.torque_safe] == [s.slowed.tolist() for s in safe]
    want_reports = verify_plans(puma, trajs, None, "paper", 500.0) if verify else []
    assert [r.ok for r in runs.reports] == [r.ok for r in want_reports]
    assert [len(r.violations()) for r in runs.reports] == [len(r.violations()) for r in want_reports]


def test_before_verify_may_refuse_and_step_sees_every_stage(puma):
    seen = []

    def refuse(trajs):
        raise PtpError(f"{len(trajs)} trajectories refused")

    options = check_options(PlanOptions(("proposed", "continuous"), torque_safe=True))
    with pytest.raises(PtpError, match="2 trajectories refused"):
        plan_file(puma, PUMA_WAYPOINTS, options, lambda done: seen.append(done) or done, refuse)
    assert len(seen) == 3  # two plans and the torque-safe stage; verification never ran
