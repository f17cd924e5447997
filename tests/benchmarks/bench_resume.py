"""A rerun that skips every input against the run that plans them: `ptp batch` whole-process, in one call.

A rerun checks every input it skips before it skips it (each part file's footer read once: every
table the input needs holds it from its content hash). Measured with farm-bench, pair by pair: the
skipping rerun (A) against a `--force` run that plans and writes everything again (B), on the
same generated UR5e inputs (coupled accelerations), verified unless --no-verify, samples at --rate Hz;
an input that fails verification is planned again by every rerun. The ratio A/B is the share of a
full run that a nightly rerun of an unchanged job costs.

    python tests/benchmarks/bench_resume.py [--inputs 1000] [--rate 10] [--runs 3] [--no-verify]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_batch import PTP, generate


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", type=int, default=1000)
    parser.add_argument("--rate", type=float, default=10.0)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--no-verify", action="store_true", help="plan without verification (every input then passes)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        inputs, out = Path(tmp) / "in", Path(tmp) / "out"
        generate(inputs, args.inputs)
        batch = [PTP, "batch", str(inputs / "*.csv"), "-r", "ur5e", "--accel", "coupled", "--rate", str(args.rate),
                 "--out", str(out), *(["--no-verify"] if args.no_verify else [])]
        subprocess.run([*batch, "--workers", "2"], capture_output=True, check=False)
        bench = ["farm-bench", "-n", str(args.runs), "--warmup", "0", "--timeout", "3600",
                 "--vs", " ".join([*batch, "--force"]), "--", *batch]
        print(f"{args.inputs} inputs, rate {args.rate:g} Hz: A = rerun skipping all, B = --force", flush=True)
        sys.exit(subprocess.run(bench, check=False).returncode)


if __name__ == "__main__":
    main()
