"""The compiled RNEA where numba has nowhere to cache its machine code (a read-only install, no writable home):
a verified UR5e plan still exits 0 with nothing on stderr; numba compiles in the process instead."""

import shutil
import subprocess
import sys

from helpers import CRON_ENV, ROOT

# Run the package copy, not the installed one (an editable install's import hook would find that first).
FIRST = "import sys; sys.meta_path[:] = [f for f in sys.meta_path if 'editable' not in repr(f)]; sys.path.insert(0, {code!r})"
MAIN = "; sys.argv = ['ptp', *sys.argv[1:]]; from ptp_tui.cli import main; main()"


def test_no_writable_cache_folder_plans_and_verifies_quietly(tmp_path):
    code = tmp_path / "install"
    shutil.copytree(ROOT / "ptp_tui", code / "ptp_tui", ignore=shutil.ignore_patterns("__pycache__"))
    (code / "ptp_tui" / "__pycache__").write_text("")  # numba cannot make its cache folder beside rnea.py, even as root
    env = {**CRON_ENV, "HOME": "/dev/null"}  # nor under the home folder: ~/.cache is not a folder
    proc = subprocess.run(
        [sys.executable, "-c", FIRST.format(code=str(code)) + MAIN, "plan", str(ROOT / "jobs" / "generated" / "ur5e_002.csv"),
         "-r", str(ROOT / "robots" / "ur5e"), "--accel", "coupled", "--out", str(tmp_path / "out")],
        cwd=tmp_path, env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert (tmp_path / "out" / "verify.parquet").is_file()
    assert not list((code / "ptp_tui").rglob("*.nbi"))  # nothing was cached anywhere in the install
