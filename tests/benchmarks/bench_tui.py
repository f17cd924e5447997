"""The TUI at real size: seconds to the first screen and milliseconds per key (issue 12's goals: under 2 s, 100 ms).

First screen: the whole `ptp tui` process in an 80x24 pseudo-terminal, from its start to the first
output holding the chosen segment's line and the footer (wall seconds, and the CPU seconds of the UI
process, steadier on a shared machine; runs of the two trees alternate), on
  - a 500-waypoint UR5e file (`--accel coupled`, every method), against the same command of the
    previous code (`git archive REF`, default main, run from a temporary copy) and against the plain
    `ptp plan` of the same file (the peer: planning and printing, no screen);
  - a batch folder of 10,000 inputs (both methods, 20,000 runs; written once into a cache folder with
    the batch layout: one segments part per input and runs.parquet), against the previous code too.
Keys: in one process for each tree and input (the 500-waypoint file, the batch folder), through Textual's
Pilot, the time from a key press to the screen being idle again, for each key of the main screen, twice
(the first round holds each view's first appearance); the keys start 3 s after the first screen, as a
person reads it first (workers run beside it, not counted).

    python tests/benchmarks/bench_tui.py [--ref main] [--runs 3] [--json PATH]
"""

from __future__ import annotations

import argparse
import asyncio
import fcntl
import json
import os
import pty
import select
import statistics
import struct
import subprocess
import sys
import tarfile
import tempfile
import termios
import time
from io import BytesIO
from pathlib import Path

import numpy as np

from benchlib import ROOT, UR5E_HIGH, UR5E_LOW, report

SIZE = (24, 80)  # rows, columns
MARKERS = (b"segment 1/", b"Quit")  # the context line of the chosen run, and the footer
TIMEOUT = 120.0  # s; the previous code may take far longer on these inputs: then "> 120"
CACHE = Path(tempfile.gettempdir()) / "ptp_bench_tui"
READ = 3.0  # s from the first screen to the first key
KEYS = ("right_square_bracket", "left_square_bracket", "down", "up", "right_curly_bracket", "2", "3", "v", "j",
        "z", "z", "4", "5", "1", "question_mark", "escape")
JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")


def ur5e_file(n: int) -> Path:
    """`n` random UR5e configurations (rad, in the ranges jobs/generate.py draws from)."""
    path = CACHE / f"ur5e_{n}.csv"
    if not path.exists():
        q = np.random.default_rng(12).uniform(UR5E_LOW, UR5E_HIGH, (n, 6))
        path.parent.mkdir(parents=True, exist_ok=True)
        lines = [",".join(JOINTS), *(",".join(f"{x:.6f}" for x in row) for row in q)]
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def batch_folder(n: int) -> Path:
    """A batch output folder of `n` inputs (3 random paper6 waypoints each, both methods), as `ptp batch` lays
    it out; written once (a real `ptp batch` of 10,000 files takes minutes on this machine)."""
    from ptp_tui.api import plan_robot
    from ptp_tui.dataset import HASH_KEY, part_name
    from ptp_tui.results import RunParameters, RunRow, run_parameters, runs_frame, segments_frame, write_atomic
    from ptp_tui.robot import load_robot

    import polars as pl

    out = CACHE / f"batch_parts_{n}"  # batch_<n> held the earlier layout, one file per input
    if (out / "runs.parquet").exists():
        return out
    out.mkdir(parents=True, exist_ok=True)
    bot = load_robot("paper6")
    run = run_parameters(bot, "C", "paper")
    rng = np.random.default_rng(5)
    rows, parts = [], {}
    for i in range(n):
        source = f"inputs/path_{i:05d}.csv"
        trajs = [plan_robot(bot, rng.uniform(-1, 1, (3, 6)), m, "C") for m in ("proposed", "reference")]
        parts.setdefault(part_name(source), {})[source] = pl.concat([segments_frame(t, source, run) for t in trajs])
        listed = RunParameters(robot="paper6", config="C")
        rows += [RunRow(source, t.method, "ok", listed, n_segments=t.n_segments, total_time=t.total_time) for t in trajs]
    for part, frames in parts.items():
        hashes = json.dumps(dict.fromkeys(sorted(frames), "bench"))
        write_atomic(pl.concat(list(frames.values())), out / f"segments-{part}.parquet", {HASH_KEY: hashes})
    write_atomic(runs_frame(rows), out / "runs.parquet")
    return out


