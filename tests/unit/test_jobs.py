"""Batch jobs (batch/) in-process: job files, inputs, content hashes, resume, locking, and the written dataset
read back with polars against the library's own trajectories."""

import fcntl
import json
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from ptp_tui.api import plan_robot
from ptp_tui.errors import PtpError
from ptp_tui.batch.job import JOB_KEYS, direct_job, expand_inputs, prepare, read_job
from ptp_tui.batch.local import locked, run_batch
from ptp_tui.dataset import input_name, part_name, source_paths
from ptp_tui.results import RUNS_SCHEMA, SAMPLE_SCHEMA, samples_frame, trajectory_from_segments
from ptp_tui.robot import load_robot
from ptp_tui.waypoints import read_waypoints

ROOT = Path(__file__).resolve().parents[2]
JOBS = ROOT / "jobs"
HEADER = "J1,J2,J3,J4,J5,J6"


def write_inputs(folder: Path, n: int, seed: int = 0) -> list[Path]:
    """`n` random paper6 waypoint files of 3 to 7 waypoints each."""
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    paths = []
    for k in range(n):
        q = rng.uniform(-2.0, 2.0, (int(rng.integers(3, 8)), 6))
        path = folder / f"wp_{k:02d}.csv"
        np.savetxt(path, q, delimiter=",", header=HEADER, comments="", fmt="%.6f")
        paths.append(path)
    return paths


def job_file(folder: Path, **overrides) -> Path:
    """A job file over inputs/*.csv on paper6 (values as TOML text)."""
    keys = {
        "name": '"test"', "robot": '"paper6"', "config": '"C"', "inputs": '["inputs/*.csv"]',
        "methods": '["proposed", "reference"]', "rate": "100.0", "verify": "true", "output": '"out"', **overrides,
    }
    path = folder / "job.toml"
    path.write_text("".join(f"{k} = {v}\n" for k, v in keys.items() if v is not None))
    return path


def run(job, **options):
    return run_batch(prepare(job), **options)


def test_bundled_jobs_read(tmp_path):
    table6 = read_job(JOBS / "paper6_table6.toml")
    assert (table6.robot, table6.config, table6.methods, table6.rate) == (
        "paper6", "C", ("proposed", "reference", "continuous"), 1000.0
    )
    assert table6.output == (ROOT / "out" / "paper6_table6")
    assert [i.source for i in expand_inputs(table6)] == ["table6.csv"]
    generated = read_job(JOBS / "ur5e_generated.toml")
    sources = [i.source for i in expand_inputs(generated)]
    assert len(sources) == 51 and sources[-1] == "table6.csv"
    assert all(s.startswith("generated/ur5e_") for s in sources[:-1])


def test_generated_waypoints_are_reachable_for_the_ur5e():
    robot = load_robot("ur5e")
    files = sorted((JOBS / "generated").glob("*.csv"))
    assert len(files) == 50
    sizes = [len(read_waypoints(f, robot.joint_names, robot.position_limits).positions) for f in files]
    assert min(sizes) >= 5 and max(sizes) <= 20


@pytest.mark.parametrize(
    "change, message",
    [
        ({"colour": '"red"'}, "unknown key(s) colour"),
        ({"output": None}, "missing key(s) output"),
        ({"methods": '["proposed", "fastest"]'}, "method 'fastest' is unknown"),
        ({"accel": '"fast"'}, "accel 'fast' is unknown"),
        ({"rate": "-1"}, "rate must be a finite number"),
        ({"rate": "true"}, "rate must be a finite number"),
        ({"verify": '"yes"'}, "verify must be true or false"),
        ({"inputs": '"inputs/*.csv"'}, "inputs must be a list of strings"),
        ({"inputs": "[]"}, "no inputs"),
        ({"name": '""'}, "name must be a non-empty string"),
        ({"blend": '"zone"', "tolerance": '"10%"'}, "blend and tolerance apply to the continuous method"),
        ({"methods": '["continuous"]', "blend": '"zone"'}, "blend zone needs a tolerance"),
        ({"methods": '["continuous"]', "tolerance": '"10%"'}, "tolerance applies to blend zone"),
        ({"methods": '["continuous"]', "blend": '"round"'}, "blend 'round' is unknown"),
        ({"methods": '["continuous"]', "blend": '"zone"', "tolerance": '"abc"'}, "zone tolerance 'abc'"),
    ],
)
def test_bad_job_files_name_the_file_and_the_key(tmp_path, change, message):
    path = job_file(tmp_path, **change)
    with pytest.raises(PtpError) as err:
        read_job(path)
    assert str(path) in str(err.value) and message in str(err.value)


