"""What a batch prints: one log line per input, the closing table, and the run as JSON."""

from __future__ import annotations

import math
from typing import Any

from ptp_tui.batch.outcome import Outcome, Result

def log_line(outcome: Outcome) -> str:
    """One line per input for the log: timestamp, status, source and what happened."""
    head = f"{outcome.at} {outcome.status:<7} {outcome.source}"
    if outcome.status == "error":
        return f"{head}: {outcome.error}"
    times = ", ".join(f"{r.method} {r.total_time:.4f} s" for r in outcome.rows)
    when = f"in {outcome.seconds:.3f} s" if outcome.status == "ok" else "unchanged since its last success"
    return f"{head}: {times} ({when})"


def summary_text(result: Result) -> str:
    """The closing table: inputs per status, then every failed input with its error."""
    job = result.batch.job
    total = len(result.batch.inputs)
    not_run = total - len(result.outcomes)
    lines = [
        f"job {job.name}: {total} inputs x {len(job.methods)} methods ({', '.join(job.methods)}) -> {job.output}",
        f"{'status':<8} {'inputs':>7}",
        *(f"{s:<8} {result.count(s):>7}" for s in ("ok", "skipped", "error")),
    ]
    if not_run:
        lines.append(f"{'not run':<8} {not_run:>7}  (stopped by --fail-fast)")
    lines.append(f"{'total':<8} {total:>7}  in {result.seconds:.2f} s with {result.workers} worker(s)")
    lines.extend(method_table(result))
    if result.pruned:
        lines.append(f"removed the rows of {len(result.pruned)} source(s) not in the job (--prune)")
    if result.strays:
        lines.append(f"kept the rows of {len(result.strays)} source(s) not in this job (--prune removes them)")
    failed = [o for o in result.outcomes if o.status == "error"]
    if failed:
        lines.append("failed inputs:")
        lines.extend(f"  {o.source}: {o.error}" for o in failed)
    return "\n".join(lines) + "\n"


def summary_json(result: Result) -> dict[str, Any]:
    """The run as plain data (what `ptp batch --json` prints)."""
    job = result.batch.job
    return {
        "job": job.name, "output": str(job.output), "methods": list(job.methods), "workers": result.workers,
        "inputs": len(result.batch.inputs), "ok": result.count("ok"), "skipped": result.count("skipped"),
        "error": result.count("error"), "not_run": len(result.batch.inputs) - len(result.outcomes),
        "seconds": result.seconds, "exit_code": result.exit_code, "pruned": list(result.pruned),
        "kept": list(result.strays), "by_method": method_summary(result),
        "results": [{"source": o.source, "status": o.status, "error": o.error} for o in result.outcomes],
    }


def method_summary(result: Result) -> list[dict[str, Any]]:
    """Per method, the inputs that passed (ok or skipped) by cycle time: fastest, slowest, total; and failures."""
    summary = []
    for method in result.batch.job.methods:
        rows = [r for o in result.outcomes for r in o.rows if r.method == method]
        passed = sorted((r.total_time, r.source) for r in rows if r.status in ("ok", "skipped"))
        summary.append({
            "method": method, "passed": len(passed), "failed": len(rows) - len(passed),
            "fastest": {"source": passed[0][1], "total_time": passed[0][0]} if passed else None,
            "slowest": {"source": passed[-1][1], "total_time": passed[-1][0]} if passed else None,
            "total_time": math.fsum(t for t, _ in passed),
        })
    return summary


def method_table(result: Result) -> list[str]:
    """The closing table's cycle times: per method, fastest and slowest input, total, and failures."""
    lines = [f"{'method':<11} {'passed':>6} {'failed':>6} {'fastest (s)':>12} {'slowest (s)':>12} {'total (s)':>11}"]
    for m in method_summary(result):
        lines.append(
            f"{m['method']:<11} {m['passed']:>6} {m['failed']:>6} {_cycle(m['fastest'])} {_cycle(m['slowest'])} "
            f"{m['total_time']:>11.4f}"
        )
        if m["fastest"]:
            lines.append(f"{'':<11} fastest {m['fastest']['source']}, slowest {m['slowest']['source']}")
    return lines


def _cycle(entry: dict[str, Any] | None) -> str:
    return f"{entry['total_time']:>12.4f}" if entry else f"{'-':>12}"
