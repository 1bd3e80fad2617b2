"""Typical trajectories in the servo (part of ``python -m benchmarks.run servo``).

The typical trajectory is the seeded 5-waypoint plan of the servo benchmark
(seeds 0..2; D, E and their partials every ``typical.SPACING`` s, computed once).
The servo then follows a *different* plan: the same waypoints each moved by
``delta`` × U(−1, 1) rad per joint (seeded), planned again (its own duration and
switching times). Every controller follows that plan on the perfect plant; the
typical controller uses the typical's stored terms (not the followed plan's),
the others precompute on the followed plan as usual. Per delta and controller,
medians over the seeds: the torque error against the exact recurrence at the
controller's own states (``servo.audit``), the tracking error, full dynamics
evaluations per second inside the loop, the ticks that fell back to a full
evaluation, and the state distance (``dynamics.typical``) to the nearest knot.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics import opcount, typical
from dynamics.model import Arm
from servo import audit, methods, simulate
from servo import switching_plans as sw
from servo import typical as st
from servo.reference import sample

DELTAS = (0.0, 0.01, 0.03, 0.1, 0.3)  # rad: waypoint displacement of the followed plan
SEEDS = (0, 1, 2)
REST_AT, STILL_HAND = (1, 3), (3,)
ROWS: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("typical", "typical", {}),
    ("typical, no correction (knot's D, E)", "typical", {"order": 0}),
    ("paul", "paul", {}), ("paul-interval", "paul-interval", {}),
    ("predictor-corrector", "predictor-corrector", {}), ("extrapolation", "extrapolation", {}),
    ("linearised", "linearised", {}), ("fixed-point", "fixed-point", {}),
    ("kernel-fixed", "kernel-fixed", {}), ("kernel-float32", "kernel-float32", {}),
    ("exact (anchor)", "exact", {}))


def _moved(arm: Arm, seed: int, delta: float) -> tuple[list[np.ndarray], list[np.ndarray]]:
    points = sw.random_points(arm, seed, 5, still_hand=STILL_HAND)
    rng = np.random.default_rng(1000 + seed)
    lo, hi = arm.min_position, arm.max_position
    moved = [np.clip(p + delta * rng.uniform(-1, 1, arm.dof), lo, hi) for p in points]
    for i in STILL_HAND:  # keep the still-hand move still
        moved[i + 1][3:] = moved[i][3:]
    return points, moved


def _run(arm: Arm, ref: Any, name: str, options: dict[str, Any]) -> dict[str, float]:
    ctl = methods.make(name, arm, ref, **options)
    rec = audit.audited(ctl)
    log = simulate.simulate(arm, ctl)
    terr = audit.torque_error(ctl, rec)
    return {"torque": max(terr["torque_error_max"]),
            "torque_rel": terr["torque_error_rel_effort"],
            "track": float(np.abs(log.error).max()),
            "evals": log.evaluations / log.motion_seconds,
            "fallback": 100.0 * log.extra.get("fallbacks", 0.0) / ref.steps,
            "distance": log.extra.get("distance_median", float("nan"))}


def measure(arm: Arm) -> dict[float, dict[str, dict[str, float]]]:
    """{delta: {row label: medians}}."""
    typicals = {seed: st.terms_for_plan(arm, sw.within_effort(
        arm, _moved(arm, seed, 0.0)[0], rest_at=REST_AT)) for seed in SEEDS}
    out: dict[float, dict[str, dict[str, float]]] = {}
    for delta in DELTAS:
        per: dict[str, list[dict[str, float]]] = {label: [] for label, _, _ in ROWS}
        for seed in SEEDS:
            ref = sample(sw.within_effort(arm, _moved(arm, seed, delta)[1], rest_at=REST_AT),
                         hold=0.2)
            for label, name, options in ROWS:
                opts = {**options, "typical": typicals[seed]} if name == "typical" else options
                per[label].append(_run(arm, ref, name, opts))
        out[delta] = {label: {k: float(np.median([r[k] for r in rows])) for k in rows[0]}
                      for label, rows in per.items()}
    return out


def section(arm: Arm) -> str:
    results = measure(arm)
    rec = opcount.counts(arm)["recurrence"]
    n = arm.dof
    lines = [__doc__ or "",
             f"Knots every {typical.SPACING} s; nearby = every joint within "
             f"{typical.RADIUS_Q} rad and {typical.RADIUS_QD} rad/s of the knot (distance ≤ 1). "
             f"Cost of the correction per tick: n³ + 4n² = {n ** 3 + 4 * n * n} multiply-adds "
             f"(+ the nearest-knot search) against a full evaluation's "
             f"{rec['scalar_multiplications']} multiplications and {rec['scalar_additions']} "
             "additions (`phaseplan opcount`).", "",
             "| delta (rad) | controller | max |Δτ| (N·m) | ÷ effort | max tracking err (rad) "
             "| evals/s in loop | fallback ticks % | median distance |", "|" + "---|" * 8]
    for delta, rows in results.items():
        for label, r in rows.items():
            dist = "-" if np.isnan(r["distance"]) else f"{r['distance']:.2f}"
            lines.append(f"| {delta:g} | {label} | {r['torque']:.3g} | {r['torque_rel']:.2g} "
                         f"| {r['track']:.3g} | {r['evals']:.4g} | {r['fallback']:.3g} "
                         f"| {dist} |")
    return "\n".join(lines)