def test_job_file_that_is_not_toml(tmp_path):
    path = tmp_path / "job.toml"
    path.write_text("name = \n")
    with pytest.raises(PtpError, match="not valid TOML"):
        read_job(path)
    with pytest.raises(PtpError, match="no such job file"):
        read_job(tmp_path / "missing.toml")


def test_every_key_has_a_meaning_in_the_readme():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Batch jobs and cron"):]
    assert all(f"`{key}`" in section for key in JOB_KEYS)


def test_a_bad_robot_or_configuration_stops_before_anything_runs(tmp_path):
    write_inputs(tmp_path / "inputs", 1)
    with pytest.raises(PtpError, match="no configuration 'X'"):
        prepare(read_job(job_file(tmp_path, config='"X"')))
    with pytest.raises(PtpError, match="no bundled robot"):
        prepare(read_job(job_file(tmp_path, robot='"nobody"')))
    with pytest.raises(PtpError, match="match no files"):
        prepare(read_job(job_file(tmp_path, inputs='["none/*.csv"]')))
    assert not (tmp_path / "out").exists()


def test_inputs_sorted_unique_and_part_names_distinct(tmp_path):
    write_inputs(tmp_path / "inputs", 3)
    job = read_job(job_file(tmp_path, inputs='["inputs/*.csv", "inputs/wp_01.csv", "inputs/wp_0[01].csv"]'))
    items = expand_inputs(job)
    assert [i.source for i in items] == ["inputs/wp_00.csv", "inputs/wp_01.csv", "inputs/wp_02.csv"]
    assert input_name("a/wp.csv") != input_name("b/wp.csv")
    assert input_name("a b/w*p.csv").startswith("w_p-")
    assert {i.part for i in items} <= {f"{k:02x}" for k in range(256)}  # one of 256 parts, by the source's hash
    assert [i.part for i in items] == [part_name(i.source) for i in items]


def test_globs_never_take_the_jobs_own_output(tmp_path):
    write_inputs(tmp_path / "inputs", 2)
    job = read_job(job_file(tmp_path, inputs='["**/*.csv", "**/*.parquet"]', output='"inputs/out"'))
    assert run(job).exit_code == 0
    again = run(job)
    assert [o.source for o in again.outcomes] == ["inputs/wp_00.csv", "inputs/wp_01.csv"] and again.exit_code == 0


