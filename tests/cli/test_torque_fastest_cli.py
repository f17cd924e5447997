"""`ptp plan --torque-fastest` through typer's runner and as a subprocess: the fitted factors and both halves'
bounds in the table and --json, verification against the bounds planned, and its refusals (one line, exit 2)."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from helpers import cron, one_error_line
from ptp_tui.cli import app
from ptp_tui.limits import velocity_limits
from ptp_tui.robot import load_robot

ROOT = Path(__file__).resolve().parents[2]
TABLE6 = ROOT / "jobs" / "table6.csv"
runner = CliRunner()


@pytest.fixture(scope="module")
def planned():
    """`ptp plan table6.csv -r puma560 --torque-fastest --json` (the PUMA's friction fails the paper's plan)."""
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "puma560", "--torque-fastest", "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_json_shows_every_segments_factors_and_both_halves_bounds(planned):
    fast = planned["torque_fastest"]
    assert [f["method"] for f in fast] == ["proposed"]
    rows = fast[0]["segments"]
    assert [r["segment"] for r in rows] == list(range(1, 9))
    puma = load_robot("puma560")
    drive = dict(zip(puma.joint_names, velocity_limits(puma)))
    for r in rows:
        assert 0 < r["velocity_factor"] <= 1 and r["speeding_factor"] > 0 and r["braking_factor"] > 0
        assert r["velocity"] <= drive[r["joint"]] * (1 + 1e-12)
        assert r["jerk"] == pytest.approx(max(r["speeding_acceleration"], r["braking_acceleration"]) / puma.accel_time)
    assert any(r["braking_acceleration"] > r["speeding_acceleration"] for r in rows)  # the halves differ
    assert fast[0]["time_after"] == planned["trajectories"][0]["total_time"]


def test_verification_checks_each_half_on_its_own_bounds_and_passes(planned):
    report = planned["verification"][0]
    assert report["passed"] and not report["violations"]
    peaks = {(p["quantity"], p["joint"]): p for p in report["peaks"]}
    quantities = {q for q, _ in peaks}
    assert {"velocity", "acceleration", "jerk", "braking_acceleration", "braking_jerk", "torque"} <= quantities
    assert max(p["utilisation"] for (q, _), p in peaks.items() if q == "torque") == pytest.approx(1.0, abs=2e-3)
    puma = load_robot("puma560")
    for (q, joint), p in peaks.items():
        if q == "velocity":
            assert p["limit"] == velocity_limits(puma)[puma.joint_names.index(joint)]


def test_the_text_table_and_determinism():
    first = runner.invoke(app, ["plan", str(TABLE6), "-r", "ur5e", "--torque-fastest"])
    again = runner.invoke(app, ["plan", str(TABLE6), "-r", "ur5e", "--torque-fastest"])
    assert first.exit_code == 0 and first.stdout == again.stdout
    lines = first.stdout.splitlines()
    head = lines.index(next(line for line in lines if line.startswith("torque-fastest: proposed on")))
    assert lines[head + 1].split() == ["seg", "joint", "v", "x", "acc", "x", "brake", "x", "v", "rad/s", "a", "rad/s2",
                                       "brake", "rad/s2", "j", "rad/s3"]
    assert [line.split()[0] for line in lines[head + 2: head + 10]] == [str(k) for k in range(1, 9)]
    assert "torque-fastest: total 4.1086 s (the method's plan) -> " in first.stdout
    assert "verification passed" in first.stdout and "braking_acceleration" in first.stdout


def test_plain_plans_print_no_torque_fastest_block():
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-c", "C", "--json"])
    assert result.exit_code == 0 and "torque_fastest" not in json.loads(result.stdout)
    quantities = {p["quantity"] for p in json.loads(result.stdout)["verification"][0]["peaks"]}
    assert not quantities & {"braking_acceleration", "braking_jerk"}


@pytest.mark.parametrize("args,text", [
    (["-r", "puma560", "--torque-fastest", "--torque-safe"], "--torque-safe and --torque-fastest exclude each other"),
    (["-r", "paper6", "-c", "C", "--torque-fastest"], "robot paper6: --torque-fastest (planning up to rated torque) "
                                                       "needs a dynamic model"),
])
def test_refusals_are_one_line_exit_2_and_nothing_written(tmp_path, args, text):
    proc = cron("plan", TABLE6, *args, "--out", tmp_path / "out", cwd=tmp_path)
    one_error_line(proc, 2, text)
    assert proc.stdout == "" and len(proc.stderr.splitlines()) == 1 and not (tmp_path / "out").exists()
    result = runner.invoke(app, ["plan", str(TABLE6), *args])
    assert result.exit_code == 2 and text in result.stderr


def test_as_a_subprocess_nothing_reaches_stderr(tmp_path):
    proc = cron("plan", TABLE6, "-r", "puma560", "--torque-fastest", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == ""
    assert "torque-fastest: total 5.1862 s (the method's plan) -> " in proc.stdout


def test_out_folder_rebuilds_the_uneven_plan_exactly_and_ptp_verify_gives_the_same_report(tmp_path):
    import polars as pl

    from ptp_tui.results import trajectory_from_segments

    out = tmp_path / "out"
    args = ["plan", str(TABLE6), "-r", "puma560", "--torque-fastest", "-m", "proposed", "-m", "reference", "--json"]
    planned = runner.invoke(app, [*args, "-o", str(out)])
    assert planned.exit_code == 0, planned.output
    segments = pl.read_parquet(out / "segments.parquet")
    assert segments["torque_fastest"].all() and segments["brake_t_acc"].null_count() == 0
    fast = json.loads(planned.stdout)["torque_fastest"]
    for f, group in zip(fast, segments.partition_by("method", maintain_order=True)):
        traj = trajectory_from_segments(group)
        assert traj.total_time == f["time_after"]  # the uneven profile rebuilt to the bit
        first = group.filter(pl.col("segment") == 1, pl.col("joint") == f["segments"][0]["joint"]).row(0, named=True)
        assert first["brake_a_limit"] == f["segments"][0]["braking_acceleration"]
        assert first["a_limit"] == f["segments"][0]["speeding_acceleration"]
    checked = runner.invoke(app, ["verify", str(out), "--json"])
    assert checked.exit_code == 0, checked.output
    again = {r["method"]: r for r in json.loads(checked.stdout)}
    for report in json.loads(planned.stdout)["verification"]:
        assert again[report["method"]]["passed"] and again[report["method"]]["peaks"] == report["peaks"]
    verify = pl.read_parquet(out / "verify.parquet")
    assert verify["torque_fastest"].all() and "braking_acceleration" in verify["quantity"].to_list()
    rewritten = runner.invoke(app, ["verify", str(out), "--write", "--brief"])
    assert rewritten.exit_code == 0 and pl.read_parquet(out / "verify.parquet").equals(verify)


def test_other_runs_keep_their_columns(tmp_path):
    import polars as pl

    from ptp_tui.results import SEGMENT_SCHEMA, VERIFY_SCHEMA

    proc = cron("plan", TABLE6, "-r", "puma560", "--torque-safe", "-o", tmp_path / "out", cwd=tmp_path)
    assert proc.returncode == 0 and proc.stderr == ""
    assert pl.read_parquet(tmp_path / "out" / "segments.parquet").columns == list(SEGMENT_SCHEMA)
    assert pl.read_parquet(tmp_path / "out" / "verify.parquet").columns == list(VERIFY_SCHEMA)


def test_written_outputs_are_deterministic_and_table6_without_the_flag_keeps_its_bits(tmp_path):
    import polars as pl

    from ptp_tui.results import trajectory_from_segments

    frames = []
    for name in ("a", "b"):
        result = runner.invoke(app, ["plan", str(TABLE6), "-r", "ur5e", "--torque-fastest", "-o", str(tmp_path / name)])
        assert result.exit_code == 0, result.output
        frames.append({t: pl.read_parquet(tmp_path / name / f"{t}.parquet") for t in ("segments", "samples", "verify")})
    assert all(frames[0][t].equals(frames[1][t]) for t in frames[0])
    plain = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-c", "C", "-m", "proposed", "-m", "reference",
                                "--rate", "0", "-o", str(tmp_path / "plain")])
    assert plain.exit_code == 0, plain.output
    segments = pl.read_parquet(tmp_path / "plain" / "segments.parquet")
    totals = [trajectory_from_segments(g).total_time.hex() for g in segments.partition_by("method", maintain_order=True)]
    assert totals == ["0x1.15a1b68c43c79p+2", "0x1.b60d9eaa87e56p+2"]  # 4.3380 s and 6.8446 s, as before
    assert not {"torque_fastest", "brake_t_acc"} & set(segments.columns)
