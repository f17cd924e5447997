"""Nothing a batch did not write is lost (issues 12 and 13): other batches' and jobs' results are kept until
--prune, job-level errors stop before anything is touched, a full disk leaves the earlier results, an input is
one real regular file and never an output, a damaged part is planned again; and the closing table of cycle
times per method. Each as `ptp` under cron's environment."""

import json
import os

import polars as pl
import pytest

from conftest import ROOT
from helpers import cron, digests, one_error_line, write_inputs
from ptp_tui.dataset import part_name, source_paths
from ptp_tui.errors import WriteError
from ptp_tui.batch.job import direct_job, prepare
from ptp_tui.batch.local import run_batch

BATCH = ("-r", "paper6", "-c", "C", "-m", "proposed", "-m", "reference", "--rate", "20", "--out", "out")


def sources(out) -> set[str]:
    return set(pl.read_parquet(out / "segments*.parquet")["source"])


def test_two_ad_hoc_batches_into_one_folder_keep_both(tmp_path):
    write_inputs(tmp_path, ["a1.csv", "a2.csv", "b1.csv"])
    assert cron("batch", "a*.csv", *BATCH, cwd=tmp_path).returncode == 0
    second = cron("batch", "b*.csv", *BATCH, cwd=tmp_path)
    assert second.returncode == 0, second.stderr
    assert "kept the rows of 2 source(s) not in this job (--prune removes them)" in second.stdout
    assert sources(tmp_path / "out") == {"a1.csv", "a2.csv", "b1.csv"}
    runs = pl.read_parquet(tmp_path / "out" / "runs.parquet")
    assert sorted(set(runs["source"])) == ["a1.csv", "a2.csv", "b1.csv"] and runs.height == 6
    assert cron("verify", "out", "--brief", cwd=tmp_path).returncode == 0


def test_prune_lists_what_it_removes_then_removes_only_that(tmp_path):
    write_inputs(tmp_path, ["a1.csv", "b1.csv"])
    cron("batch", "a*.csv", *BATCH, cwd=tmp_path)
    pruned = cron("batch", "b*.csv", *BATCH, "--prune", cwd=tmp_path)
    assert pruned.returncode == 0, pruned.stderr
    removing = [line for line in pruned.stderr.splitlines() if " removing " in line]
    assert len(removing) == 1 and f" removing a1.csv from {tmp_path / 'out'}/*-{part_name('a1.csv')}.parquet" in removing[0]
    assert "removed the rows of 1 source(s) not in the job (--prune)" in pruned.stdout
    assert sources(tmp_path / "out") == {"b1.csv"}
    assert set(pl.read_parquet(tmp_path / "out" / "runs.parquet")["source"]) == {"b1.csv"}


def test_two_named_jobs_share_a_folder_and_a_rerun_still_skips(tmp_path):
    write_inputs(tmp_path / "cell1", ["p1.csv"])
    write_inputs(tmp_path / "cell2", ["p2.csv"], seed=1)
    for name in ("cell1", "cell2"):
        (tmp_path / f"{name}.toml").write_text(
            f'name = "{name}"\nrobot = "paper6"\nconfig = "C"\ninputs = ["{name}/*.csv"]\noutput = "shared"\n'
        )
    for name in ("cell1", "cell2", "cell1"):
        assert cron("batch", f"{name}.toml", cwd=tmp_path).returncode == 0
    again = cron("batch", "cell1.toml", "--json", cwd=tmp_path)
    assert json.loads(again.stdout)["skipped"] == 1
    assert sources(tmp_path / "shared") == {"cell1/p1.csv", "cell2/p2.csv"}
    assert dict(pl.read_parquet(tmp_path / "shared" / "runs.parquet").select("source", "job").iter_rows()) == {
        "cell1/p1.csv": "cell1", "cell2/p2.csv": "cell2"}


def test_a_rate_no_input_can_meet_is_refused_before_anything_is_touched(tmp_path):
    write_inputs(tmp_path, ["a1.csv"])
    cron("batch", "a*.csv", *BATCH, cwd=tmp_path)
    before = digests(tmp_path / "out")
    (tmp_path / "job.toml").write_text('name = "x"\nrobot = "paper6"\ninputs = ["*.csv"]\nrate = 1e300\noutput = "out"\n')
    one_error_line(cron("batch", "job.toml", cwd=tmp_path), 2, "job.toml: rate 1e+300 Hz is more than 1e+06 Hz")
    one_error_line(cron("batch", "a*.csv", *BATCH[:-4], "--rate", "1e300", "--out", "out", cwd=tmp_path), 2, "rate 1e+300 Hz")
    assert digests(tmp_path / "out") == before