def test_dataset_matches_the_library_and_rerun_skips(tmp_path):
    paths = write_inputs(tmp_path / "inputs", 4)
    job = read_job(job_file(tmp_path))
    result = run(job)
    assert result.exit_code == 0 and [o.status for o in result.outcomes] == ["ok"] * 4
    out = tmp_path / "out"
    segments = pl.read_parquet(out / "segments*.parquet")
    samples = pl.read_parquet(out / "samples*.parquet")
    verify = pl.read_parquet(out / "verify*.parquet")
    runs = pl.read_parquet(out / "runs.parquet")
    assert dict(runs.schema) == RUNS_SCHEMA and dict(samples.schema) == SAMPLE_SCHEMA
    assert runs.height == 8 and set(runs["status"]) == {"ok"} and runs["verified"].all()
    assert verify["passed"].all()
    robot = load_robot("paper6")
    for path in paths:
        source = f"inputs/{path.name}"
        positions = read_waypoints(path, robot.joint_names).positions
        for method in ("proposed", "reference"):
            mine = plan_robot(robot, positions, method, "C")
            rows = segments.filter((pl.col("source") == source) & (pl.col("method") == method))
            back = trajectory_from_segments(rows)
            np.testing.assert_array_equal(back.durations, mine.durations)
            t = np.linspace(0.0, mine.total_time, 37)
            np.testing.assert_allclose(back.evaluate(t).qd, mine.evaluate(t).qd, rtol=0, atol=1e-12)
            written = samples.filter((pl.col("source") == source) & (pl.col("method") == method))
            assert written.equals(samples_frame(mine, 100.0, source))
            run_row = runs.filter((pl.col("source") == source) & (pl.col("method") == method)).row(0, named=True)
            assert run_row["n_segments"] == mine.n_segments and run_row["total_time"] == mine.total_time
            assert (run_row["robot"], run_row["config"], run_row["job"], run_row["rate"]) == ("paper6", "C", "test", 100.0)
    again = run(job)
    assert [o.status for o in again.outcomes] == ["skipped"] * 4 and again.exit_code == 0
    skipped = pl.read_parquet(out / "runs.parquet")
    assert set(skipped["status"]) == {"skipped"}
    assert skipped.drop("status").equals(runs.drop("status"))


def test_a_change_to_the_input_or_a_parameter_replans(tmp_path):
    paths = write_inputs(tmp_path / "inputs", 3)
    run(read_job(job_file(tmp_path)))
    paths[1].write_text(paths[1].read_text().replace("\n", "\n0,0,0,0,0,0\n", 1))
    result = run(read_job(job_file(tmp_path)))
    assert [o.status for o in result.outcomes] == ["skipped", "ok", "skipped"]
    result = run(read_job(job_file(tmp_path, rate="0")))
    assert [o.status for o in result.outcomes] == ["ok"] * 3
    assert not list((tmp_path / "out").glob("samples*.parquet"))
    assert [o.status for o in run(read_job(job_file(tmp_path, rate="0"))).outcomes] == ["skipped"] * 3
    assert [o.status for o in run(read_job(job_file(tmp_path, rate="0")), force=True).outcomes] == ["ok"] * 3


def test_a_changed_robot_replans(tmp_path):
    write_inputs(tmp_path / "inputs", 2)
    robot = tmp_path / "robot"
    robot.mkdir()
    sheet = (ROOT / "robots" / "paper6" / "robot.toml").read_text()
    (robot / "robot.toml").write_text(sheet)
    assert [o.status for o in run(read_job(job_file(tmp_path, robot='"robot"'))).outcomes] == ["ok", "ok"]
    assert [o.status for o in run(read_job(job_file(tmp_path, robot='"robot"'))).outcomes] == ["skipped", "skipped"]
    (robot / "robot.toml").write_text(sheet.replace("accel_time = 0.1 ", "accel_time = 0.2 "))
    assert [o.status for o in run(read_job(job_file(tmp_path, robot='"robot"'))).outcomes] == ["ok", "ok"]


def test_bad_inputs_are_recorded_and_the_rest_still_run(tmp_path):
    write_inputs(tmp_path / "inputs", 3)
    (tmp_path / "inputs" / "bad_number.csv").write_text(f"{HEADER}\n0,0,0,0,0,0\n0,0,zero,0,0,0\n")
    (tmp_path / "inputs" / "bad_single.csv").write_text(f"{HEADER}\n0,0,0,0,0,0\n")
    result = run(read_job(job_file(tmp_path)))
    assert result.exit_code == 1
    status = {o.source: o.status for o in result.outcomes}
    assert status == {
        "inputs/bad_number.csv": "error", "inputs/bad_single.csv": "error",
        "inputs/wp_00.csv": "ok", "inputs/wp_01.csv": "ok", "inputs/wp_02.csv": "ok",
    }
    runs = pl.read_parquet(tmp_path / "out" / "runs.parquet").filter(pl.col("status") == "error")
    assert sorted(set(runs["source"])) == ["inputs/bad_number.csv", "inputs/bad_single.csv"] and runs.height == 4
    number = runs.filter(pl.col("source") == "inputs/bad_number.csv")["error"][0]
    assert "line 3" in number and "'zero' is not a number" in number
    written = set(pl.read_parquet(tmp_path / "out" / "segments*.parquet")["source"])
    assert written == {f"inputs/wp_0{k}.csv" for k in range(3)}
    again = run(read_job(job_file(tmp_path)))
    assert sorted(o.status for o in again.outcomes) == ["error", "error", "skipped", "skipped", "skipped"]


