"""Acceleration capacities (2, K, n): how fast each joint may accelerate on each
waypoint segment, each way, within its effort.

A joint's torque is tau_j = sum_l D_jl(q) a_l + E_j(q, q̇) (Paul's split). With
the other joints' accelerations and the state fixed, joint j's acceleration a_j
(of sign s) may grow until its own torque meets the effort:
|a_j| + (effort_j - s tau_j) / D_jj. Its *capacity* on a segment, each way, is
the least of that over the states where it accelerates that way:

- :func:`static`: at rest at both ends of every segment (the first guess:
  gravity and inertia, no coupling, no velocity terms);
- :func:`refined`: at the samples of a plan (velocities, coupling and the
  configurations the motion really visits); a joint that does not accelerate
  one way on a segment keeps its capacity there.

Capacities stay within the acceleration limits and above ``FLOOR`` of them.
Units: /s² (rad or m); effort in N·m or N.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from planners.problem import Problem

#: (q, qd) (m, n) -> (D (m, n, n) kg·m², E (m, n) N·m): Paul's terms.
Terms = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
#: Least capacity, as a share of the acceleration limit.
FLOOR = 1e-6


def clip(cap: np.ndarray, kin: np.ndarray) -> np.ndarray:
    """Capacities (2, K, n) inside [FLOOR x kin, kin] each way (kin: the limits)."""
    lo = np.minimum(np.maximum(cap[0], kin[0]), FLOOR * kin[0])
    hi = np.maximum(np.minimum(cap[1], kin[1]), FLOOR * kin[1])
    return np.stack((lo, hi))


def _per_inertia(x: np.ndarray, diag: np.ndarray, fill: float) -> np.ndarray:
    """x / D_jj, ``fill`` where a joint has no inertia of its own (a massless link:
    its effort does not bound its acceleration)."""
    return np.divide(x, diag, out=np.full(np.broadcast(x, diag).shape, fill), where=diag > 0.0)


def static(problem: Problem, terms: Terms, kin: np.ndarray) -> np.ndarray:
    """(effort - g) / D_jj and (-effort - g) / D_jj at rest at the waypoints (free
    positions interpolated), the tighter of a segment's two ends."""
    q, _ = problem.filled()
    d, g = terms(q, np.zeros_like(q))
    diag = np.einsum("wjj->wj", d)
    eff = problem.effort
    hi, lo = _per_inertia(eff - g, diag, np.inf), _per_inertia(-eff - g, diag, -np.inf)
    return clip(np.stack((np.maximum(lo[:-1], lo[1:]), np.minimum(hi[:-1], hi[1:]))), kin)


def refined(cap: np.ndarray, kin: np.ndarray, segment: np.ndarray, qdd: np.ndarray,
            d: np.ndarray, tau: np.ndarray, effort: np.ndarray) -> np.ndarray:
    """Capacities from a plan's samples: ``segment`` (m,) the waypoint segment of
    each sample, ``qdd`` (m, n) its accelerations, ``d`` (m, n, n), ``tau`` (m, n)."""
    diag = np.einsum("mjj->mj", d)
    sign = np.sign(qdd)
    own = np.abs(qdd) + _per_inertia(effort - sign * tau, diag, np.inf)
    out = cap.copy()
    for side, s in ((0, -1.0), (1, 1.0)):
        for k in range(cap.shape[1]):
            rows = (sign == s) & (segment == k)[:, None]
            least = np.where(rows, own, np.inf).min(axis=0)
            out[side, k] = np.where(np.isfinite(least), s * least, cap[side, k])
    return clip(out, kin)
