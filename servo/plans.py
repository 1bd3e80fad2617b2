"""A hand-built trapezoid, for tests that need a closed-form plan.

The servo's tests and benchmark run on the product's switching plans
(:mod:`servo.switching_plans`). This module is kept only for the tests that
check the servo against a closed-form answer (the reference's feed-forward
across a switching point that falls inside a control period): a
synchronized rest-to-rest trapezoid (accelerate ``t_acc``, coast
``t_coast``, decelerate ``t_acc``) with acceleration
``a = Δ / (t_acc (t_acc + t_coast))`` per joint.
"""

from __future__ import annotations

import numpy as np

from planners.motion import Segment


def trapezoid(q0: np.ndarray, q1: np.ndarray, t_acc: float, t_coast: float,
              t0: float = 0.0) -> list[Segment]:
    """The segments (3, or 2 when ``t_coast`` is 0) of the rest-to-rest move
    from ``q0`` to ``q1`` ((n,), rad or m) starting at ``t0`` (times in s)."""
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
