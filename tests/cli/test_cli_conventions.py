"""The conventions users expect of a CLI: -V/--version, -h, shell completion, allowed values in every
--help, --debug after the command, NO_COLOR. Through typer's runner and as a real subprocess (on a pty
where colour is at stake)."""

import os
import pty
import re
import select
import subprocess
import sys
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

import ptp_tui
from conftest import ROOT, TABLE6
from ptp_tui import names
from ptp_tui.cli import app

runner = CliRunner()
BAD = ROOT / "tests" / "data" / "bad"
COMMANDS = sorted(typer.main.get_command(app).commands)
SGR = re.compile(r"\x1b\[([0-9;]*)m")


def ptp(*args: object, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    """Run `ptp ARGS` in a fresh interpreter."""
    return subprocess.run(
        [sys.executable, "-m", "ptp_tui", *map(str, args)], capture_output=True, text=True, timeout=180,
        env={**os.environ, **(env or {})},
    )


def on_a_terminal(*args: object, env: dict[str, str]) -> tuple[int, str]:
    """Run `ptp ARGS` with stdout and stderr on a pseudo-terminal; its exit code and everything it printed."""
    leader, follower = pty.openpty()
    proc = subprocess.Popen(
        [sys.executable, "-m", "ptp_tui", *map(str, args)], stdin=subprocess.DEVNULL, stdout=follower, stderr=follower,
        env={**os.environ, "TERM": "xterm-256color", "COLUMNS": "100", **env},
    )
    os.close(follower)
    chunks = []
    while True:
        ready, _, _ = select.select([leader], [], [], 180)
        try:
            chunk = os.read(leader, 65536) if ready else b""
        except OSError:  # the terminal closed with the process
            chunk = b""
        if not chunk:
            break
        chunks.append(chunk)
    os.close(leader)
    return proc.wait(timeout=60), b"".join(chunks).decode(errors="replace")


def colours(text: str) -> list[str]:
    """The SGR escape sequences in `text` that set a foreground or background colour."""
    found = []
    for params in SGR.findall(text):
        codes = [int(c) for c in params.split(";") if c]
        if any(30 <= c <= 38 or 40 <= c <= 48 or 90 <= c <= 97 or 100 <= c <= 107 for c in codes):
            found.append(params)
    return found


# ---- --version, -h, completion -------------------------------------------------------------------


@pytest.mark.parametrize("flag", ["--version", "-V"])
def test_version_flags_print_the_package_version(flag):
    result = runner.invoke(app, [flag])
    assert result.exit_code == 0 and result.output == f"ptp {ptp_tui.__version__}\n"
    proc = ptp(flag)
    assert proc.returncode == 0 and proc.stdout == f"ptp {ptp_tui.__version__}\n" and proc.stderr == ""


def test_the_version_is_the_installed_distribution_version():
    from importlib.metadata import version

    assert ptp_tui.__version__ == version("ptp_tui")


@pytest.mark.parametrize("command", [[], *([c] for c in COMMANDS)])
def test_dash_h_is_help_on_every_command(command):
    long, short = runner.invoke(app, [*command, "--help"]), runner.invoke(app, [*command, "-h"])
    assert long.exit_code == short.exit_code == 0
    assert short.output == long.output and "-h, --help" in short.output


def test_dash_h_as_a_subprocess():
    proc = ptp("plan", "-h")
    assert proc.returncode == 0 and proc.stdout.startswith("Usage: ptp plan") and proc.stderr == ""


def test_shell_completion_is_offered_and_completes_the_allowed_values():
    assert "--install-completion" in runner.invoke(app, ["--help"]).output
    script = ptp("--show-completion", "bash", env={"SHELL": "/bin/bash"})
    assert script.returncode == 0 and "_ptp_completion" in script.stdout
    complete = {"_PTP_COMPLETE": "complete_bash", "COMP_WORDS": "ptp plan x.csv --method ", "COMP_CWORD": "4"}
    assert ptp(env=complete).stdout.split() == list(names.METHOD_NAMES)
    complete.update(COMP_WORDS="ptp batch --accel c", COMP_CWORD="3")
    assert ptp(env=complete).stdout.split() == ["coupled"]


def test_install_completion_sets_up_bash_to_complete_ptp(tmp_path):
    """--install-completion in a fresh HOME, then bash sourcing what it installed completes --accel."""
    home = {"HOME": str(tmp_path), "SHELL": "/bin/bash"}
    proc = ptp("--install-completion", "bash", env=home)
    assert proc.returncode == 0 and "completion installed" in proc.stdout
    script = tmp_path / ".bash_completions" / "ptp.sh"
    assert f"source '{script}'" in (tmp_path / ".bashrc").read_text()
    venv_bin = str(Path(sys.executable).parent)
    words = 'COMP_WORDS=(ptp plan x.csv --accel ""); COMP_CWORD=4; _ptp_completion ptp; echo "${COMPREPLY[@]}"'
    bash = subprocess.run(
        ["bash", "-c", f"source '{script}'; {words}"], capture_output=True, text=True, timeout=60,
        env={**os.environ, **home, "PATH": f"{venv_bin}:{os.environ['PATH']}"},
    )
    assert bash.stdout.split() == list(names.ACCEL_NAMES), bash.stderr


# ---- allowed values in --help ----------------------------------------------------------------------


def test_the_cli_names_are_the_librarys():
    from ptp_tui.api import METHODS
    from ptp_tui.continuous import BLENDS
    from ptp_tui.limits import ACCEL_MODES

    assert (names.METHOD_NAMES, names.ACCEL_NAMES, names.BLEND_NAMES) == (METHODS, ACCEL_MODES, BLENDS)


@pytest.mark.parametrize("command", ["plan", "batch", "tui"])
def test_help_shows_the_allowed_values(command):
    text = runner.invoke(app, [command, "--help"]).output
    assert "--method [proposed|reference|continuous]" in text
    assert "--accel [paper|coupled]" in text
    assert "--blend [through|zone]" in text


@pytest.mark.parametrize("command", [*([c] for c in COMMANDS), ["robot", "init"], ["robot", "check"]])
def test_no_option_or_argument_shows_a_python_type(command):
    text = runner.invoke(app, [*command, "--help"]).output
    assert "Options:" in text and not re.search(r"<(list\[\w+\]|str|int|float|bool|path)>", text), text


# ---- --debug after the command ----------------------------------------------------------------------


def test_debug_after_the_command_shows_the_traceback():
    proc = ptp("plan", BAD / "text_cell.csv", "-r", "paper6", "--debug")
    assert proc.returncode == 1 and "Traceback" in proc.stderr and "PtpError" in proc.stderr
    plain = ptp("plan", BAD / "text_cell.csv", "-r", "paper6")
    assert plain.returncode == 1 and plain.stderr.startswith("error: ") and len(plain.stderr.splitlines()) == 1


def test_debug_is_accepted_before_or_after_and_does_not_stick():
    from ptp_tui.errors import PtpError

    for args in (["--debug", "plan", str(BAD / "text_cell.csv"), "-r", "paper6"],
                 ["plan", str(BAD / "text_cell.csv"), "--debug", "-r", "paper6"]):
        result = runner.invoke(app, args)
        assert isinstance(result.exception, PtpError), result.output
    result = runner.invoke(app, ["plan", str(BAD / "text_cell.csv"), "-r", "paper6"])
    assert result.exit_code == 1 and "error: " in result.output and result.exception.__class__ is SystemExit


def test_debug_after_a_double_dash_is_an_argument():
    result = runner.invoke(app, ["plan", "-r", "paper6", "--", "--debug"])
    assert result.exit_code == 1 and "--debug: no such waypoint file" in result.output


def test_a_good_plan_is_unchanged_by_debug():
    args = ["plan", str(TABLE6), "-r", "paper6", "--no-verify"]
    assert runner.invoke(app, [*args, "--debug"]).output == runner.invoke(app, args).output


# ---- usage errors: one line ----------------------------------------------------------------------------

USAGE_ERRORS = {
    "not a number": (["--rate", "abc"], "error: Invalid value for '--rate': Input should be a valid number, "
                     "unable to parse string as a number (see ptp plan -h)"),
    "unknown flag": (["--bogus"], "error: No such option: --bogus"),
    "missing robot": (["-r"], "error: Option '-r' requires an argument (see ptp plan -h)"),
}


@pytest.mark.parametrize("args,line", USAGE_ERRORS.values(), ids=list(USAGE_ERRORS))
def test_a_usage_error_is_one_line(tmp_path, args, line):
    proc = ptp("plan", BAD / "good_paper6.csv", "-o", tmp_path / "out", *args)
    assert proc.returncode == 2 and len(proc.stderr.splitlines()) == 1 and proc.stderr.startswith(line), proc.stderr
    assert proc.stdout == "" and not (tmp_path / "out").exists()


def test_usage_errors_of_the_group_and_through_the_runner():
    proc = ptp("plna")
    assert proc.returncode == 2 and proc.stderr == "error: No such command 'plna'. Did you mean 'plan'? (see ptp -h)\n"
    result = runner.invoke(app, ["plan", str(TABLE6)])
    assert result.exit_code == 2 and result.output == "error: Missing option '--robot' / '-r' (see root plan -h)\n"
    assert ptp("plan", TABLE6).stderr == "error: Missing option '--robot' / '-r' (see ptp plan -h)\n"


# ---- NO_COLOR -------------------------------------------------------------------------------------------


def test_the_error_line_is_red_on_a_terminal_unless_no_color():
    code, text = on_a_terminal("plan", BAD / "text_cell.csv", "-r", "paper6", env={"NO_COLOR": ""})
    assert code == 1 and colours(text) and "error: " in text
    code, text = on_a_terminal("plan", BAD / "text_cell.csv", "-r", "paper6", env={"NO_COLOR": "1"})
    assert code == 1 and not colours(text) and not SGR.search(text) and text.startswith("error: ")


def test_no_color_through_the_runner():
    args = ["plan", str(BAD / "text_cell.csv"), "-r", "paper6"]
    assert "\x1b[" in runner.invoke(app, args, color=True).output
    assert "\x1b[" not in runner.invoke(app, args, color=True, env={"NO_COLOR": "1"}).output


def test_batch_progress_has_no_colour_under_no_color(tmp_path):
    inputs = [BAD / "good_paper6.csv", BAD / "text_cell.csv"]
    code, text = on_a_terminal("batch", *inputs, "-r", "paper6", "-o", tmp_path / "a", env={"NO_COLOR": ""})
    assert code == 1 and colours(text)  # the failed input's line is red, the bar coloured
    code, text = on_a_terminal("batch", *inputs, "-r", "paper6", "-o", tmp_path / "b", env={"NO_COLOR": "1"})
    assert code == 1 and not colours(text) and "2/2" in text


def test_the_tui_is_monochrome_under_no_color(monkeypatch):
    from ptp_tui.tui.app import PtpApp
    from ptp_tui.tui.session import Session

    monkeypatch.setenv("NO_COLOR", "1")
    assert PtpApp(Session()).no_color
    monkeypatch.delenv("NO_COLOR")
    assert not PtpApp(Session()).no_color
