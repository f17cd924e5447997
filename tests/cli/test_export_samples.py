"""Samples for analysts: torque and its share of rated torque in samples.parquet, units and version in every
parquet file's metadata, and one segment numbering (from 1) in text, JSON, parquet and error messages."""

import json
import subprocess
import sys

import numpy as np
import polars as pl
import pytest

from conftest import TABLE6
from ptp_tui import __version__
from ptp_tui.results import COLUMN_UNITS, SEGMENT_NUMBERING
from test_export import UR5E

TABLES = ("samples.parquet", "segments.parquet", "verify.parquet")


def ptp(*args):
    command = [sys.executable, "-m", "ptp_tui", *map(str, args)]
    return subprocess.run(command, capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module")
def ur5e_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("ur5e") / "out"
    run = ptp("plan", UR5E, "-r", "ur5e", "--rate", 50, "--out", out, "--json")
    assert run.returncode == 1 and run.stderr.count("\n") == 1  # this input fails torque verification
    return out, json.loads(run.stdout), run.stderr


def test_samples_carry_torque_and_its_share_of_rated_torque(ur5e_out):
    import pinocchio as pin
    from ptp_tui.robot import load_robot

    out, _, _ = ur5e_out
    robot = load_robot("ur5e")
    samples = pl.read_parquet(out / "samples.parquet")
    names = list(robot.joint_names)
    wide = {c: samples.pivot(on="joint", index="t", values=c).sort("t").select(names).to_numpy()
            for c in ("q", "qd", "qdd", "torque", "torque_share")}
    data = robot.model.createData()
    tau = np.array([pin.rnea(robot.model, data, *state) for state in zip(wide["q"], wide["qd"], wide["qdd"])])
    tau += np.array([j.viscous_friction for j in robot.joints]) * wide["qd"]
    tau += np.array([j.coulomb_friction for j in robot.joints]) * np.sign(wide["qd"])
    assert np.max(np.abs(wide["torque"] - tau)) <= 1e-9 * (1 + np.abs(tau).max())
    rated = np.array([j.rated_torque for j in robot.joints])
    assert np.allclose(wide["torque_share"], np.abs(tau) / rated, rtol=1e-12, atol=1e-12)


def test_a_robot_without_a_model_has_null_torques(tmp_path):
    assert ptp("plan", TABLE6, "-r", "paper6", "--rate", 20, "--out", tmp_path).returncode == 0
    samples = pl.read_parquet(tmp_path / "samples.parquet")
    assert samples["torque"].null_count() == samples["torque_share"].null_count() == samples.height


def test_every_parquet_file_carries_units_and_version(ur5e_out, tmp_path):
    out, _, _ = ur5e_out
    run = ptp("batch", TABLE6, "-r", "paper6", "--rate", 10, "--out", tmp_path / "batch")
    assert run.returncode == 0, run.stderr
    files = [out / t for t in TABLES] + sorted((tmp_path / "batch").glob("*.parquet"))
    assert len(files) == 7  # plan: 3 tables; batch: 3 parts and runs.parquet
    for path in files:
        meta = pl.read_parquet_metadata(path)
        assert meta["ptp_version"] == __version__ and meta["ptp_segments"] == SEGMENT_NUMBERING
        units = json.loads(meta["ptp_units"])
        columns = pl.read_parquet_schema(path)
        numbers = (pl.Float64, pl.List(pl.Float64))
        floats = [c for c, dtype in columns.items() if dtype in numbers and c not in ("value", "limit")]
        assert floats and all(units[c] == COLUMN_UNITS[c] for c in floats), path


def test_segments_are_counted_from_1_everywhere(ur5e_out):
    out, summary, stderr = ur5e_out
    segments = pl.read_parquet(out / "segments.parquet")
    n = summary["trajectories"][0]["n_segments"]
    assert sorted(segments["segment"].unique().to_list()) == list(range(1, n + 1))
    assert [s["segment"] for s in summary["trajectories"][0]["segments"]] == list(range(1, n + 1))
    samples = pl.read_parquet(out / "samples.parquet").filter(pl.col("joint") == "elbow_joint")
    starts = segments.filter(pl.col("joint_index") == 0).sort("segment")
    ends = (starts["start_time"] + starts["duration"]).to_list()
    at_ends = samples.filter(pl.col("t").is_in(ends)).sort("t")["segment"].to_list()
    assert at_ends == list(range(1, n + 1))  # the waypoint k ends segment k
    worst = summary["verification"][0]["violations"][0]
    verify = pl.read_parquet(out / "verify.parquet").filter(~pl.col("passed")).sort("utilisation", descending=True)
    assert f"in segment {worst['segment']} " in stderr and verify["segment"][0] == worst["segment"]
    text = ptp("plan", UR5E, "-r", "ur5e", "--no-verify").stdout.splitlines()
    rows = [line.split()[0] for line in text if line[:3].strip().isdigit()]
    assert rows == [str(k) for k in range(1, n + 1)]


def test_results_of_the_old_numbering_are_named_as_such(tmp_path):
    assert ptp("plan", TABLE6, "-r", "paper6", "--rate", 0, "--out", tmp_path).returncode == 0
    segments = pl.read_parquet(tmp_path / "segments.parquet")
    segments.with_columns(pl.col("segment") - 1).write_parquet(tmp_path / "segments.parquet")
    run = ptp("verify", tmp_path)
    assert run.returncode == 2 and run.stderr.count("\n") == 1
    assert "segments counted from 0, as ptp_tui wrote them before 0.2; plan it again" in run.stderr
