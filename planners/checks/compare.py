"""Side-by-side comparison of the methods' plans for one problem.

For each method: status, duration, compute time, the worst limit violation
found by the independent verifier (``planners.checks.verify``), the deviation from
the piecewise-linear joint path and from its image in hand space, and the
ratio of the duration to the best (shortest) successful plan.

Deviations are measured against the polyline through the plan's *own*
waypoint configurations (free components as that method chose them), at
uniformly spaced times plus every segment start:

- ``joint_deviation``: largest Euclidean joint-space distance (rad; m mixed in
  for prismatic joints) from the polyline;
- ``hand_deviation``: largest distance (m) of the hand point
  (``dynamics.kinematics.hand_frame`` translation, as
  ``hand_state(...).position``) from the hand's path along
  that joint polyline, sampled at ``HAND_PATH_SAMPLES`` points per piece.

The verifier does not check torques; with ``problem.torque_limits`` each row
also has ``torque_violation`` (relative excess at the quarter points of every
segment, 0 within the limits).
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from dynamics import recurrence
from dynamics.kinematics import hand_frame
from dynamics.model import Arm
from planners import jit
from planners.checks import deviation as compare_kernels
from planners.checks.verify import VerifyReport, verify
from planners.plan import Plan
from planners.problem import Problem

TIME_SAMPLES = 1000
HAND_PATH_SAMPLES = 100
#: Where torques are checked on each segment (fractions of its duration): quarter
#: points, so that a method constraining only ends and middles is still tested between.
TORQUE_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)
_CHUNK = 512
_BRUTE_PAIRS = 20_000  # points x segments below which every pair is evaluated
_NEIGHBOURS = 16  # candidate segments per point in the pruned search


def _segments(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = vertices[:-1]
    d = vertices[1:] - a
    return a, d, np.maximum(np.einsum("md,md->m", d, d), 1e-300)


def _brute_distance(points: np.ndarray, a: np.ndarray, d: np.ndarray,
                    dd: np.ndarray) -> np.ndarray:
    """Distance (P,) to the nearest of all segments a + s d, s in [0, 1]: (P, M, d) work."""
    out = np.empty(len(points))
    for i in range(0, len(points), _CHUNK):
        x = points[i:i + _CHUNK, None, :] - a[None]
        s = np.clip(np.einsum("pmd,md->pm", x, d) / dd, 0.0, 1.0)
        r = x - s[..., None] * d
        out[i:i + _CHUNK] = np.sqrt(np.min(np.einsum("pmd,pmd->pm", r, r), axis=1))
    return out


def _pruned_distance(points: np.ndarray, a: np.ndarray, d: np.ndarray, dd: np.ndarray,
                     tree: cKDTree | None = None) -> np.ndarray:
    """The same distances as :func:`_brute_distance`, evaluating only the segments
    that can be nearest: with r = distance to the nearest segment midpoint (an upper
    bound, the midpoint lies on its segment) and H the largest half-length, a
    segment nearer than r has its midpoint within r + H. The ``_NEIGHBOURS``
    nearest midpoints (k-d tree ``tree`` over them) are evaluated; points with more
    midpoints inside that radius fall back to every segment, so the result is exact."""
    k = min(_NEIGHBOURS, len(a))
    tree = cKDTree(a + 0.5 * d) if tree is None else tree
    near, idx = tree.query(points, k=k)
    near, idx = near.reshape(len(points), k), idx.reshape(len(points), k)
    radius = (near[:, 0] + 0.5 * np.sqrt(np.max(dd))) * (1.0 + 1e-9) + 1e-15
    x = points[:, None, :] - a[idx]
    s = np.clip(np.einsum("pkd,pkd->pk", x, d[idx]) / dd[idx], 0.0, 1.0)
    r = x - s[..., None] * d[idx]
    out = np.sqrt(np.min(np.einsum("pkd,pkd->pk", r, r), axis=1))
    if k < len(a):
        crowded = near[:, -1] <= radius
        if np.any(crowded):
            out[crowded] = _brute_distance(points[crowded], a, d, dd)
    return out


def polyline_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance (P,) from each point (P, d) to the polyline through vertices (V, d).

    Exact (the nearest segment is found, not approximated): small cases compare
    every segment; large ones only the candidates a k-d tree cannot exclude."""
    a, d, dd = _segments(np.asarray(vertices, dtype=float))
    points = np.asarray(points, dtype=float)
    if len(points) * len(a) <= _BRUTE_PAIRS:
        return _brute_distance(points, a, d, dd)
    return _pruned_distance(points, a, d, dd)


def max_polyline_distance(points: np.ndarray, vertices: np.ndarray) -> float:
    """``max(polyline_distance(points, vertices))`` without the exact distance of
    points that cannot be the farthest: each point's distance lies in
    [r - H, r] (r: nearest segment midpoint, H: largest half-length), so only
    points with r >= max(r) - H are measured exactly."""
    a, d, dd = _segments(np.asarray(vertices, dtype=float))
    points = np.asarray(points, dtype=float)
    if len(points) * len(a) <= _BRUTE_PAIRS:
        return float(np.max(_brute_distance(points, a, d, dd)))
    tree = cKDTree(a + 0.5 * d)
    r = tree.query(points)[0]
    top = float(np.max(r))
    keep = r >= top - 0.5 * np.sqrt(np.max(dd)) - (1e-9 * top + 1e-15)
    return float(np.max(_pruned_distance(points[keep], a, d, dd, tree)))


