"""Batch inputs planned together (batch.work.plan_together, planner.plan_many): the dataset is what planning each
input alone writes, and an input that fails fails alone, with its own message."""

from pathlib import Path

import numpy as np
import polars as pl
import pytest

from ptp_tui.api import plan_robot
from ptp_tui.errors import PtpError
from ptp_tui.batch.job import direct_job, prepare
from ptp_tui.batch.local import run_batch
from ptp_tui.batch.work import CHUNK, plan_together
from ptp_tui.results import segments_frame
from ptp_tui.robot import load_robot
from ptp_tui.waypoints import read_waypoints

HEADER = "J1,J2,J3,J4,J5,J6"


def write_inputs(folder: Path, n: int) -> list[Path]:
    """`n` random paper6 waypoint files of 2 to 7 waypoints (a repeated one: a segment where nothing moves)."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(3)
    paths = []
    for k in range(n):
        path = folder / f"wp_{k:03d}.csv"
        q = rng.uniform(-2.0, 2.0, (int(rng.integers(2, 8)), 6))
        q[-1] = q[-2] if k % 4 == 0 else q[-1]
        np.savetxt(path, q, delimiter=",", header=HEADER, comments="", fmt="%.6f")
        paths.append(path)
    return paths


def batch_of(folder: Path, methods=("proposed", "reference"), robot: str = "paper6", config: str | None = "C"):
    job = direct_job([str(folder / "*.csv")], robot, folder / "out", config, list(methods), "paper", 0.0, False, False)
    return prepare(job)


@pytest.mark.parametrize("workers", [1, 2])
def test_planned_together_the_segments_are_those_of_each_input_alone(tmp_path, workers):
    files = write_inputs(tmp_path / "in", CHUNK + 5)  # a full chunk and a partial one
    batch = batch_of(tmp_path / "in")
    result = run_batch(batch, workers=workers)
    assert result.exit_code == 0 and result.count("ok") == len(files)
    robot = load_robot("paper6")
    for path in files:
        positions = read_waypoints(path, robot.joint_names, robot.position_limits).positions
        source = str(path)
        item = next(i for i in batch.inputs if i.path == path)
        written = pl.read_parquet(batch.job.output / f"segments-{item.part}.parquet").filter(pl.col("source") == item.source)
        alone = pl.concat([segments_frame(plan_robot(robot, positions, m, "C"), written["source"][0], batch.run)
                           for m in ("proposed", "reference")])
        assert written.equals(alone), source


def test_plan_together_gives_plan_robots_trajectories_and_shares_the_time(tmp_path):
    write_inputs(tmp_path / "in", 6)
    batch = batch_of(tmp_path / "in", methods=("reference", "proposed"))
    ready = plan_together(batch, list(batch.inputs))
    assert set(ready) == {i.source for i in batch.inputs}
    robot = load_robot("paper6")
    for prepared in ready.values():
        assert set(prepared.trajectories) == {"proposed", "reference"}
        for method, traj in prepared.trajectories.items():
            alone = plan_robot(robot, prepared.points.positions, method, "C")
            np.testing.assert_array_equal(traj.durations, alone.durations)
            np.testing.assert_array_equal(traj.start_times, alone.start_times)
            assert prepared.seconds[method] >= 0.0


def test_continuous_is_planned_per_input_and_the_rest_together(tmp_path):
    write_inputs(tmp_path / "in", 3)
    batch = batch_of(tmp_path / "in", methods=("proposed", "continuous"))
    ready = plan_together(batch, list(batch.inputs))
    assert all(set(p.trajectories) == {"proposed"} for p in ready.values())
    result = run_batch(batch)
    assert result.count("ok") == 3
    runs = pl.read_parquet(batch.job.output / "runs.parquet")
    assert sorted(runs["method"].unique()) == ["continuous", "proposed"]


def test_a_failing_input_fails_alone_with_the_message_it_has_alone(tmp_path):
    files = write_inputs(tmp_path / "in", 5)
    files[1].write_text(f"{HEADER}\n0,0,0,0,0,0\n0,0,0,0,0,x\n")  # unreadable line
    files[3].write_text(f"{HEADER}\n0,0,0,0,0,0\n0,0,0,0,0,2e10\n")  # a step beyond the planner's range
    result = run_batch(batch_of(tmp_path / "in"))
    errors = {o.source: o.error for o in result.outcomes if o.status == "error"}
    assert set(errors) == {str(files[1]), str(files[3])} and result.count("ok") == 3
    robot = load_robot("paper6")
    with pytest.raises(PtpError) as unreadable:
        read_waypoints(files[1], robot.joint_names, robot.position_limits)
    with pytest.raises(PtpError) as beyond:
        plan_robot(robot, read_waypoints(files[3], robot.joint_names, robot.position_limits).positions, "proposed", "C")
    assert errors[str(files[1])] == str(unreadable.value)
    assert errors[str(files[3])] == str(beyond.value)


def test_an_input_beyond_the_planners_range_makes_the_chunk_plan_alone(tmp_path, monkeypatch):
    import ptp_tui.api as api

    files = write_inputs(tmp_path / "in", 4)
    calls = []
    original = api.plan_robot
    monkeypatch.setattr(api, "plan_robot", lambda *args, **kw: calls.append(args[2]) or original(*args, **kw))
    monkeypatch.setattr("ptp_tui.planner.MAX_STEP", 1e-3)  # every step of the random files is now out of range
    result = run_batch(batch_of(tmp_path / "in"))
    assert result.count("error") == len(files)
    assert all("beyond 1e-03 rad" in o.error for o in result.outcomes)
    assert calls == ["proposed", "reference"] * len(files)  # each input planned alone, every method tried