FULL_DISK = """
import polars as pl
real = pl.DataFrame.write_parquet
def full_disk(self, file, *args, **kwargs):  # polars' own error, as a full disk gives it
    if "segments" in str(file):
        real(self.head(1), file)
        raise pl.exceptions.ComputeError("parquet: underlying IO error: No space left on device (os error 28)")
    return real(self, file, *args, **kwargs)
pl.DataFrame.write_parquet = full_disk
"""


def test_a_full_disk_during_a_replan_keeps_the_earlier_complete_results(tmp_path):
    write_inputs(tmp_path, ["a1.csv", "a2.csv"])
    assert cron("batch", "a*.csv", *BATCH, cwd=tmp_path).returncode == 0
    before = digests(tmp_path / "out")
    proc = cron("batch", "a*.csv", *BATCH, "--force", cwd=tmp_path, prefix=FULL_DISK)
    line = one_error_line(proc, 1, "cannot write results: ")
    assert line.endswith(f"/out/segments-{part_name('a1.csv')}.parquet: No space left on device"), line
    assert "ok      a2.csv" not in proc.stderr  # the batch stopped at the first write error
    assert digests(tmp_path / "out") == before
    assert not list((tmp_path / "out").glob(".*.tmp"))


def test_a_real_write_limit_in_a_subprocess_is_one_line_and_the_earlier_results_stay(tmp_path):
    """RLIMIT_FSIZE makes the kernel refuse the write (EFBIG), as a full disk refuses it."""
    write_inputs(tmp_path, ["a1.csv"], rows=(40, 41))
    assert cron("plan", "a1.csv", "-r", "paper6", "-c", "C", "--rate", "200", "-o", "out", cwd=tmp_path).returncode == 0
    before = digests(tmp_path / "out")
    limit = "import resource, signal\nsignal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n" \
        "resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))\n"
    write_inputs(tmp_path, ["a1.csv"], seed=5, rows=(40, 41))
    proc = cron("plan", "a1.csv", "-r", "paper6", "-c", "C", "--rate", "200", "-o", "out", cwd=tmp_path, prefix=limit)
    one_error_line(proc, 1, "cannot write results: out/")
    assert proc.stderr.strip().endswith(".parquet: File too large"), proc.stderr
    assert digests(tmp_path / "out") == before


def test_a_write_error_from_the_library_stops_the_batch_in_process(tmp_path, monkeypatch):
    write_inputs(tmp_path, ["a1.csv", "a2.csv"])

    def full(self, file, *args, **kwargs):
        raise OSError(28, "No space left on device", str(file))

    monkeypatch.setattr(pl.DataFrame, "write_parquet", full)
    job = direct_job([str(tmp_path / "*.csv")], "paper6", tmp_path / "out", "C", None, "paper", 0.0, False, False)
    with pytest.raises(WriteError, match=r"cannot write results: .*/out/segments-[0-9a-f]{2}\.parquet: No space left on device"):
        run_batch(prepare(job))


def test_plan_refuses_an_input_that_is_one_of_its_outputs(tmp_path):
    cron("plan", ROOT / "jobs" / "table6.csv", "-r", "paper6", "-o", "out", cwd=tmp_path)
    before = digests(tmp_path / "out")
    one_error_line(cron("plan", "out/samples.parquet", "-r", "paper6", "-o", "out", cwd=tmp_path), 2,
                   "out/samples.parquet: is an output of --out out; an input is never overwritten")
    assert digests(tmp_path / "out") == before


