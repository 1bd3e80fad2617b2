"""Initial points of the IPOPT baseline, packed as decision vectors of a Layout.

The warm start (normally the switching plan) is packed exactly where an interval
has at most K pieces, else resampled onto K equal pieces. Without one, a
synchronised three-phase profile per interval. With torque limits a start is
first slowed uniformly (h·s, a/s², q̇/s: the same path) until its torques at the
check points fit, so IPOPT starts near-feasible. Also ``per_interval``: the
number K of pieces per interval. Units: SI.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from planners.motion import Plan
from planners.optimal.nlp import (
    TORQUE_SEGMENTS,
    Layout,
    torque_function,
    torque_rows,
    torque_states,
)
from planners.problem import Problem

#: Warm-start pieces shorter than this (s) are ignored (IPOPT leaves unused pieces at ~0).
MIN_PIECE = 1e-7
#: Piece-count buckets for kinematic NLPs (so that solvers are reused across requests).
BUCKETS = (2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64)


def pieces_from_plan(plan: Plan, n_intervals: int) -> list[list[tuple[float, float]]]:
    """Per interval, the (start time, duration) of the plan's constant-acceleration
    pieces, cut at the plan's waypoint times."""
    wt = np.asarray(plan.waypoint_times, float)
    cuts = np.union1d([s.t for s in plan.segments], wt)
    out: list[list[tuple[float, float]]] = []
    for m in range(n_intervals):
        inside = cuts[(cuts >= wt[m]) & (cuts <= wt[m + 1])]
        pts = np.union1d(inside, [wt[m], wt[m + 1]])
        out.append([(float(t0), float(t1 - t0)) for t0, t1 in itertools.pairwise(pts)
                    if t1 - t0 > MIN_PIECE])
    return out


def _subdivide(pieces: list[tuple[float, float]], k: int) -> list[tuple[float, float]]:
    """Split the longest piece in half until there are k pieces."""
    pieces = list(pieces)
    while len(pieces) < k:
        i = int(np.argmax([d for _, d in pieces]))
        t0, d = pieces[i]
        pieces[i:i + 1] = [(t0, d / 2), (t0 + d / 2, d / 2)]
    return pieces


def x_from_plan(plan: Plan, layout: Layout) -> np.ndarray:
    """Pack a plan (e.g. the switching plan) as a decision vector of ``layout``:
    exactly when an interval has at most K pieces; otherwise K equal pieces with the
    plan's mean acceleration on each (nodes on the plan, so a near-feasible guess)."""
    traj = plan.trajectory()
    pieces: list[tuple[float, float]] = []
    exact = []
    for iv in pieces_from_plan(plan, layout.intervals):
        if len(iv) <= layout.per_interval:
            pieces += _subdivide(iv, layout.per_interval)
            exact += [True] * layout.per_interval
        else:
            cuts = np.linspace(iv[0][0], iv[-1][0] + iv[-1][1], layout.per_interval + 1)
            pieces += [(float(a), float(b - a)) for a, b in itertools.pairwise(cuts)]
            exact += [False] * layout.per_interval
    starts = np.array([p[0] for p in pieces])
    h = np.array([p[1] for p in pieces])
    q, qd, _ = traj.at_time(np.append(starts, starts[-1] + h[-1]))
    mean = (qd[1:] - qd[:-1]) / h[:, None]
    a = np.where(np.array(exact)[:, None], traj.at_time(starts + h / 2)[2], mean)
    return layout.pack(h, a, q, qd)


