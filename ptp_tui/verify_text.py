"""Plain-text verification reports for the terminal: a verdict with the violations, or a table per joint."""

from __future__ import annotations

from ptp_tui.torque_safe import TorqueSafePlan
from ptp_tui.verify import CONTINUITY, TOLERANCE, UNITS, Finding, VerifyReport

SHOWN = 10  # violations listed before "and N more"
HEADS = {
    "position": "pos", "velocity": "vel", "acceleration": "acc", "jerk": "jerk", "braking_acceleration": "b.acc",
    "braking_jerk": "b.jerk", "torque": "torque",
    "peak_torque": "peak", "continuity": "contin", "waypoint": "wayp",
}


def format_violation(f: Finding) -> str:
    """One failed check: joint, quantity, segment, time, value and limit."""
    unit = UNITS[f.quantity]
    return (
        f"{f.quantity} of joint {f.joint} in segment {f.segment + 1} at t = {f.time:.6f} s: "
        f"{f.value:.6g} {unit} against limit {f.limit:.6g} {unit} ({f.utilisation:.4f} of it)"
    )


def format_verdict(report: VerifyReport, source: str) -> str:
    """A line with the verdict and the highest utilisation of each limit, then every violation (the first few)."""
    where = f"{report.method} on {source}"
    if report.ok:
        used = ", ".join(
            f"{q} {w.utilisation:.3f}" + (f" ({w.joint}, segment {w.segment + 1})" if "torque" in q else "")
            for q in report.quantities
            if q in HEADS and (w := report.worst(q)).utilisation >= 5e-4  # what prints as 0.000 is left out
        )
        return f"verification passed: {where} ({report.n_samples} samples); highest use: {used}\n"
    found = report.violations()
    lines = [f"verification FAILED: {where}: {len(found)} check(s) fail"]
    lines += [f"  {format_violation(f)}" for f in found[:SHOWN]]
    if len(found) > SHOWN:
        lines.append(f"  and {len(found) - SHOWN} more (see verify.parquet)")
    return "\n".join(lines) + "\n"


def format_report(report: VerifyReport, source: str) -> str:
    """Per joint, the peak utilisation of every quantity (continuity: the worst of q, qd, qdd; * = fails),
    then per quantity where it peaks, and the verdict."""
    columns = [q for q in report.quantities if q not in CONTINUITY] + ["continuity"]
    columns.insert(columns.index("continuity"), columns.pop(columns.index("waypoint")))
    peaks = {(f.quantity, f.joint): f for f in report.peaks()}
    width = max(len(j) for j in ("joint", *report.joint_names))
    lines = [
        f"verification of {report.method} on {source}: {report.n_samples} samples, utilisation of each limit",
        (f"{'joint':<{width}} " + " ".join(f"{HEADS[c]:>8} " for c in columns)).rstrip(),
    ]
    for joint in report.joint_names:
        cells = []
        for c in columns:
            group = [peaks[(q, joint)] for q in (CONTINUITY if c == "continuity" else (c,))]
            use = max(f.utilisation for f in group)
            cells.append(f"{use:>8.4f}{' ' if all(f.passed for f in group) else '*'}")
        lines.append(f"{joint:<{width}} " + " ".join(cells).rstrip())
    lines.append("peaks:")
    for q in report.quantities:
        w = report.worst(q)
        unit = UNITS[q]
        lines.append(
            f"  {q:<24} {w.value:>12.6g} {unit:<8} limit {w.limit:>12.6g}  {w.utilisation:.4f}  "
            f"joint {w.joint}, segment {w.segment + 1}, t = {w.time:.6f} s"
        )
    return "\n".join(lines) + "\n" + format_verdict(report, source)


def format_torque_safe(result: TorqueSafePlan, source: str) -> str:
    """Which segments --torque-safe slowed, by what factors on v, a and j, and the time it cost."""
    where = f"{result.trajectory.method} on {source}"
    if not result.slowed.size:
        return f"torque-safe: {where}: every segment is within rated torque as planned\n"
    before = result.time_before
    slowed = "; ".join(
        f"segment {k + 1} (v x{v:.3f}, a x{a:.3f}, j x{j:.3f})" for k, (v, a, j) in zip(result.slowed, result.factors[result.slowed])
    )
    return (
        f"torque-safe: {where}: slowed {slowed}; total {before:.4f} s -> {result.trajectory.total_time:.4f} s "
        f"(+{result.time_cost:.4f} s, +{100 * result.time_cost / before:.2f} %)\n"
    )


def format_samples(error: float | None, time: float | None, name: str = "samples.parquet") -> str:
    """Whether the written samples (file `name`) are the verified trajectory (largest relative difference)."""
    if error is None:
        return "samples: none written\n"
    if error <= TOLERANCE:
        return f"{name} holds this trajectory (largest relative difference {error:.2e})\n"
    return f"{name} DIFFERS from this trajectory: relative difference {error:.3g} at t = {time:.6f} s\n"