def test_a_damaged_part_of_a_skipped_input_is_planned_again(tmp_path):
    write_inputs(tmp_path, ["a1.csv", "a2.csv"])
    cron("batch", "a*.csv", *BATCH, cwd=tmp_path)
    out = tmp_path / "out"
    samples = source_paths(out, "a1.csv")["samples"]
    good = pl.read_parquet(samples)
    samples.write_bytes(samples.read_bytes()[:-100])  # cut short: no footer
    verify = source_paths(out, "a2.csv")["verify"]
    pl.read_parquet(verify).head(3).write_parquet(verify)  # whole, but not the part that was written
    proc = cron("batch", "a*.csv", *BATCH, "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert [r["status"] for r in json.loads(proc.stdout)["results"]] == ["ok", "ok"]
    assert pl.read_parquet(samples).equals(good)
    pl.scan_parquet(out / "samples*.parquet").collect()
    assert [r["status"] for r in json.loads(cron("batch", "a*.csv", *BATCH, "--json", cwd=tmp_path).stdout)["results"]] \
        == ["skipped", "skipped"]


def test_one_file_named_four_ways_is_one_input(tmp_path):
    write_inputs(tmp_path / "in", ["a.csv"])
    os.symlink(tmp_path / "in" / "a.csv", tmp_path / "link.csv")
    names = ["in/a.csv", str(tmp_path / "in" / "a.csv"), "./in/a.csv", "link.csv"]
    proc = cron("batch", *names, *BATCH, "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["inputs"] == 1 and [r["source"] for r in summary["results"]] == ["in/a.csv"]


def test_a_fifo_input_is_refused_at_once_without_blocking(tmp_path):
    write_inputs(tmp_path, ["a.csv"])
    os.mkfifo(tmp_path / "pipe.csv")
    proc = cron("batch", "a.csv", "pipe.csv", *BATCH, cwd=tmp_path)  # a read of the FIFO would block: timeout
    one_error_line(proc, 2, "input pipe.csv is a FIFO, not a regular file")
    one_error_line(cron("batch", "*.csv", *BATCH, cwd=tmp_path), 2, "input pipe.csv is a FIFO")
    assert not (tmp_path / "out").exists()


def test_a_job_whose_output_folder_holds_its_inputs_says_so(tmp_path):
    write_inputs(tmp_path / "out", ["a.csv"])
    (tmp_path / "job.toml").write_text('name = "j"\nrobot = "paper6"\ninputs = ["out/*.csv"]\noutput = "out"\n')
    one_error_line(cron("batch", "job.toml", cwd=tmp_path), 2, "match only files inside the output folder")
    one_error_line(cron("batch", "out/a.csv", *BATCH, cwd=tmp_path), 2, "input out/a.csv is inside the output folder")


def test_the_closing_table_gives_cycle_times_per_method_as_runs_parquet_does(tmp_path):
    write_inputs(tmp_path, ["a1.csv", "a2.csv", "a3.csv"])
    (tmp_path / "bad.csv").write_text("J1,J2,J3,J4,J5,J6\n0,0,0,0,0,0\n")
    proc = cron("batch", "*.csv", *BATCH, "--json", cwd=tmp_path)
    assert proc.returncode == 1
    by_method = {m["method"]: m for m in json.loads(proc.stdout)["by_method"]}
    runs = pl.read_parquet(tmp_path / "out" / "runs.parquet")
    for method, entry in by_method.items():
        rows = runs.filter((pl.col("method") == method) & (pl.col("status") == "ok")).sort("total_time")
        assert (entry["passed"], entry["failed"]) == (3, 1)
        assert entry["fastest"] == {"source": rows["source"][0], "total_time": rows["total_time"][0]}
        assert entry["slowest"] == {"source": rows["source"][-1], "total_time": rows["total_time"][-1]}
        assert entry["total_time"] == pytest.approx(rows["total_time"].sum(), rel=1e-15)
    text = cron("batch", "*.csv", *BATCH, cwd=tmp_path).stdout
    assert "method      passed failed  fastest (s)  slowest (s)   total (s)" in text
    assert f"proposed         3      1 {by_method['proposed']['fastest']['total_time']:>12.4f}" in text


def test_a_method_that_fails_leaves_the_methods_that_passed(tmp_path, monkeypatch):
    import ptp_tui.api as api

    write_inputs(tmp_path, ["a1.csv"])
    original = api.plan_robot

    def no_reference(robot, positions, method, *args, **kwargs):
        if method == "reference":
            from ptp_tui.errors import PtpError

            raise PtpError("reference cannot plan this")
        return original(robot, positions, method, *args, **kwargs)

    monkeypatch.setattr(api, "plan_robot", no_reference)
    monkeypatch.setattr("ptp_tui.batch.work.plan_together", lambda batch, items: {})
    job = direct_job([str(tmp_path / "a1.csv")], "paper6", tmp_path / "out", "C", ["proposed", "reference"], "paper",
                     0.0, False, True)
    result = run_batch(prepare(job))
    (outcome,) = result.outcomes
    assert outcome.status == "error" and [r.status for r in outcome.rows] == ["ok", "error"]
    assert set(pl.read_parquet(tmp_path / "out" / "segments*.parquet")["method"]) == {"proposed"}
    from ptp_tui.batch.report import summary_json

    assert [(m["passed"], m["failed"]) for m in summary_json(result)["by_method"]] == [(1, 0), (0, 1)]
    assert run_batch(prepare(job)).outcomes[0].rows[1].status == "error"  # planned again, not skipped


@pytest.mark.parametrize(("flags", "message"), [
    (("--executor", "spark"), "--executor must be local or dask (got 'spark')"),
    (("--scheduler", "tcp://nowhere:8786"), "--scheduler needs --executor dask"),
])
def test_bad_executor_flags_are_one_line(tmp_path, flags, message):
    write_inputs(tmp_path, ["a.csv"])
    one_error_line(cron("batch", "a.csv", *BATCH, *flags, cwd=tmp_path), 2, message)
    assert not (tmp_path / "out").exists()
