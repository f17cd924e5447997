"""What a whole `ptp` process spends besides its work: no pydantic at start (typer's value adapters,
0.07 to 0.1 s), the cyclic collector run after 100,000 new objects rather than 700 (0.05 s of a 200,000-segment
plan), no walk of every object by Python's collections at exit (0.07 to 0.1 s)."""

import subprocess
import sys

RUN = "import sys\nfrom ptp_tui.cli import main\nsys.argv = ['ptp', *sys.argv[1:]]\n"
WAYPOINTS = "J1,J2,J3,J4,J5,J6\n0,0,0,0,0,0\n1,1,1,1,1,1\n"
PLAN = ["plan", "w.csv", "-r", "paper6", "--rate", "0", "--no-verify", "-o", "out", "-m", "proposed"]


def run(tmp_path, code: str, *args: str) -> subprocess.CompletedProcess:
    (tmp_path / "w.csv").write_text(WAYPOINTS)
    return subprocess.run([sys.executable, "-c", code, *args], cwd=tmp_path, capture_output=True, text=True, timeout=120)


def test_plan_loads_no_pydantic(tmp_path) -> None:
    """A whole `ptp plan` with --out, and its --help, run without importing pydantic."""
    code = RUN + "try:\n    main()\nfinally:\n    print('pydantic' in sys.modules, file=sys.stderr)"
    for args in (PLAN, ["plan", "-h"]):
        proc = run(tmp_path, code, *args)
        assert proc.returncode == 0 and proc.stderr.strip() == "False", proc.stderr


def test_the_objects_left_at_exit_are_frozen(tmp_path) -> None:
    """After the command (and its output) the objects left are frozen, out of the collections at exit; a failed
    command too. The collector ran at its raised threshold."""
    code = "import atexit, gc\n" + RUN + (
        "atexit.register(lambda: print(gc.get_freeze_count() > 0, gc.get_threshold()[0], file=sys.stderr))\nmain()"
    )
    done = run(tmp_path, code, *PLAN)
    assert done.returncode == 0 and done.stderr.strip() == "True 100000", done.stderr
    assert "wrote out/segments.parquet" in done.stdout
    refused = run(tmp_path, code, "plan", "missing.csv", "-r", "paper6")
    assert refused.returncode == 1 and refused.stderr.splitlines()[-1] == "True 100000", refused.stderr
