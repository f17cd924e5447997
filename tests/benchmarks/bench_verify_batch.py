"""Verified batch throughput per core: the bundled `ur5e_generated` job, this code against an earlier commit.

`ptp batch JOB --workers 1` runs as one process on a copy of jobs/ur5e_generated.toml (51 UR5e
inputs, proposed and reference, coupled limits, verified) writing to a fresh folder, for this
checkout and for `--baseline` (default main, its files from `git archive`) in turn, in the same
run. Inputs per CPU second (user + system, start-up included) of the best of `--repeats` runs,
and the ratio. Also the job without verification, to show what verification costs.

    python tests/benchmarks/bench_verify_batch.py [--repeats 3] [--baseline REF] [--json PATH]
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from benchlib import ROOT, report
from wholeprocess import best, checkout, options

JOB = ROOT / "jobs" / "ur5e_generated.toml"
INPUTS = 51  # 50 generated files and Table 6


def job_file(folder: Path, name: str, verify: bool) -> Path:
    """The bundled job with absolute inputs, a fresh output folder under `folder`, verified or not."""
    text = JOB.read_text().replace('"generated/*.csv", "table6.csv"', f'"{ROOT}/jobs/generated/*.csv", "{ROOT}/jobs/table6.csv"')
    text = text.replace('output = "../out/ur5e_generated"', f'output = "{folder / name}"')
    text = text.replace("verify = true", f"verify = {str(verify).lower()}")
    path = folder / f"{name}.toml"
    path.write_text(text)
    return path


def main() -> None:
    args = options(__doc__)
    rows = []
    with checkout(args.baseline) as old:
        for verify in (True, False):
            figures = {}
            for label, code in (("new", None), ("baseline", old)):
                runs = []
                for k in range(args.repeats):
                    with tempfile.TemporaryDirectory() as folder:
                        job = job_file(Path(folder), f"{label}{k}", verify)
                        runs.append(best(["batch", str(job), "--workers", "1"], 1, code))
                figures[label] = min(runs, key=lambda r: r["cpu"])
            rows.append({
                "job": "ur5e_generated" + ("" if verify else ", verify = false"), "inputs": INPUTS,
                "inputs_per_cpu_s": INPUTS / figures["new"]["cpu"],
                "baseline_inputs_per_cpu_s": INPUTS / figures["baseline"]["cpu"],
                "speed-up": figures["baseline"]["cpu"] / figures["new"]["cpu"],
                "cpu_s": figures["new"]["cpu"], "baseline_cpu_s": figures["baseline"]["cpu"],
            })
            print(rows[-1], flush=True)
    columns = {"job": "", "inputs": ",", "inputs_per_cpu_s": ".1f", "baseline_inputs_per_cpu_s": ".1f", "speed-up": ".2f",
               "cpu_s": ".2f", "baseline_cpu_s": ".2f"}
    title = f"ptp batch --workers 1 on the bundled UR5e job, inputs per CPU second, against {args.baseline} (best of {args.repeats})"
    report("verify_batch", title, rows, columns, {"baseline": args.baseline}, args.json)


if __name__ == "__main__":
    main()
