"""Plain-text tables of plan summaries for the terminal (and the ratios between methods)."""

from __future__ import annotations

from typing import Any


def time_ratios(summaries: list[dict[str, Any]]) -> dict[str, Any]:
    """Time of every method per segment and in total, and each one's time over the first method's."""
    base = summaries[0]
    methods = [s["method"] for s in summaries]

    def ratios(times: list[float]) -> dict[str, float | None]:
        return {m: (t / times[0] if times[0] > 0 else None) for m, t in zip(methods, times)}

    segments = []
    for k, seg in enumerate(base["segments"]):
        times = [s["segments"][k]["duration"] for s in summaries]
        segments.append({"segment": k, "times": dict(zip(methods, times)), "ratio_to_" + methods[0]: ratios(times)})
    totals = [s["total_time"] for s in summaries]
    return {"methods": methods, "segments": segments, "total": dict(zip(methods, totals)), "total_ratio": ratios(totals)}


def format_plan(summary: dict[str, Any], robot: str, config: str | None) -> str:
    """One method's plan: a row per segment, then the total."""
    where = f"{robot}" + (f", configuration {config}" if config else "")
    lines = [
        f"{summary['method']} method on {where}: {summary['source']}",
        f"{'seg':>3} {'start s':>8} {'time s':>8} {'max joint':>9} {'disp rad':>9} "
        f"{'VSF_o':>6} {'ASF_o':>6} {'JSF_o':>6} {'v rad/s':>8} {'a rad/s2':>9} {'j rad/s3':>9}  limited by",
    ]
    for s in summary["segments"]:
        limited = " ".join(f"{q}:{j}" for q, j in s["limited_by"].items()) or "-"
        lines.append(
            f"{s['segment'] + 1:>3} {s['start_time']:>8.3f} {s['duration']:>8.4f} {s['max_joint'] or '-':>9} "
            f"{s['displacement']:>9.4f} {s['vsf_o']:>6.3f} {s['asf_o']:>6.3f} {s['jsf_o']:>6.3f} "
            f"{s['planned_velocity']:>8.3f} {s['planned_acceleration']:>9.3f} {s['planned_jerk']:>9.2f}  {limited}"
        )
    lines.append(f"total {summary['total_time']:.4f} s over {summary['n_segments']} segments")
    return "\n".join(lines) + "\n"


def format_comparison(summaries: list[dict[str, Any]]) -> str:
    """Segment times of every method side by side, with the improvement of the first over the others."""
    table = time_ratios(summaries)
    methods = table["methods"]
    first = methods[0]
    head = " ".join(f"{m + ' s':>12}" for m in methods)
    gains = " ".join(f"{m + '/' + first:>20}" for m in methods[1:])
    lines = [f"comparison: time per segment ({first} first)", f"{'seg':>5} {head} {gains}"]

    def row(label: str, times: dict[str, float]) -> str:
        cells = " ".join(f"{times[m]:>12.4f}" for m in methods)
        ratio = " ".join(f"{(times[m] / times[first] if times[first] > 0 else float('nan')):>20.3f}" for m in methods[1:])
        return f"{label:>5} {cells} {ratio}"

    for seg in table["segments"]:
        lines.append(row(str(seg["segment"] + 1), seg["times"]))
    lines.append(row("total", table["total"]))
    return "\n".join(lines) + "\n"
