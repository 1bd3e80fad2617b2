"""Tracking statistics of a run and the side-by-side comparison table.

Per controller: max and rms tracking error per joint (rad or m), the final
error (at the last tick, after the hold), peak |torque| per joint (N·m or N),
the time any actuator spent saturated (s), full dynamics evaluations per
second of motion (in the loop, and made beforehand), the mean controller time
per control step (µs) and two real-time factors: motion time over the whole
loop's wall time (plant included), and over the controller's time alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from servo.simulate import Log

SERIES_POINTS = 400


def series(log: Log, points: int = SERIES_POINTS) -> dict[str, list[float]]:
    """max-over-joints |error| against time, thinned to at most ``points``."""
    step = max(1, -(-len(log.times) // points))
    err = np.abs(log.error).max(axis=1)
    return {"times": log.times[::step].tolist(), "max_error": err[::step].tolist()}


def summarize(log: Log) -> dict[str, Any]:
    """The statistics of one run as JSON-ready values (``error_series``: the
    thinned error against time that :func:`plot` draws)."""
    err = np.abs(log.error)
    ctl_total = float(np.sum(log.controller_seconds))
    dt = float(log.times[1] - log.times[0]) if log.times.size > 1 else 0.0
    out: dict[str, Any] = {
        "controller": log.controller,
        "max_error": err.max(axis=0).tolist(),
        "rms_error": np.sqrt(np.mean(err * err, axis=0)).tolist(),
        "final_error": err[-1].tolist(),
        "max_error_overall": float(err.max()),
        "peak_torque": np.nan_to_num(np.abs(log.tau)).max(axis=0).tolist(),
        "saturation_time": float(np.any(log.saturated, axis=1).sum() * dt),
        "evaluations_per_second": log.evaluations / log.motion_seconds,
        "precomputed_evaluations": log.precomputed,
        "mean_step_us": 1e6 * ctl_total / len(log.times),
        "real_time_factor": log.motion_seconds / log.wall_seconds,
        "controller_real_time_factor": log.motion_seconds / max(ctl_total, 1e-12),
        "motion_seconds": log.motion_seconds,
        "wall_seconds": log.wall_seconds,
        "error_series": series(log),
    }
    out.update(log.extra)
    return out


def _fmt(x: float) -> str:
    return f"{x:.3g}"


def table(rows: Sequence[dict[str, Any]]) -> str:
    """A markdown table of :func:`summarize` results, one row per controller."""
    head = ("| controller | max err (rad) | rms err | final err | peak τ (N·m) | sat (s) "
            "| evals/s loop | precomp | µs/step | RTF | ctl RTF |")
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        lines.append(
            f"| {r['controller']} | {_fmt(max(r['max_error']))} | {_fmt(max(r['rms_error']))} "
            f"| {_fmt(max(r['final_error']))} | {_fmt(max(r['peak_torque']))} "
            f"| {_fmt(r['saturation_time'])} | {_fmt(r['evaluations_per_second'])} "
            f"| {r['precomputed_evaluations']} | {_fmt(r['mean_step_us'])} "
            f"| {_fmt(r['real_time_factor'])} | {_fmt(r['controller_real_time_factor'])} |")
    return "\n".join(lines)


TEXT_COLUMNS = (("controller", "controller", "s"), ("max err rad", "max_error", "e"),
                ("rms err", "rms_error", "e"), ("final err", "final_error", "e"),
                ("max |dtau| N.m", "torque_error_max", "e"),
                ("evals/s", "evaluations_per_second", "g"), ("precomp", "precomputed_evaluations",
                                                             "g"),
                ("us/step", "mean_step_us", "g"), ("RTF", "real_time_factor", "g"))


def _cell(row: dict[str, Any], key: str, kind: str) -> str:
    value = row.get(key)
    if value is None:
        return "-"
    if isinstance(value, list):
        value = max(value)
    if kind == "s":
        return str(value)
    return f"{value:.2e}" if kind == "e" else f"{value:.4g}"


def text_table(rows: Sequence[dict[str, Any]]) -> str:
    """An aligned plain-text table of :func:`summarize` results (the CLI's default
    output): per controller the worst joint's errors, the torque error against
    the exact recurrence (``-`` for controllers that do not approximate it),
    evaluations, controller time per step and the real-time factor."""
    cells = [[head for head, _, _ in TEXT_COLUMNS]]
    cells += [[_cell(r, key, kind) for _, key, kind in TEXT_COLUMNS] for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(TEXT_COLUMNS))]
    return "\n".join("  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                               for i, (c, w) in enumerate(zip(line, widths, strict=True)))
                     for line in cells)


def _curves(source: Sequence[Log] | dict[str, Any]) -> list[tuple[str, Any, Any]]:
    if isinstance(source, dict):  # a client.run or client.compare report
        rows = source.get("controllers") or [source["report"]]
        return [(r["controller"], np.asarray(r["error_series"]["times"]),
                 np.asarray(r["error_series"]["max_error"])) for r in rows]
    return [(log.controller, log.times, np.abs(log.error).max(axis=1)) for log in source]


def plot(source: Sequence[Log] | dict[str, Any], path: str) -> str:
    """Draw max-over-joints |tracking error| against time (PNG at ``path``) for
    each run: a list of logs, or a report from ``client.run``/``compare``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4.5))
    colors = [plt.get_cmap("tab20")(i) for i in range(20)]
    for i, (name, times, err) in enumerate(_curves(source)):
        ax.semilogy(times, np.maximum(err, 1e-12), label=name,
                    color=colors[(2 * i) % 20 + (2 * i) // 20],
                    linestyle="-" if i < 10 else "--")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("max |q_plan − q| (rad or m)")
    ax.set_title("tracking error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
