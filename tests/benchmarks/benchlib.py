"""Shared pieces of the benchmark scripts: random problems, timing, the machine, tables and JSON."""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from importlib import metadata
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ptp_tui.planner import SegmentLimits

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results"
ROOT = HERE.parent.parent
JOINTS = tuple(f"j{i + 1}" for i in range(6))
# Ranges of the random problems: steps of industrial joints, and limits spanning the paper's
# robot (Tables 3 to 5: 0.8 to 6 rad/s, 2 to 30 rad/s^2, jerk = acceleration / 0.02 to 0.2 s).
STEP = 3.0  # rad, largest step of one joint between two waypoints
VELOCITY = (0.5, 6.0)  # rad/s
ACCELERATION = (2.0, 30.0)  # rad/s^2
ACCEL_TIME = (0.02, 0.2)  # s, jerk = acceleration / accel_time
# UR5e configurations are drawn in these ranges (rad), as jobs/generate.py draws them: the shoulder
# lift keeps the upper arm above horizontal, the elbow stays off its stop.
UR5E_LOW = np.array([-np.pi, -np.pi, -0.9 * np.pi, -np.pi, -np.pi, -np.pi])
UR5E_HIGH = np.array([np.pi, 0.0, 0.9 * np.pi, np.pi, np.pi, np.pi])
PACKAGES = ("numpy", "ruckig", "toppra", "pin", "polars", "typer", "textual")


def random_limits(rng: np.random.Generator, rows: int, n_joints: int = 6) -> SegmentLimits:
    """Independent random velocity, acceleration and jerk limits per row and joint."""
    v = rng.uniform(*VELOCITY, (rows, n_joints))
    a = rng.uniform(*ACCELERATION, (rows, n_joints))
    return SegmentLimits(v, a, a / rng.uniform(*ACCEL_TIME, (rows, n_joints)))


def random_path(rng: np.random.Generator, n_segments: int, n_joints: int = 6) -> np.ndarray:
    """A chain of n_segments + 1 waypoints whose joints each step up to STEP rad, (n_segments + 1, n_joints)."""
    steps = rng.uniform(-STEP, STEP, (n_segments, n_joints))
    return np.vstack([np.zeros(n_joints), np.cumsum(steps, axis=0)])


def best_time(action: Callable[[], Any], repeats: int) -> float:
    """The fastest of `repeats` runs of `action`, in seconds of this process's CPU time.

    CPU time rather than wall time, so that other work on a shared machine does not count;
    the code timed here runs on one thread, where the two agree on an idle machine.
    """
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        action()
        best = min(best, time.process_time() - start)
    return best


def machine() -> dict[str, Any]:
    """What the numbers were measured on: cores, CPU model, memory, Python and library versions, load."""
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), platform.processor())
    memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return {
        "nproc": os.cpu_count(), "cpu": cpu, "memory_gib": round(memory / 2**30, 1),
        "python": platform.python_version(), "platform": platform.platform(), "packages": versions,
        "load_average": os.getloadavg(),
    }


def table(rows: list[dict[str, Any]], columns: dict[str, str]) -> str:
    """A Markdown table of `rows`; `columns` maps each column to its format spec (e.g. ".3f", ",.0f", "")."""

    def cell(value: Any, spec: str) -> str:
        return "" if value is None else format(value, spec if isinstance(value, (int, float)) else "")

    lines = ["| " + " | ".join(columns) + " |", "|" + "---:|" * len(columns)]
    lines += ["| " + " | ".join(cell(r.get(c), spec) for c, spec in columns.items()) + " |" for r in rows]
    return "\n".join(lines)


def report(name: str, title: str, rows: list[dict[str, Any]], columns: dict[str, str],
           extra: dict[str, Any] | None = None, path: str | None = None) -> None:
    """Print the table and write it, with the machine and the command, as JSON (to `path`, or results/NAME.json)."""
    print(f"\n{title}\n")
    print(table(rows, columns))
    out = Path(path) if path else RESULTS / f"{name}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    document = {"benchmark": name, "title": title, "command": " ".join(["python", *sys.argv]),
                "machine": machine(), "columns": list(columns), "rows": rows, **(extra or {})}
    out.write_text(json.dumps(document, indent=2) + "\n", encoding="utf-8")
    print(f"\nwritten {out}")


def ruckig_inputs(start: np.ndarray, target: np.ndarray, limits: SegmentLimits, synchronization: str = "Time") -> list:
    """One ruckig rest-to-rest input per row of `start` and `target` (n, n_joints), under that row's limits."""
    from ruckig import InputParameter, Synchronization

    inputs = []
    for q0, q1, v, a, j in zip(start, target, *limits.quantities()):
        inp = InputParameter(len(q0))
        inp.current_position, inp.target_position = q0.tolist(), q1.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = v.tolist(), a.tolist(), j.tolist()
        inp.synchronization = getattr(Synchronization, synchronization)
        inputs.append(inp)
    return inputs


def ruckig_durations(inputs: list) -> np.ndarray:
    """ruckig's time-optimal duration of every input (Ruckig.calculate, one call per input)."""
    from ruckig import Result, Ruckig, Trajectory

    if not inputs:
        return np.zeros(0)
    n_joints = inputs[0].degrees_of_freedom
    otg, traj = Ruckig(n_joints), Trajectory(n_joints)
    out = np.empty(len(inputs))
    for k, inp in enumerate(inputs):
        if otg.calculate(inp, traj) != Result.Working:
            raise RuntimeError(f"ruckig failed on segment {k}")
        out[k] = traj.duration
    return out
