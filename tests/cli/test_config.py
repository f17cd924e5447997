"""ptp.toml: its search order, its defaults under the command-line flags, and one clear line for a bad one.
Through typer's runner and as a real subprocess (also under cron's bare environment, with no HOME)."""

import os
import subprocess
import sys
from pathlib import Path

import polars as pl
import pytest
from typer.testing import CliRunner

from conftest import ROOT, TABLE6
from ptp_tui.api import plan_robot
from ptp_tui.cli import app
from ptp_tui.config import config_path, search_path
from ptp_tui.errors import PtpError

runner = CliRunner()
BAD = ROOT / "tests" / "data" / "bad"


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A working folder with no config file in it and no config file anywhere else."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("PTP_CONFIG")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.delenv("XDG_CONFIG_HOME", raising=False)
    return tmp_path


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def ptp(*args: object, cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess:
    """Run `ptp ARGS` in a fresh interpreter in `cwd` with exactly the environment `env`."""
    command = [sys.executable, "-m", "ptp_tui", *map(str, args)]
    return subprocess.run(command, capture_output=True, text=True, timeout=180, cwd=cwd, env=env)


def total(output: str) -> str:
    """The last total line: the comparison's when methods are compared, else the plan's."""
    return [line for line in output.splitlines() if line.startswith("total")][-1]


# ---- search order -------------------------------------------------------------------------------------


def test_search_order(project):
    env = {"HOME": str(project / "home")}
    assert config_path(env) is None
    user = write(project / "home" / ".config" / "ptp" / "ptp.toml", "")
    assert config_path(env) == user
    xdg = write(project / "xdg" / "ptp" / "ptp.toml", "")
    assert config_path({**env, "XDG_CONFIG_HOME": str(project / "xdg")}) == xdg
    here = write(project / "ptp.toml", "")
    assert config_path({**env, "XDG_CONFIG_HOME": str(project / "xdg")}) == Path("ptp.toml") and here.is_file()
    named = write(project / "elsewhere.toml", "")
    assert config_path({**env, "PTP_CONFIG": str(named)}) == named


def test_no_home_means_no_user_config(project):
    assert search_path({}) == [Path("ptp.toml")]
    assert search_path({"XDG_CONFIG_HOME": "relative/dir"}) == [Path("ptp.toml")]  # XDG: absolute paths only


def test_ptp_config_naming_a_missing_file_is_an_error(project):
    with pytest.raises(PtpError, match="PTP_CONFIG=nope.toml: no such config file"):
        config_path({"PTP_CONFIG": "nope.toml"})
    write(project / "ptp.toml", 'robot = "nosuchbot"\n')
    assert config_path({"PTP_CONFIG": os.devnull}) == Path(os.devnull)  # /dev/null: no config at all
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "--no-verify"], env={"PTP_CONFIG": os.devnull})
    assert result.exit_code == 0, result.output


# ---- defaults and precedence ---------------------------------------------------------------------------


def test_config_defaults_and_flags_over_them(project, paper6, table6):
    write(project / "ptp.toml", 'robot = "paper6"\nconfig = "A"\nmethod = ["proposed", "reference"]\n')
    result = runner.invoke(app, ["plan", str(TABLE6), "--no-verify"])
    assert result.exit_code == 0, result.output
    a = {m: plan_robot(paper6, table6, m, "A").total_time for m in ("proposed", "reference")}
    assert total(result.output).split()[1:3] == [f"{a['proposed']:.4f}", f"{a['reference']:.4f}"]
    result = runner.invoke(app, ["plan", str(TABLE6), "--no-verify", "-c", "C", "-m", "proposed"])
    c = plan_robot(paper6, table6, "proposed", "C").total_time
    assert result.exit_code == 0 and total(result.output).split()[1] == f"{c:.4f}" and "reference" not in result.output


def test_a_command_table_overrides_the_top_level_and_sets_rate_and_out(project, paper6, table6):
    write(project / "ptp.toml", 'robot = "paper6"\nrate = 10\n[plan]\nrate = 100\nout = "results"\n')
    result = runner.invoke(app, ["plan", str(TABLE6)])
    assert result.exit_code == 0, result.output
    samples = pl.read_parquet(project / "results" / "samples.parquet")
    traj = plan_robot(paper6, table6, "proposed", "C")
    assert samples.filter(pl.col("joint") == "J1").height == traj.sample_times(100.0).size
    result = runner.invoke(app, ["plan", str(TABLE6), "--rate", "0", "-o", "flagged"])
    assert result.exit_code == 0 and not (project / "flagged" / "samples.parquet").exists()


def test_help_shows_the_configured_defaults(project):
    write(project / "ptp.toml", 'robot = "ur5e"\naccel = "coupled"\n')
    text = runner.invoke(app, ["plan", "--help"]).output
    assert "[default: ur5e; required]" in text and "[default: coupled]" in text


def test_a_job_file_is_not_overridden_by_the_config(project):
    job = write(project / "job.toml", f'name = "j"\nrobot = "paper6"\ninputs = ["{TABLE6}"]\noutput = "out"\n')
    write(project / "ptp.toml", 'robot = "ur5e"\nmethod = "reference"\n[batch]\nworkers = 1\nrate = 5\n')
    result = runner.invoke(app, ["batch", str(job)])
    assert result.exit_code == 0, result.output
    assert pl.read_parquet(project / "out" / "segments*.parquet")["method"].unique().to_list() == ["proposed"]
    result = runner.invoke(app, ["batch", str(job), "--robot", "ur5e"])
    assert result.exit_code == 2 and "--robot apply to waypoint files given directly" in result.output


