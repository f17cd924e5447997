"""Start-up: whole-process wall time of `ptp --help`, `ptp plan` and `ptp tui` to its first screen.

Each command runs as a fresh process (the venv's `ptp`), several times; the table gives the
fastest and the median wall time and the peak RSS (os.wait4). A run under `python -X
importtime` lists which heavy libraries each command loads: `ptp plan` must load neither
textual nor plotext. `ptp tui` runs in a pseudo-terminal of 120x40; its first screen is
the first output holding the app's title and Table 6's first segment time, and it is
complete when the footer's key bindings are drawn too; then `q` quits it.

    python tests/benchmarks/bench_startup.py [--runs 10] [--json PATH]
"""

from __future__ import annotations

import argparse
import fcntl
import os
import pty
import select
import statistics
import struct
import subprocess
import sys
import tempfile
import termios
import time
from pathlib import Path

import numpy as np

from benchlib import ROOT, report

PTP = str(Path(sys.executable).with_name("ptp"))
TABLE6 = str(ROOT / "jobs" / "table6.csv")
HEAVY = ("textual", "plotext", "rich", "polars", "pinocchio", "ruckig", "pydantic")
SIZE = (40, 120)  # rows, columns of the TUI's terminal
FIRST_SCREEN = (b"ptp_tui", b"1.4673")  # the title, and Table 6's first segment time (README) in the table
FOOTER = b"Quit"
TIMEOUT = 60.0  # s


def timed_run(args: list[str]) -> tuple[float, int]:
    """Wall time (s) and peak RSS (bytes) of one run of `ptp args`, which must succeed."""
    start = time.perf_counter()
    child = subprocess.Popen([PTP, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=ROOT)
    _, status, usage = os.wait4(child.pid, 0)
    seconds = time.perf_counter() - start
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        raise SystemExit(f"ptp {' '.join(args)} failed: {child.stderr.read().decode()}")
    return seconds, usage.ru_maxrss * 1024


def heavy_imports(args: list[str]) -> list[str]:
    """Which of HEAVY `python -X importtime ARGS` imports (ARGS: `-m ptp_tui plan ...` or `-c CODE`)."""
    done = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True, text=True, cwd=ROOT)
    names = {line.rsplit("|", 1)[-1].strip() for line in done.stderr.splitlines() if line.startswith("import time:")}
    return [h for h in HEAVY if h in names]


def tui_run() -> tuple[float, float, int]:
    """Seconds to the TUI's first screen and to its footer, and its peak RSS, in a 120x40 pseudo-terminal."""
    start = time.perf_counter()
    pid, fd = pty.fork()
    if pid == 0:  # the child: the TUI on the pseudo-terminal
        os.environ["TERM"] = "xterm-256color"
        os.chdir(ROOT)
        os.execv(PTP, [PTP, "tui"])
    fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", *SIZE, 0, 0))
    output, first, footer = b"", None, None
    while footer is None and time.perf_counter() - start < TIMEOUT:
        if select.select([fd], [], [], 0.01)[0]:
            output += os.read(fd, 1 << 16)
            now = time.perf_counter() - start
            first = first or (now if all(m in output for m in FIRST_SCREEN) else None)
            footer = now if first and FOOTER in output else None
    os.write(fd, b"q")
    usage = None
    while usage is None:  # drain the terminal until the app has quit
        try:
            if select.select([fd], [], [], 0.05)[0]:
                os.read(fd, 1 << 16)
        except OSError:  # the terminal closed: the app is exiting
            usage = os.wait4(pid, 0)[2]
            break
        reaped, _, done = os.wait4(pid, os.WNOHANG)
        usage = done if reaped else None
    os.close(fd)
    if footer is None:
        raise SystemExit("ptp tui did not show its first screen")
    return first, footer, usage.ru_maxrss * 1024


def ur5e_file(folder: Path) -> str:
    """A waypoint file of 8 random UR5e configurations (rad), for a plan that loads pinocchio."""
    rng = np.random.default_rng(3)
    q = rng.uniform([-3.1, -3.1, -2.8, -3.1, -3.1, -3.1], [3.1, 0.0, 2.8, 3.1, 3.1, 3.1], (8, 6))
    path = folder / "ur5e.csv"
    path.write_text("\n".join(",".join(f"{x:.6f}" for x in row) for row in q) + "\n", encoding="utf-8")
    return str(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10, help="runs of each command")
    parser.add_argument("--json", help="write the table here (default: results/startup.json)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        commands = {
            "ptp --help": ["--help"],
            "ptp plan jobs/table6.csv (README example: paper6 C, both methods, verified, --out)":
                ["plan", TABLE6, "--robot", "paper6", "--config", "C", "-m", "proposed", "-m", "reference",
                 "--out", str(folder / "table6")],
            "ptp plan jobs/table6.csv (proposed, no --out)": ["plan", TABLE6, "--robot", "paper6", "--config", "C"],
            "ptp plan ur5e, 8 waypoints (coupled, verified, --out)":
                ["plan", ur5e_file(folder), "--robot", "ur5e", "--accel", "coupled", "--out", str(folder / "ur5e")],
        }
        rows = []
        for label, argv in commands.items():
            runs = [timed_run(argv) for _ in range(args.runs)]
            seconds = [s for s, _ in runs]
            rows.append({"command": label, "runs": args.runs, "min_s": min(seconds),
                         "median_s": statistics.median(seconds), "peak_rss_mib": max(r for _, r in runs) / 2**20,
                         "heavy_imports": ", ".join(heavy_imports(["-m", "ptp_tui", *argv])) or "none"})
    tui = [tui_run() for _ in range(max(1, args.runs // 2))]
    rows.append({"command": "ptp tui (Table 6), first screen", "runs": len(tui), "min_s": min(t[0] for t in tui),
                 "median_s": statistics.median(t[0] for t in tui), "peak_rss_mib": max(t[2] for t in tui) / 2**20,
                 "heavy_imports": ", ".join(heavy_imports(["-c", "import ptp_tui.cli, ptp_tui.tui.app"]))})
    rows.append({"command": "ptp tui (Table 6), footer drawn", "runs": len(tui), "min_s": min(t[1] for t in tui),
                 "median_s": statistics.median(t[1] for t in tui)})
    columns = {"command": "", "runs": "d", "min_s": ".3f", "median_s": ".3f", "peak_rss_mib": ".0f",
               "heavy_imports": ""}
    plan_row = rows[1]
    light = not {"textual", "plotext"} & set(plan_row["heavy_imports"].split(", "))
    extra = {"target": "ptp plan on the bundled example < 1 s whole process, without textual or plotext",
             "met": plan_row["median_s"] < 1.0 and light}
    report("startup", "Start-up: whole-process wall time", rows, columns, extra, args.json)


if __name__ == "__main__":
    main()
