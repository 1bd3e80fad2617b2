"""Plots of a stored plan response (matplotlib, Agg backend, imported lazily).

``kind="phase"``: the paper's Fig. III.1 — for every joint the phase plane
q against v²·sign(v), the limit box (position limits × ±v_max²), the
constant-acceleration lines of slope ±2·a_max through every switching point
(on this plane constant acceleration is a straight line, slope 2a), and every
method's switching points (its segment starts) marked. ``kind="time"``: q, q̇, q̈
(and τ when the plan carries dynamics) against time, limits dashed, waypoint
times dotted, every method overlaid. Both: every axis labelled with its unit
(rad or m per joint type, when the robot is known), one legend for the figure;
``method`` draws that method only.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from dynamics.model import Arm
from planners.motion import Plan
from service.codec import plan_from_dict

COLORS = {"switching": "#1f77b4", "optimal": "#d62728", "topp": "#2ca02c"}
SAMPLES = 400


def _ok_plans(stored: dict[str, Any], method: str | None = None) -> dict[str, Plan]:
    return {m: plan_from_dict(m, p) for m, p in stored["plans"].items()
            if p["status"] == "ok" and p["segments"] and method in (None, m)}


def units(stored: dict[str, Any], arm: Arm | None) -> list[str]:
    """The position unit of every joint: "rad", "m", or "rad|m" when the robot is
    not known here (a user robot deleted since)."""
    from dynamics import robots

    if arm is None and stored["robot"] in robots.builtin_names():
        arm = robots.get(stored["robot"])
    if arm is None or arm.dof != len(stored["joint_names"]):
        return ["rad|m"] * len(stored["joint_names"])
    return ["m" if p else "rad" for p in arm.prismatic]


def _unit(base: str, row: int) -> str:
    """The unit of row ``row`` (q, q̇, q̈, τ) for a joint whose position is in ``base``."""
    if row == 3:
        return {"rad": "N·m", "m": "N"}.get(base, "N·m|N")
    return base + ("", "/s", "/s²")[row] if "|" not in base else \
        "|".join(b + ("", "/s", "/s²")[row] for b in base.split("|"))


def _legend(fig: Any, axes: Any, extra: list[tuple[str, dict[str, Any]]]) -> None:
    """One legend for the figure: the methods drawn, then ``extra`` (label, line style)."""
    from matplotlib.lines import Line2D

    handles, labels = [], []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    for lab, style in extra:
        handles.append(Line2D([], [], **style))
        labels.append(lab)
    fig.legend(handles, labels, loc="upper right", fontsize=7, ncol=len(labels),
               frameon=False)


def _limits(stored: dict[str, Any], dof: int) -> dict[str, np.ndarray]:
    lim = stored.get("limits") or {}
    return {k: np.asarray(v, dtype=float) for k, v in lim.items() if len(v) == dof}


def _torques(stored: dict[str, Any], plan: Plan, q: np.ndarray, qd: np.ndarray,
             qdd: np.ndarray, arm: Arm | None) -> np.ndarray | None:
    """τ along the samples, when the plan has dynamics: with ``arm`` (the plan's
    robot, checked by the caller), else with the built-in named by the plan if it is
    the robot it was planned for (same content hash)."""
    if plan.terms is None:
        return None
    from dynamics import recurrence, robots

    if arm is None and stored["robot"] in robots.builtin_names():
        arm = robots.get(stored["robot"])
        if stored.get("robot_hash") not in (None, arm.content_hash):
            return None  # replaced since
    if arm is None:
        return None  # a user robot unknown here, deleted or replaced since
    return np.asarray(recurrence.torques(arm, q, qd, qdd))


def _figure(rows: int, cols: int) -> Any:
    import matplotlib

    matplotlib.use("Agg", force=True)
    from matplotlib.figure import Figure

    height = 2.1 * rows + 0.6
    fig = Figure(figsize=(2.7 * cols, height))
    axes = fig.subplots(rows, cols, squeeze=False)
    # fixed margins: constrained layout costs more than the drawing itself
    fig.subplots_adjust(left=0.35 / cols, right=0.99, bottom=0.45 / height,
                        top=1 - 0.55 / height, wspace=0.4, hspace=0.4)
    return fig, axes


def time_figure(stored: dict[str, Any], arm: Arm | None = None,
                method: str | None = None) -> Any:
    plans = _ok_plans(stored, method)
    names, base = stored["joint_names"], units(stored, arm)
    dof = len(names)
    lim = _limits(stored, dof)
    sampled = {}
    for m, p in plans.items():
        t, q, qd, qdd = p.trajectory().sample(max(p.duration, 1e-9) / SAMPLES)
        sampled[m] = (t, q, qd, qdd, _torques(stored, p, q, qd, qdd, arm))
    with_tau = any(s[4] is not None for s in sampled.values())
    labels = ["q", "q̇", "q̈"] + (["τ"] if with_tau else [])
    first: set[str] = set()
    bounds = [("min_position", "max_position"), ("min_velocity", "max_velocity"),
              ("min_acceleration", "max_acceleration"), (None, "max_effort")]
    fig, axes = _figure(len(labels), dof)
    for j in range(dof):
        for r, label in enumerate(labels):
            ax = axes[r][j]
            for m, (t, *vals) in sampled.items():
                series = vals[r]
                if r == 2:  # q̈ is piecewise constant: draw the steps exactly
                    segs = plans[m].segments
                    ts = [s.t for s in segs] + [plans[m].duration]
                    ax.step(ts, [s.qdd[j] for s in segs] + [segs[-1].qdd[j]], where="post",
                            color=COLORS.get(m), lw=1.2, label=m)
                elif series is not None:
                    ax.plot(t, series[:, j], color=COLORS.get(m), lw=1.2, label=m)
                first.add(m)
            lo, hi = bounds[r]
            for key, sign in ((lo, 1.0), (hi, 1.0)):
                if key and key in lim:
                    ax.axhline(sign * lim[key][j], color="k", ls="--", lw=0.7)
            if r == 3 and "max_effort" in lim:
                ax.axhline(-lim["max_effort"][j], color="k", ls="--", lw=0.7)
            for m, p in plans.items():
                for wt in p.waypoint_times:
                    ax.axvline(wt, color=COLORS.get(m), ls=":", lw=0.6)
            if r == 0:
                ax.set_title(names[j], fontsize=9)
            ax.set_ylabel(f"{label} ({_unit(base[j], r)})", fontsize=8)
            if r == len(labels) - 1:
                ax.set_xlabel("t (s)", fontsize=8)
            ax.tick_params(labelsize=7)
    _legend(fig, axes, [("limits", {"color": "k", "ls": "--", "lw": 0.7}),
                        ("waypoint times", {"color": "0.3", "ls": ":", "lw": 0.6})])
    fig.suptitle(f"{stored['robot']} plan {stored['id'][:8]}: joint motion vs time",
                 fontsize=10, x=0.01, ha="left")
    return fig


def phase_figure(stored: dict[str, Any], arm: Arm | None = None,
                 method: str | None = None) -> Any:
    plans = _ok_plans(stored, method)
    names, base = stored["joint_names"], units(stored, arm)
    dof = len(names)
    lim = _limits(stored, dof)
    cols = min(dof, 4)
    rows = -(-dof // cols)
    fig, axes = _figure(rows, cols)
    for j in range(dof):
        ax = axes[j // cols][j % cols]
        if {"min_position", "max_position", "max_velocity", "min_velocity"} <= set(lim):
            x0, x1 = lim["min_position"][j], lim["max_position"][j]
            vmax2, vmin2 = lim["max_velocity"][j] ** 2, -(lim["min_velocity"][j] ** 2)
            ax.plot([x0, x1, x1, x0, x0], [vmin2, vmin2, vmax2, vmax2, vmin2], "k--", lw=0.7)
        xs, ys = [], []
        for m, p in plans.items():
            _, q, qd, _ = p.trajectory().sample(max(p.duration, 1e-9) / SAMPLES)
            y = qd[:, j] * np.abs(qd[:, j])
            ax.plot(q[:, j], y, color=COLORS.get(m), lw=1.2, label=m)
            xs.append(q[:, j])
            ys.append(y)
            # the switching points: where the plan's accelerations change
            sv = p.qd[:, j]
            ax.plot(p.q[:, j], sv * np.abs(sv), "o", color=COLORS.get(m), ms=3, mfc="white",
                    gid=f"switching-{m}-{j}")
        _zoom(ax, np.concatenate(xs), np.concatenate(ys))
        lines = plans.get("switching") or next(iter(plans.values()))
        _accel_lines(ax, lines, j)
        ax.set_title(names[j], fontsize=9)
        ax.set_xlabel(f"q ({base[j]})", fontsize=8)
        ax.set_ylabel(f"q̇·|q̇| ({_squared(base[j])})", fontsize=8)
        ax.tick_params(labelsize=7)
    for k in range(dof, rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    _legend(fig, axes, [("switching points", {"marker": "o", "ls": "", "color": "0.3",
                                              "mfc": "white", "ms": 3}),
                        ("limit box", {"color": "k", "ls": "--", "lw": 0.7}),
                        ("constant-acceleration lines", {"color": "0.8", "lw": 0.6})])
    fig.suptitle(f"{stored['robot']} plan {stored['id'][:8]}: phase planes (Fig. III.1)",
                 fontsize=10, x=0.01, ha="left")
    return fig


def _squared(base: str) -> str:
    return "|".join(f"{b}²/s²" for b in base.split("|"))


def _zoom(ax: Any, x: np.ndarray, y: np.ndarray) -> None:
    """View the trajectory with a margin (the limit box shows where it is near)."""
    xspan = float(np.ptp(x)) or 0.1
    yspan = float(np.ptp(y)) or 0.1
    ax.set_xlim(float(x.min()) - 0.25 * xspan, float(x.max()) + 0.25 * xspan)
    ax.set_ylim(float(y.min()) - 0.25 * yspan, float(y.max()) + 0.25 * yspan)


def _accel_lines(ax: Any, plan: Plan, j: int) -> None:
    """The constant-acceleration line each accelerating segment lies on (slope
    2·q̈ on this plane: y = y0 + 2·q̈·(q - q0)), extended across the view; the
    switching points are where consecutive lines meet."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    seen: set[tuple[float, float]] = set()
    for s in plan.segments:
        a = float(s.qdd[j])
        if abs(a) < 1e-12:
            continue
        q, v = float(s.q[j]), float(s.qd[j])
        key = (round(a, 9), round(v * abs(v) - 2 * a * q, 9))
        if key in seen:
            continue
        seen.add(key)
        xs = np.array([x0, x1])
        ax.plot(xs, v * abs(v) + 2 * a * (xs - q), color="0.8", lw=0.6, zorder=0)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def render(stored: dict[str, Any], kind: str = "time", fmt: str = "png",
           arm: Arm | None = None, method: str | None = None) -> bytes:
    """The figure as PNG or SVG bytes; ``arm``: the plan's robot (for τ and the
    units; a user robot); ``method``: that method's plan only (None: every ok one)."""
    fig = (phase_figure(stored, arm, method) if kind == "phase"
           else time_figure(stored, arm, method))
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=90)
    return buf.getvalue()