def test_waypoint_files_in_batch_take_the_config(project):
    write(project / "ptp.toml", 'robot = "paper6"\n[batch]\nmethod = "reference"\nout = "nightly"\n')
    result = runner.invoke(app, ["batch", str(TABLE6)])
    assert result.exit_code == 0, result.output
    assert pl.read_parquet(project / "nightly" / "segments*.parquet")["method"].unique().to_list() == ["reference"]


def test_the_tui_on_a_results_folder_ignores_a_configured_robot(project, monkeypatch):
    from ptp_tui.tui.app import PtpApp

    assert runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-o", "res", "--rate", "0"]).exit_code == 0
    write(project / "ptp.toml", 'robot = "ur5e"\n')
    opened = []
    monkeypatch.setattr(PtpApp, "run", lambda self: opened.append(self))
    monkeypatch.setattr("ptp_tui.tui.has_terminal", lambda: True)  # the runner has none
    result = runner.invoke(app, ["tui", "res"])
    assert result.exit_code == 0 and len(opened) == 1, result.output
    assert runner.invoke(app, ["tui", "res", "--robot", "ur5e"]).exit_code == 2


def test_verify_does_not_take_the_top_level_robot(project):
    assert runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6", "-o", "res", "--rate", "0"]).exit_code == 0
    write(project / "ptp.toml", 'robot = "ur5e"\n')
    result = runner.invoke(app, ["verify", "res", "--brief"])
    assert result.exit_code == 0, result.output


# ---- a bad config file: one line naming the file and key, exit 2 -------------------------------------------


BAD_CONFIGS = {  # name: (file, message); the catalogued ones are rows of the README's "Bad input"
    "text rate": ('rate = "abc"\n', "ptp.toml: rate must be a finite number of Hz, at least 0, got 'abc'"),
    "negative rate": ("rate = -1\n", "ptp.toml: rate must be a finite number of Hz, at least 0, got -1"),
    "unknown accel": ('accel = "sideways"\n', "ptp.toml: accel must be one of paper, coupled, got 'sideways'"),
    "unknown method": ('method = ["proposed", "fastest"]\n', "ptp.toml: method must be a method or a list of them"),
    "number switch": ("[plan]\ndegrees = 1\n", "ptp.toml: plan.degrees must be true or false, got 1"),
    "no workers": ("[batch]\nworkers = 0\n", "ptp.toml: batch.workers must be a whole number of processes, at least 1"),
    "unknown key": ('colour = "red"\n', "ptp.toml: unknown key colour (known: accel, blend, config, "),
    "key of another command": ("[plan]\nworkers = 2\n", "ptp.toml: plan.workers: `ptp plan` has no option --workers"),
    "unknown table": ("[plot]\nrate = 2\n", "ptp.toml: unknown table(s) [plot] (known: plan, batch, tui, verify)"),
    "malformed": ('robot = "paper6\n', "ptp.toml: not valid TOML: "),
}
CATALOGUED = ("negative rate", "unknown key", "key of another command", "unknown table", "malformed")


@pytest.mark.parametrize("text,message", BAD_CONFIGS.values(), ids=list(BAD_CONFIGS))
def test_a_bad_config_file_is_one_line(project, text, message):
    write(project / "ptp.toml", text)
    result = runner.invoke(app, ["plan", str(TABLE6), "-r", "paper6"])
    assert result.exit_code == 2 and result.output.startswith(f"error: {message}"), result.output
    assert len(result.output.splitlines()) == 1


def test_the_catalogued_messages_are_the_readmes():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Bad input: what you see"):]
    section = section[: section.find("\n## ", 1)]
    messages = [BAD_CONFIGS[name][1] for name in CATALOGUED] + [VERIFY_YES, MISSING_CONFIG]
    assert not [m for m in messages if m not in section]


VERIFY_YES = "ptp.toml: plan.verify must be true or false, got 'yes'"
MISSING_CONFIG = "PTP_CONFIG=nope.toml: no such config file"


def test_a_bad_config_file_as_a_subprocess(tmp_path):
    write(tmp_path / "ptp.toml", "[plan]\nverify = \"yes\"\n")
    proc = ptp("plan", TABLE6, "-r", "paper6", cwd=tmp_path, env={"PATH": os.environ["PATH"]})
    assert proc.returncode == 2 and proc.stdout == "" and not (tmp_path / "out").exists()
    assert proc.stderr == f"error: {VERIFY_YES}\n"
    proc = ptp("robots", cwd=tmp_path, env={"PATH": os.environ["PATH"], "PTP_CONFIG": "nope.toml"})
    assert proc.returncode == 2 and proc.stderr == f"error: {MISSING_CONFIG}\n"


def test_under_crons_bare_environment(tmp_path):
    """cron runs jobs with a minimal environment; here not even HOME: the project's ptp.toml still applies."""
    write(tmp_path / "ptp.toml", 'robot = "paper6"\n[plan]\nout = "nightly"\nrate = 0\nmethod = ["proposed", "reference"]\n')
    proc = ptp("plan", TABLE6, cwd=tmp_path, env={"PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    segments = pl.read_parquet(tmp_path / "nightly" / "segments.parquet")
    assert sorted(segments["method"].unique().to_list()) == ["proposed", "reference"]
    elsewhere = write(tmp_path / "etc" / "ptp.toml", f'robot = "paper6"\n[plan]\nout = "{tmp_path / "named"}"\nrate = 0\n')
    (tmp_path / "empty").mkdir()
    proc = ptp("plan", TABLE6, cwd=tmp_path / "empty", env={"PATH": "/usr/bin:/bin", "PTP_CONFIG": str(elsewhere)})
    assert proc.returncode == 0 and (tmp_path / "named" / "segments.parquet").is_file(), proc.stderr
