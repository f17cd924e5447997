"""Batch throughput at fleet scale: inputs per CPU second, local and Dask, verified and not, against a baseline.

`--inputs` generated UR5e waypoint files (jobs/generate.py's reachable configurations, 5 to 20 each;
default 10,000) run as one job (proposed and reference, coupled limits, as jobs/ur5e_generated.toml):
`ptp batch --workers 1` (local, one core), `--executor dask --workers 2` (a LocalCluster of two
single-threaded workers) and, in the same run, the `--baseline` commit (default 1f950cb, the original
main; its files from `git archive`, local only: it has no Dask executor). Each figure is the whole
process (start-up, the cluster and output included): inputs per CPU second (user + system of the batch
and every process it waited for) and per wall second, and the ratio to the baseline. `--code REF` measures
that commit (git archive) instead of the working tree, which may then change while the run goes on; each
code first runs a batch of one input, which compiles numba's cache as an install's first run does.

    python tests/benchmarks/bench_fleet.py [--inputs 10000] [--repeats 1] [--baseline 1f950cb] [--code REF]
                                           [--verify both|yes|no] [--json PATH]
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import tempfile
from pathlib import Path

import numpy as np

from benchlib import ROOT, report
from wholeprocess import checkout, run

RUNS = (("local", ["--workers", "1"]), ("dask", ["--executor", "dask", "--workers", "2"]))


def options() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--baseline", default="1f950cb", help="git ref of the code to compare with")
    parser.add_argument("--code", default=None, help="git ref of the code to measure (default: the working tree)")
    parser.add_argument("--verify", choices=("both", "yes", "no"), default="both", help="the verified job, the other, or both")
    parser.add_argument("--json", default=None)
    return parser.parse_args()


def write_inputs(folder: Path, count: int) -> None:
    """`count` waypoint files of reachable UR5e configurations, as jobs/generate.py draws them."""
    spec = importlib.util.spec_from_file_location("generate", ROOT / "jobs" / "generate.py")
    generate = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generate)
    model = generate.pin.buildModelFromUrdf(str(generate.URDF))
    data = model.createData()
    header = ",".join(list(model.names)[1:])
    rng = np.random.default_rng(generate.SEED)
    folder.mkdir(parents=True)
    for k in range(count):
        q = generate.waypoints(rng, model, data, int(rng.integers(generate.POINTS[0], generate.POINTS[1] + 1)))
        rows = "\n".join(",".join(f"{x:.6f}" for x in row) for row in q)
        (folder / f"ur5e_{k:05d}.csv").write_text(f"{header}\n{rows}\n", encoding="utf-8")


def job_file(folder: Path, name: str, verify: bool, inputs: str = "inputs/*.csv") -> Path:
    """The job over the generated inputs, into a fresh output folder."""
    path = folder / f"{name}.toml"
    path.write_text(
        f'name = "{name}"\nrobot = "ur5e"\ninputs = ["{folder}/{inputs}"]\nmethods = ["proposed", "reference"]\n'
        f'accel = "coupled"\nrate = 0.0\nverify = {str(verify).lower()}\ndegrees = false\noutput = "{folder / name}"\n'
    )
    return path


def measure(folder: Path, label: str, flags: list[str], verify: bool, repeats: int, code: Path | None) -> dict:
    """The run of least CPU time among `repeats`, each into a fresh output folder."""
    runs = [run(["batch", str(job_file(folder, f"{label}{'v' if verify else 'n'}{k}", verify)), *flags], code)
            for k in range(repeats)]
    return min(runs, key=lambda r: r["cpu"])


def main() -> None:
    args = options()
    rows = []
    with tempfile.TemporaryDirectory(prefix="ptp-fleet-") as name, checkout(args.baseline) as old, measured(args.code) as new:
        folder = Path(name)
        write_inputs(folder / "inputs", args.inputs)
        for label, code in (("warm-up-baseline", old), ("warm-up", new)):
            run(["batch", str(job_file(folder, label, True, "inputs/ur5e_00000.csv"))], code)
        for verify in {"both": (True, False), "yes": (True,), "no": (False,)}[args.verify]:
            baseline = measure(folder, "baseline", ["--workers", "1"], verify, args.repeats, old)
            base_rate = args.inputs / baseline["cpu"]
            rows.append(row(f"{args.baseline} local", verify, args.inputs, baseline, base_rate))
            print(rows[-1], flush=True)
            for executor, flags in RUNS:
                figures = measure(folder, executor, flags, verify, args.repeats, new)
                rows.append(row(executor, verify, args.inputs, figures, base_rate))
                print(rows[-1], flush=True)
    columns = {"code": "", "verified": "", "inputs": ",d", "inputs_per_cpu_s": ".2f", "inputs_per_wall_s": ".2f",
               "ratio_per_cpu": ".2f", "rss_mib": ".0f"}
    report("bench_fleet", f"Batch of {args.inputs:,} generated UR5e inputs: inputs per CPU second", rows, columns,
           {"baseline": args.baseline}, args.json)


def measured(ref: str | None) -> contextlib.AbstractContextManager[Path | None]:
    """The code to measure: commit `ref`'s files, or None for the working tree."""
    return checkout(ref) if ref else contextlib.nullcontext()


def row(code: str, verify: bool, inputs: int, figures: dict, base_rate: float) -> dict:
    """A table row: the rates of one run and its ratio to the baseline's per-CPU rate."""
    rate = inputs / figures["cpu"]
    return {"code": code, "verified": "yes" if verify else "no", "inputs": inputs, "inputs_per_cpu_s": rate,
            "inputs_per_wall_s": inputs / figures["wall"], "ratio_per_cpu": rate / base_rate,
            "rss_mib": figures["rss_mib"]}


if __name__ == "__main__":
    main()