def _sample_times(plan: Plan) -> np.ndarray:
    starts = np.array([s.t for s in plan.segments])
    if len(starts) > 4 * TIME_SAMPLES:
        starts = starts[:: len(starts) // (4 * TIME_SAMPLES) + 1]
    return np.union1d(np.linspace(0.0, plan.duration, TIME_SAMPLES + 1), starts)


def deviations(plan: Plan, problem: Problem) -> dict[str, float]:
    """Joint (rad) and hand (m) deviation of an ok plan from its waypoint polyline."""
    times, when = _sample_times(plan), np.asarray(plan.waypoint_times, float)
    if jit.ENABLED:
        q, vertices = np.split(compare_kernels.positions(plan, np.concatenate([times, when])),
                               [len(times)])
    else:
        traj = plan.trajectory()
        q, vertices = traj.at_time(times)[0], traj.at_time(when)[0]
    s = np.linspace(0.0, 1.0, HAND_PATH_SAMPLES + 1)[:-1]
    dense = np.concatenate([a + s[:, None] * (b - a) for a, b in itertools.pairwise(vertices)]
                           + [vertices[-1:]])
    if jit.ENABLED:  # compiled: the same values (tests/test_compare.py)
        both = compare_kernels.hand_points(problem.arm, np.concatenate([q, dense]))
        far = compare_kernels.max_polyline_distance
    else:  # hand_state(...).position of both point sets in one batched call
        both = hand_frame(problem.arm, np.concatenate([q, dense]))[..., :3, 3]
        far = max_polyline_distance
    hand, hand_path = both[:len(q)], both[len(q):]
    return {"joint_deviation": far(q, vertices), "hand_deviation": far(hand, hand_path)}


def sampled_torques(arm: Arm, plan: Plan,
                    fractions: tuple[float, ...] = TORQUE_FRACTIONS) -> np.ndarray:
    """Joint forces τ (m, n) (N·m or N; the paper's recurrence, one batched call) at
    ``fractions`` of every segment's duration, each with that segment's q̈."""
    qs, qds, qdds = [], [], []
    for s in plan.segments:
        q, qd = s.state_at(np.asarray(fractions, float) * s.duration)
        qs.append(q)
        qds.append(qd)
        qdds.append(np.broadcast_to(s.qdd, q.shape))
    return np.asarray(recurrence.torques(arm, np.concatenate(qs), np.concatenate(qds),
                                         np.concatenate(qdds)))


def torque_violation(plan: Plan, problem: Problem) -> float:
    """Largest relative excess max(0, |τ|/max_effort - 1) at ``TORQUE_FRACTIONS`` of
    every segment (τ from the paper's recurrence, batched); 0 within the limits."""
    tau = sampled_torques(problem.arm, plan)
    return float(max(0.0, np.max(np.abs(tau) / problem.limits.max_effort) - 1.0))


def _row(name: str, plan: Plan, problem: Problem,
         report: VerifyReport | None = None) -> dict[str, Any]:
    row: dict[str, Any] = {"method": name, "status": plan.status, "reason": plan.reason,
                           "duration": None, "compute_time": float(plan.compute_time),
                           "max_violation": None, "verified": False, "joint_deviation": None,
                           "hand_deviation": None, "duration_ratio": None}
    if not plan.ok or not plan.segments:
        return row
    rep = report if report is not None else verify(plan, problem)
    row.update(duration=plan.duration, max_violation=float(rep.max_violation),
               verified=bool(rep.ok), continuity_error=float(rep.continuity_error),
               waypoint_error=float(rep.waypoint_error), violations=list(rep.violations))
    row.update(deviations(plan, problem))
    if problem.torque_limits:
        row["torque_violation"] = torque_violation(plan, problem)
    return row


def compare(plans: dict[str, Plan], problem: Problem,
            reports: dict[str, VerifyReport] | None = None) -> dict[str, Any]:
    """JSON-ready comparison: ``{"rows": [one per method], "best": name | None,
    "best_duration": s | None}``; ``duration_ratio`` = duration / best.
    ``reports``: ``verify(plan, problem)`` already computed per method (reused)."""
    reports = reports or {}
    rows = [_row(name, plan, problem, reports.get(name)) for name, plan in plans.items()]
    done = [r for r in rows if r["duration"] is not None]
    best = min(done, key=lambda r: r["duration"]) if done else None
    for r in done:
        r["duration_ratio"] = (r["duration"] / best["duration"] if best and best["duration"] > 0
                               else 1.0)
    return {"rows": rows, "best": best["method"] if best else None,
            "best_duration": best["duration"] if best else None}


def _fmt(value: Any, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def format_table(comparison: dict[str, Any]) -> str:
    """The comparison as a fixed-width text table (what the CLI prints)."""
    torque = any("torque_violation" in r for r in comparison["rows"])
    head = ("method", "status", "duration s", "ratio", "compute ms", "max violation",
            "joint dev rad", "hand dev mm") + (("torque viol",) if torque else ())
    lines = [head]
    for r in comparison["rows"]:
        ms = r["compute_time"] * 1e3
        hand = None if r["hand_deviation"] is None else r["hand_deviation"] * 1e3
        cells = (r["method"], r["status"], _fmt(r["duration"], ".4f"),
                 _fmt(r["duration_ratio"], ".4f"), _fmt(ms, ".1f"),
                 _fmt(r["max_violation"], ".2e"), _fmt(r["joint_deviation"], ".4f"),
                 _fmt(hand, ".1f"))
        lines.append(cells + ((_fmt(r.get("torque_violation"), ".2e"),) if torque else ()))
    widths = [max(len(line[i]) for line in lines) for i in range(len(head))]
    out = ["  ".join(c.ljust(w) for c, w in zip(line, widths, strict=True)).rstrip()
           for line in lines]
    out.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(out)
