"""Hand-built constant-acceleration plans for servo tests and benchmarks.

These do not depend on any planner: each move is a synchronized trapezoid
(accelerate for ``t_acc``, coast ``t_coast``, decelerate ``t_acc``) from rest
to rest, so every joint switches at the same instants. A move from q0 to q1
has acceleration ``a = Δ / (t_acc (t_acc + t_coast))`` per joint. Joints with
Δ = 0 stay still (the joint-locking controller locks those in the hand).
"""

from __future__ import annotations

import itertools

import numpy as np

from dynamics.model import Arm
from planners.plan import Plan, Segment


def trapezoid(q0: np.ndarray, q1: np.ndarray, t_acc: float, t_coast: float,
              t0: float = 0.0) -> list[Segment]:
    """The segments (3, or 2 when ``t_coast`` is 0) of one rest-to-rest move."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    a = (q1 - q0) / (t_acc * (t_acc + t_coast))
    zero = np.zeros_like(q0)
    segs = [Segment(t0, t_acc, q0, zero, a)]
    q, qd = segs[-1].end_state()
    if t_coast > 0:
        segs.append(Segment(t0 + t_acc, t_coast, q, qd, zero))
        q, qd = segs[-1].end_state()
    segs.append(Segment(t0 + t_acc + t_coast, t_acc, q, qd, -a))
    return segs


def feasible_times(arm: Arm, dq: np.ndarray, scale: float = 0.8) -> tuple[float, float]:
    """(t_acc, t_coast) of the fastest synchronized trapezoid for the change
    ``dq`` within ``scale`` times the arm's velocity and acceleration limits."""
    vmax, amax = scale * arm.max_velocity, scale * arm.max_acceleration
    dq = np.abs(np.asarray(dq, float))
    # Without a coast: t_acc = sqrt(Δ/a); the peak velocity is sqrt(Δ a).
    t_acc = float(np.max(np.sqrt(dq / amax)))
    peak = dq / t_acc
    if np.all(peak <= vmax):
        return max(t_acc, 1e-3), 0.0
    # Coast at the slowest joint's velocity bound: v = Δ/(t_acc + t_coast).
    t_acc = float(np.max(vmax / amax))
    total = float(np.max(dq / vmax))  # t_acc + t_coast
    return t_acc, max(total - t_acc, 0.0)


def moves(arm: Arm, points: list[np.ndarray], scale: float = 0.8) -> Plan:
    """A plan through ``points`` (each (n,)), stopping at each one."""
    segs: list[Segment] = []
    times = [0.0]
    t = 0.0
    for a, b in itertools.pairwise(points):
        t_acc, t_coast = feasible_times(arm, b - a, scale)
        segs += trapezoid(a, b, t_acc, t_coast, t)
        t = segs[-1].t + segs[-1].duration
        times.append(t)
    return Plan("hand-built", "ok", segs, times)


def random_plan(arm: Arm, seed: int, n_moves: int = 3, span: float = 0.4,
                still_hand: bool = True) -> Plan:
    """A seeded plan of ``n_moves`` moves around the middle of the joint
    range; with ``still_hand`` every other move keeps the last three joints
    still (for joint locking)."""
    rng = np.random.default_rng(seed)
    lo, hi = arm.min_position, arm.max_position
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    q = mid + rng.uniform(-0.3, 0.3, arm.dof) * half
    points = [q]
    for i in range(n_moves):
        step = rng.uniform(-span, span, arm.dof) * np.minimum(half, 1.0)
        if still_hand and i % 2 == 1:
            step[max(arm.dof - 3, 0):] = 0.0
        q = np.clip(q + step, lo + 0.05 * half, hi - 0.05 * half)
        points.append(q)
    return moves(arm, points)