def x_three_phase(problem: Problem, layout: Layout) -> np.ndarray:
    """A synchronised three-phase profile per interval (equal thirds), slow enough for
    the acceleration and velocity limits, stopping where a velocity is free."""
    qw, vw = problem.filled()
    lim = problem.limits
    hs, acc = [], []
    for m in range(layout.intervals):
        d, v0, v1 = qw[m + 1] - qw[m], vw[m], vw[m + 1]
        for total in 0.05 * 1.25 ** np.arange(60):
            t = total / 3
            vc = (d / t - 0.5 * (v0 + v1)) / 2
            a1, a3 = (vc - v0) / t, (v1 - vc) / t
            ok_a = all(np.all((x >= lim.min_acceleration) & (x <= lim.max_acceleration))
                       for x in (a1, a3))
            if ok_a and np.all((vc >= lim.min_velocity) & (vc <= lim.max_velocity)):
                break
        pieces = _subdivide([(0.0, t), (t, t), (2 * t, t)], layout.per_interval)
        for p0, dur in pieces:
            hs.append(dur)
            acc.append(a1 if p0 < t - 1e-12 else (np.zeros_like(a1) if p0 < 2 * t - 1e-12 else a3))
    h, a = np.array(hs), np.array(acc)
    start = problem.waypoints[0]
    q, qd = [np.asarray(start.q, float)], [np.asarray(start.qd, float)]
    for hk, ak in zip(h, a, strict=True):
        q.append(q[-1] + qd[-1] * hk + 0.5 * ak * hk * hk)
        qd.append(qd[-1] + ak * hk)
    return layout.pack(h, a, np.array(q), np.array(qd))


def scaled(x: np.ndarray, layout: Layout, s: float) -> np.ndarray:
    """The same path run ``s`` times slower: h·s, a/s², q̇/s."""
    h, a, q, qd = layout.split(x)
    return layout.pack(h * s, a / (s * s), q, qd / s)


def torque_ratio(problem: Problem, x: np.ndarray, layout: Layout) -> float:
    """max |F| / max_effort at the TORQUE_FRACTIONS of every segment of x."""
    h, a, q, qd = layout.split(x)
    states = torque_states(h[:, None], a, q, qd, np.vstack)
    tau = np.asarray(torque_function(problem).map(states[0].shape[1])(*states))
    rows = torque_rows(tau, layout.segments)
    return float(np.max(np.abs(rows).T / problem.limits.max_effort))


def slow_enough(problem: Problem, x: np.ndarray, layout: Layout) -> tuple[np.ndarray, float]:
    """The least uniform time scale s in [1, 8] (bisection to 1%) at which x's node
    torques are within the limits; s = 8 if none is."""
    if torque_ratio(problem, x, layout) <= 1.0:
        return x, 1.0
    lo, hi = 1.0, 8.0
    if torque_ratio(problem, scaled(x, layout, hi), layout) > 1.0:
        return scaled(x, layout, hi), hi
    while hi / lo > 1.01:
        mid = float(np.sqrt(lo * hi))
        if torque_ratio(problem, scaled(x, layout, mid), layout) <= 1.0:
            hi = mid
        else:
            lo = mid
    return scaled(x, layout, hi), hi


def per_interval(problem: Problem, warm: Plan | None, segments: int | None) -> int:
    """K, the pieces per interval: ``segments`` if given; with torque limits
    ``TORQUE_SEGMENTS``; else the warm start's largest piece count plus slack (or
    3n + 1 without one), rounded up to a bucket so that solvers are reused."""
    if segments is not None:
        return max(int(segments), 3)
    if problem.torque_limits:
        return TORQUE_SEGMENTS
    need = 3 * problem.dof + 1
    if warm is not None:
        need = max(len(p) for p in pieces_from_plan(warm, len(problem.waypoints) - 1)) + 2
    return next((b for b in BUCKETS if b >= need), need)


def initial_points(problem: Problem, layout: Layout, warm: Plan | None, extra: int,
                   ) -> tuple[list[tuple[str, np.ndarray]], dict[str, Any]]:
    """Initial points: the warm start (torque-scaled if needed), then ``extra`` others."""
    notes: dict[str, Any] = {}
    primary = x_from_plan(warm, layout) if warm is not None else x_three_phase(problem, layout)
    name = "warm_start" if warm is not None else "three_phase"
    if problem.torque_limits:
        notes["warm_start_torque_ratio"] = torque_ratio(problem, primary, layout)
        primary, scale = slow_enough(problem, primary, layout)
        notes["warm_start_time_scale"] = scale
    starts = [(name, primary)]
    rng = np.random.default_rng(0)
    for i in range(extra):
        if i == 0 and warm is not None:
            x = x_three_phase(problem, layout)
            starts.append(("three_phase", slow_enough(problem, x, layout)[0]
                           if problem.torque_limits else x))
        else:
            factor = float(rng.uniform(1.05, 1.6))
            starts.append((f"scaled_{factor:.3f}", scaled(primary, layout, factor)))
    return starts, notes
