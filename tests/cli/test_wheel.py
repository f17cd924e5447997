"""A built wheel carries the bundled robots and jobs: installed into a fresh venv (its dependencies borrowed
from the test interpreter's site-packages, so no download), `ptp robots` and the Table 6 plan work from a
folder outside the repository."""

import json
import shutil
import site
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from helpers import ROOT


def run(*command: object, cwd: Path | None = None) -> subprocess.CompletedProcess:
    proc = subprocess.run([*map(str, command)], capture_output=True, text=True, timeout=600, cwd=cwd)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """A fresh venv with the wheel of this checkout installed (no editable finder, no repository on the path)."""
    root = tmp_path_factory.mktemp("wheel")
    source = root / "source"  # a copy, so the build leaves no build/ folder in the checkout
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(".*", "build", "*.egg-info", "__pycache__", "out"))
    run(sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", root / "dist", source)
    wheel = next((root / "dist").glob("ptp_tui-*.whl"))
    venv = root / "venv"
    run(sys.executable, "-m", "venv", "--without-pip", venv)
    python = venv / "bin" / "python"
    purelib = Path(run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])").stdout.strip())
    deps = [p for p in {sysconfig.get_paths()["purelib"], *site.getsitepackages()} if Path(p).is_dir()]
    # their .pth files too (pinocchio's cmeel prefix); this checkout's editable finder only comes after the wheel
    (purelib / "deps.pth").write_text("".join(f"import site; site.addsitedir({p!r})\n" for p in deps))
    run(sys.executable, "-m", "pip", "--python", python, "install", "--no-deps", "--no-index", "-q", wheel)
    work = root / "elsewhere"
    work.mkdir()
    return venv, work


def test_the_wheel_holds_the_robots_and_jobs_and_not_the_repository(installed):
    venv, work = installed
    where = run(venv / "bin" / "python", "-c", "import ptp_tui, ptp_tui.robot_path as r; "
                "print(ptp_tui.__file__); print(r.package_data('robots')); print(r.package_data('jobs'))", cwd=work)
    package, robots, jobs = map(Path, where.stdout.split())
    assert package.is_relative_to(venv) and robots.is_relative_to(venv) and jobs.is_relative_to(venv)
    assert (robots / "ur5e" / "ur5e.urdf").is_file() and (jobs / "table6.csv").is_file()


def test_ptp_robots_and_the_table6_plan_from_outside_the_repository(installed):
    venv, work = installed
    ptp = venv / "bin" / "ptp"
    listed = json.loads(run(ptp, "robots", "--json", cwd=work).stdout)
    assert [(r["name"], r["origin"], r["error"]) for r in listed] == [
        ("paper6", "bundled", None), ("puma560", "bundled", None), ("ur5e", "bundled", None)]
    jobs = Path(listed[0]["folder"]).parent.parent / "jobs"
    planned = run(ptp, "plan", jobs / "table6.csv", "-r", "paper6", "--json", "--out", work / "out", cwd=work)
    summary = json.loads(planned.stdout)
    here = json.loads(run(sys.executable, "-m", "ptp_tui", "plan", ROOT / "jobs" / "table6.csv", "-r", "paper6",
                          "--json", cwd=ROOT).stdout)
    assert summary["robot"] == "paper6" and summary["config"] == "C"
    assert summary["trajectories"] == [{**t, "source": str(jobs / "table6.csv")} for t in here["trajectories"]]
    assert (work / "out" / "samples.parquet").is_file()