def previous_code(ref: str, into: Path) -> Path:
    """The project's files at git `ref`, extracted into `into` (the checkout is not touched)."""
    data = subprocess.run(["git", "archive", ref], cwd=ROOT, capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(into, filter="data")
    return into


def first_screen(args: list[str], code: Path) -> tuple[float | None, float]:
    """Wall seconds from starting `python -m ptp_tui ARGS` (its package from `code`) in a pseudo-terminal to its
    first screen (None if it takes more than TIMEOUT), and the CPU seconds the UI process spent until then (on a
    shared machine the steadier figure). Then a kill of its process group ends it and its planning children."""
    start = time.perf_counter()
    pid, fd = pty.fork()
    if pid == 0:
        os.environ.update(TERM="xterm-256color", PYTHONPATH=str(code))
        os.chdir(code)
        os.execv(sys.executable, [sys.executable, "-m", "ptp_tui", *args])
    fcntl.ioctl(fd, termios.TIOCSWINSZ, struct.pack("HHHH", *SIZE, 0, 0))
    output, seen = b"", None
    while seen is None and time.perf_counter() - start < TIMEOUT:
        if select.select([fd], [], [], 0.01)[0]:
            try:
                output += os.read(fd, 1 << 16)
            except OSError:
                break
            seen = time.perf_counter() - start if all(m in output for m in MARKERS) else None
    os.killpg(pid, 9)  # pty.fork made the UI a session leader: its forked workers share its group
    usage = os.wait4(pid, 0)[2]
    os.close(fd)
    return seen, usage.ru_utime + usage.ru_stime


def plain_plan(path: Path) -> float:
    """Wall seconds of `ptp plan PATH` on the UR5e, every method (the peer: the same planning, no screen)."""
    start = time.perf_counter()
    args = ["plan", str(path), "-r", "ur5e", "--accel", "coupled", "-m", "proposed", "-m", "reference", "--rate", "0"]
    subprocess.run([sys.executable, "-m", "ptp_tui", *args], cwd=ROOT, capture_output=True)
    return time.perf_counter() - start


def key_times(path: Path) -> dict[str, list[tuple[float, float]]]:
    """Wall and CPU milliseconds of this process from each key press to an idle screen, through Pilot, on
    `path` (a waypoint file or a results folder; CPU time leaves out other work on a shared machine, and the
    children that plan and verify)."""
    from ptp_tui.tui.app import PtpApp
    from ptp_tui.tui.session import Session

    session = Session()
    if path.is_dir():
        session.add_results(path)
    else:
        session.add_waypoints(path, "ur5e", accel="coupled", later=True)
    times: dict[str, list[tuple[float, float]]] = {}

    async def main() -> None:
        app = PtpApp(session)
        app.animation_level = "none"
        async with app.run_test(size=SIZE[::-1]) as pilot:
            await pilot.pause()
            await pilot.pause(READ)
            for _ in range(2):
                for key in KEYS:
                    start, cpu = time.perf_counter(), time.process_time()
                    await pilot.press(key)
                    await pilot.pause()
                    spent = (time.perf_counter() - start, time.process_time() - cpu)
                    times.setdefault(key, []).append((1000 * spent[0], 1000 * spent[1]))
            app.workers.cancel_all()

    asyncio.run(main())
    return times


def keys_in(code: Path, path: Path) -> dict[str, list[tuple[float, float]]]:
    """`key_times(path)` measured in a fresh process whose ptp_tui is the package in `code`."""
    env = {**os.environ, "PYTHONPATH": str(code)}
    done = subprocess.run([sys.executable, __file__, "--keys", str(path)], cwd=code, env=env, capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout.splitlines()[-1])


def median(values: list[float | None]) -> float | None:
    done = [v for v in values if v is not None]
    return statistics.median(done) if len(done) == len(values) else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ref", default="main", help="git ref of the previous code to compare with")
    parser.add_argument("--runs", type=int, default=3, help="runs of each first-screen measurement")
    parser.add_argument("--json", help="write the table here (default: results/tui.json)")
    parser.add_argument("--keys", help=argparse.SUPPRESS)  # in a child: print key_times(KEYS) as JSON
    args = parser.parse_args()
    if args.keys:
        print(json.dumps(key_times(Path(args.keys))))
        return
    waypoints, batch = ur5e_file(500), batch_folder(10_000)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        before = previous_code(args.ref, Path(tmp))
        cases = {
            "500 UR5e waypoints, every method": ["tui", str(waypoints), "-r", "ur5e", "--accel", "coupled"],
            "batch folder, 10,000 inputs (20,000 runs)": ["tui", str(batch)],
        }
        for label, argv in cases.items():
            runs = [(first_screen(argv, ROOT), first_screen(argv, before)) for _ in range(args.runs)]  # alternating
            for i, clock in enumerate(("wall", "CPU of the UI process")):
                now, was = (median([r[k][i] for r in runs]) for k in (0, 1))
                rows.append({"what": f"first screen, {clock}: {label}", "unit": "s", "this": now, args.ref: was,
                             "ratio": now / was if now and was else None})
    plan = statistics.median(plain_plan(waypoints) for _ in range(args.runs))
    rows.append({"what": "peer: ptp plan of the 500 waypoints (proposed, reference; verified)", "unit": "s",
                 "this": plan, "ratio": rows[0]["this"] / plan if rows[0]["this"] else None})
    shown = len(rows) - 1  # the first-screen rows
    slowest, cpu_slowest = {}, []
    for name, path in (("500 waypoints", waypoints), ("batch folder", batch)):
        with tempfile.TemporaryDirectory() as tmp:
            keys, was = keys_in(ROOT, path), keys_in(previous_code(args.ref, Path(tmp)), path)
        for i, clock in enumerate(("wall", "CPU")):
            every, before = ([t[i] for ts in k.values() for t in ts] for k in (keys, was))
            for what, pick in (("median", statistics.median), ("slowest", max)):
                now, then = pick(every), pick(before)
                rows.append({"what": f"key press to idle screen, {name}, {clock}: {what} of {len(every)}",
                             "unit": "ms", "this": now, args.ref: then, "ratio": now / then})
        cpu_slowest.append(rows[-1]["this"])
        slowest[name] = {k: [round(max(t[i] for t in v), 1) for i in (0, 1)] for k, v in keys.items()}
    columns = {"what": "", "unit": "", "this": ".3f", args.ref: ".3f", "ratio": ".3f"}
    extra = {"target": "first screen < 2 s on both; every key < 100 ms (CPU)", "key_ms_slowest_wall_cpu": slowest,
             "met": all(r["this"] is not None and r["this"] < 2.0 for r in rows[:shown:2]) and max(cpu_slowest) < 100}
    report("tui", "TUI: first screen (s) and keys, against the previous code in the same run", rows, columns,
           extra, args.json)
    for name, keys in slowest.items():
        print(f"slowest ms per key, {name} (wall, CPU):", keys)


if __name__ == "__main__":
    main()