def test_fail_fast_stops_at_the_first_failure(tmp_path):
    write_inputs(tmp_path / "inputs", 3)
    (tmp_path / "inputs" / "a_bad.csv").write_text("nonsense\n")
    result = run(read_job(job_file(tmp_path)), fail_fast=True)
    assert [o.source for o in result.outcomes] == ["inputs/a_bad.csv"] and not result.complete
    assert result.exit_code == 1
    assert pl.read_parquet(tmp_path / "out" / "runs.parquet")["source"].unique().to_list() == ["inputs/a_bad.csv"]


def test_an_input_that_fails_verification_is_written_and_recorded_as_an_error(tmp_path):
    source = JOBS / "generated" / "ur5e_036.csv"  # the paper's 20% margin is too small here (issue 6's finding)
    job = direct_job([str(source)], "ur5e", tmp_path / "out", None, ["proposed"], "paper", 0.0, False, True)
    result = run(job)
    assert result.exit_code == 1 and result.outcomes[0].status == "error"
    row = pl.read_parquet(tmp_path / "out" / "runs.parquet").row(0, named=True)
    assert row["verified"] is False and "verification failed: torque of joint" in row["error"]
    verify = pl.read_parquet(tmp_path / "out" / "verify*.parquet")
    assert not verify["passed"].all()
    assert pl.read_parquet(tmp_path / "out" / "segments*.parquet").height > 0
    assert run(job).outcomes[0].status == "error"


def test_a_continuous_zone_job_reads_back_as_planned(tmp_path):
    from ptp_tui.continuous import parse_zone

    paths = write_inputs(tmp_path / "inputs", 2)
    job = read_job(job_file(tmp_path, methods='["proposed", "continuous"]', blend='"zone"', tolerance='"10%"'))
    assert run(job).exit_code == 0
    runs = pl.read_parquet(tmp_path / "out" / "runs.parquet")
    assert set(runs["blend"]) == {"zone"} and set(runs["tolerance"]) == {"10%"} and runs["verified"].all()
    segments = pl.read_parquet(tmp_path / "out" / "segments*.parquet")
    robot = load_robot("paper6")
    for path in paths:
        positions = read_waypoints(path, robot.joint_names).positions
        mine = plan_robot(robot, positions, "continuous", "C", "paper", "zone", parse_zone("10%"))
        rows = segments.filter((pl.col("source") == f"inputs/{path.name}") & (pl.col("method") == "continuous"))
        back = trajectory_from_segments(rows)
        assert back.total_time == mine.total_time
        t = np.linspace(0.0, mine.total_time, 29)
        np.testing.assert_allclose(back.evaluate(t).q, mine.evaluate(t).q, rtol=0, atol=1e-12)
    assert [o.status for o in run(job).outcomes] == ["skipped", "skipped"]


def test_a_source_that_left_the_job_is_kept_until_pruned(tmp_path):
    paths = write_inputs(tmp_path / "inputs", 3)
    run(read_job(job_file(tmp_path)))
    paths[0].unlink()
    kept = run(read_job(job_file(tmp_path)))
    assert kept.strays == ("inputs/wp_00.csv",) and not kept.pruned
    assert set(pl.read_parquet(tmp_path / "out" / "runs.parquet")["source"]) == {f"inputs/wp_0{k}.csv" for k in range(3)}
    logged = []
    result = run(read_job(job_file(tmp_path)), prune=True, log=logged.append)
    assert result.pruned == ("inputs/wp_00.csv",) and len(logged) == 1 and "removing inputs/wp_00.csv" in logged[0]
    assert set(pl.read_parquet(tmp_path / "out" / "segments*.parquet")["source"]) == {"inputs/wp_01.csv", "inputs/wp_02.csv"}


