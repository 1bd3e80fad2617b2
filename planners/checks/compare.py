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

Each row also has ``torque_ratio``: the verifier's largest |tau| / max_effort
(dense under torque limits). The result is a typed :class:`Comparison` of
:class:`ComparisonRow` s.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from planners.checks import deviation
from planners.checks.verify import VerifyReport, verify
from planners.motion import Plan
from planners.problem import Problem

TIME_SAMPLES = 1000
HAND_PATH_SAMPLES = 100


@dataclass(frozen=True)
class ComparisonRow:
    """One method's line: durations in s, deviations in rad (joint) and m (hand);
    None where the method has no plan."""

    method: str
    status: str
    reason: str
    duration: float | None = None
    compute_time: float = 0.0
    max_violation: float | None = None
    verified: bool = False
    joint_deviation: float | None = None
    hand_deviation: float | None = None
    duration_ratio: float | None = None
    continuity_error: float | None = None
    waypoint_error: float | None = None
    violations: tuple[str, ...] = ()
    torque_ratio: float | None = None


@dataclass(frozen=True)
class Comparison:
    """Every method's row; ``best`` is the shortest plan's method (None if none)."""

    rows: tuple[ComparisonRow, ...]
    best: str | None
    best_duration: float | None


def _sample_times(plan: Plan) -> np.ndarray:
    starts = plan.starts
    if len(starts) > 4 * TIME_SAMPLES:
        starts = starts[:: len(starts) // (4 * TIME_SAMPLES) + 1]
    return np.union1d(np.linspace(0.0, plan.duration, TIME_SAMPLES + 1), starts)


def deviations(plan: Plan, problem: Problem) -> tuple[float, float]:
    """Joint (rad) and hand (m) deviation of an ok plan from its waypoint polyline."""
    times, when = _sample_times(plan), np.asarray(plan.waypoint_times, float)
    q, vertices = np.split(deviation.positions(plan, np.concatenate([times, when])),
                           [len(times)])
    s = np.linspace(0.0, 1.0, HAND_PATH_SAMPLES + 1)[:-1]
    a, step = vertices[:-1, None, :], (vertices[1:] - vertices[:-1])[:, None, :]
    dense = np.concatenate([(a + s[None, :, None] * step).reshape(-1, vertices.shape[1]),
                            vertices[-1:]])
    both = deviation.hand_points(problem.arm, np.concatenate([q, dense]))
    hand, hand_path = both[:len(q)], both[len(q):]
    return (deviation.max_polyline_distance(q, vertices),
            deviation.max_polyline_distance(hand, hand_path))


def _row(name: str, plan: Plan, problem: Problem,
         report: VerifyReport | None = None) -> ComparisonRow:
    if not plan.segment_count:
        return ComparisonRow(name, plan.status, plan.reason, compute_time=plan.compute_time)
    rep = report if report is not None else verify(plan, problem)
    joint, hand = deviations(plan, problem)
    return ComparisonRow(name, plan.status, plan.reason, plan.duration, plan.compute_time,
                         float(rep.max_violation), bool(rep.ok), joint, hand, None,
                         float(rep.continuity_error), float(rep.waypoint_error),
                         tuple(rep.violations), rep.max_torque_ratio)


def compare(plans: dict[str, Plan], problem: Problem,
            reports: dict[str, VerifyReport] | None = None) -> Comparison:
    """Every plan's row (``duration_ratio`` = duration / the best's) and the best.
    ``reports``: ``verify(plan, problem)`` already computed per method (reused)."""
    reports = reports or {}
    rows = [_row(name, plan, problem, reports.get(name)) for name, plan in plans.items()]
    done = [r for r in rows if r.duration is not None and r.status == "ok"]
    best = min(done, key=lambda r: r.duration or 0.0) if done else None
    if best is not None:
        top = best.duration or 0.0
        rows = [r if r.duration is None else
                _with_ratio(r, r.duration / top if top > 0 else 1.0) for r in rows]
    return Comparison(tuple(rows), best.method if best else None,
                      best.duration if best else None)


def _with_ratio(row: ComparisonRow, ratio: float) -> ComparisonRow:
    return replace(row, duration_ratio=ratio)


def _fmt(value: float | None, spec: str) -> str:
    return "-" if value is None else format(value, spec)


def format_table(comparison: Comparison) -> str:
    """The comparison as a fixed-width text table (what the CLI prints)."""
    torque = any(r.torque_ratio is not None for r in comparison.rows)
    head = ("method", "status", "duration s", "ratio", "compute ms", "max violation",
            "joint dev rad", "hand dev mm") + (("torque ratio",) if torque else ())
    lines = [head]
    for r in comparison.rows:
        hand = None if r.hand_deviation is None else r.hand_deviation * 1e3
        cells = (r.method, r.status, _fmt(r.duration, ".4f"), _fmt(r.duration_ratio, ".4f"),
                 _fmt(r.compute_time * 1e3, ".1f"), _fmt(r.max_violation, ".2e"),
                 _fmt(r.joint_deviation, ".4f"), _fmt(hand, ".1f"))
        lines.append(cells + ((_fmt(r.torque_ratio, ".4f"),) if torque else ()))
    widths = [max(len(line[i]) for line in lines) for i in range(len(head))]
    out = ["  ".join(c.ljust(w) for c, w in zip(line, widths, strict=True)).rstrip()
           for line in lines]
    out.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(out)