def test_a_killed_runs_leftovers_are_ignored_and_cleaned(tmp_path):
    write_inputs(tmp_path / "inputs", 2)
    job = read_job(job_file(tmp_path))
    run(job)
    out = tmp_path / "out"
    segments = source_paths(out, "inputs/wp_01.csv")["segments"]
    (out / f".{segments.name}.999.tmp").write_bytes(b"half a parquet file")
    segments.unlink()  # killed after writing samples and verify, before its segments part
    result = run(job)
    assert [o.status for o in result.outcomes] == ["skipped", "ok"]
    assert not list(out.glob(".*.tmp"))


def test_the_lock_refuses_a_second_run(tmp_path):
    write_inputs(tmp_path / "inputs", 1)
    job = read_job(job_file(tmp_path))
    (tmp_path / "out").mkdir()
    with open(tmp_path / "out" / ".lock", "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(PtpError, match="another run is writing to this output folder"):
            run(job)
    assert not (tmp_path / "out" / "runs.parquet").exists()
    with locked(tmp_path / "out"):
        pass
    assert run(job).exit_code == 0


def test_two_workers_write_what_one_writes(tmp_path):
    write_inputs(tmp_path / "inputs", 6)
    one = run(read_job(job_file(tmp_path, output='"one"')))
    two = run(read_job(job_file(tmp_path, output='"two"')), workers=2)
    assert [o.status for o in one.outcomes] == [o.status for o in two.outcomes] == ["ok"] * 6
    for table in ("segments", "samples", "verify"):
        a, b = (pl.read_parquet(tmp_path / d / f"{table}*.parquet") for d in ("one", "two"))
        assert a.equals(b), table
    a, b = (pl.read_parquet(tmp_path / d / "runs.parquet").drop("plan_seconds", "planned_at", "job") for d in ("one", "two"))
    assert a.equals(b)
    again = run(read_job(job_file(tmp_path, output='"two"')), workers=2)
    assert [o.status for o in again.outcomes] == ["skipped"] * 6


def test_runs_rows_survive_the_metadata_round_trip(tmp_path):
    write_inputs(tmp_path / "inputs", 1)
    run(read_job(job_file(tmp_path)))
    (part,) = (tmp_path / "out").glob("segments-*.parquet")
    meta = pl.read_parquet_metadata(part)
    (source, stored), = json.loads(meta["ptp_runs"]).items()
    assert source == "inputs/wp_00.csv" and [r["method"] for r in stored] == ["proposed", "reference"]
    assert json.loads(meta["ptp_content_hashes"]) == {source: stored[0]["content_hash"]}


def test_an_interrupted_run_leaves_no_temporary_file_and_keeps_the_rest(tmp_path, monkeypatch):
    """Ctrl-C while a cluster worker was killed mid-write: its temporary file goes with the run, the whole
    files of the earlier run stay."""
    write_inputs(tmp_path / "inputs", 3)
    job = read_job(job_file(tmp_path))
    run(job)
    out = tmp_path / "out"
    before = whole_files(out)

    def killed_mid_write(*args):
        (out / ".segments-00.parquet.4242.tmp").write_bytes(b"PAR1 half a table")
        raise KeyboardInterrupt

    monkeypatch.setattr("ptp_tui.batch.local.run_executor", killed_mid_write)
    with pytest.raises(KeyboardInterrupt):
        run(job, force=True)
    assert whole_files(out) == before and not list(out.glob(".*.tmp"))


def whole_files(folder: Path) -> dict[str, bytes]:
    """The folder's files but its lock (which records the pid of the run holding it), with their bytes."""
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.name != ".lock"}
