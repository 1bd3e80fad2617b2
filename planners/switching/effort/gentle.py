"""The gentlest profiles of given durations, and the torque samples of a plan
(compiled with numba, ``planners.jit``).

For a waypoint segment of duration T every joint runs the bang-bang profile of
the smallest scale alpha in (0, 1] of its acceleration capacity (cmin, cmax)
for which T is one of its feasible durations (``profile.min_time_gap``: at
least its minimum time, outside its gap) and the profile stays inside the
position limits: every joint just in time, none faster than it must — the
least acceleration, so the least torque and the least coupling into the other
joints. The critical joint runs at its capacity (alpha = 1 at the segment's
shortest T). alpha is found by bisection to ``ALPHA_TOL`` (relative), so each
joint's minimum time is a hair below T and its profile of duration T exists.

Arrays: states q, v (W, n) at the waypoints, durations T (K,) s, capacities
(2, K, n) (min < 0 < max, /s²), profiles (6, K, n) as in ``synchronize``.
"""

from __future__ import annotations

import numpy as np

from planners.jit import njit
from planners.switching.profile import min_time_gap, profile

#: Relative precision of the bisection on a joint's acceleration scale, and its
#: least value (a joint that does not move needs no acceleration at all).
ALPHA_TOL = 1e-5
ALPHA_MIN = 1e-6
#: Relative slack on the position limits of a profile (rounding).
POSITION_SLACK = 1e-12


@njit
def _within(x0: float, v0: float, p: tuple[float, float, float, float, float, float],
            xmin: float, xmax: float) -> bool:
    """Whether the profile p = (a1, a3, vc, t1, t2, t3) from (x0, v0) stays in
    [xmin, xmax]: its extremes are where v crosses 0 inside a ramp."""
    a1, a3, vc, t1, t2, t3 = p
    tol = POSITION_SLACK * max(1.0, abs(xmax) + abs(xmin))
    if v0 * vc < 0.0 and a1 != 0.0:  # the first ramp reverses: extreme at v = 0
        x = x0 - 0.5 * v0 * v0 / a1
        if x < xmin - tol or x > xmax + tol:
            return False
    x3 = x0 + v0 * t1 + 0.5 * a1 * t1 * t1 + vc * t2
    if vc * (vc + a3 * t3) < 0.0 and a3 != 0.0:  # the last ramp reverses
        x = x3 - 0.5 * vc * vc / a3
        if x < xmin - tol or x > xmax + tol:
            return False
    return True


@njit
def _fits(T: float, x0: float, v0: float, x1: float, v1: float, vmin: float, vmax: float,
          amin: float, amax: float) -> bool:
    """Whether T is a feasible duration with these bounds (not the positions)."""
    t, lo, hi = min_time_gap(x0, v0, x1, v1, vmin, vmax, amin, amax)
    return t <= T and not (lo < T < hi)


@njit
def gentle(T: float, x0: float, v0: float, x1: float, v1: float, lim: np.ndarray, j: int,
           cmin: float, cmax: float) -> float:
    """The smallest acceleration scale alpha in (0, 1] (to ALPHA_TOL) at which
    joint j can move from (x0, v0) to (x1, v1) in exactly T s inside its
    position limits; -1 when not even alpha = 1 can. lim (4, n): position and
    velocity bounds (min, max)."""
    vmin, vmax, xmin, xmax = lim[2, j], lim[3, j], lim[0, j], lim[1, j]
    if not _fits(T, x0, v0, x1, v1, vmin, vmax, cmin, cmax):
        return -1.0
    lo, hi = 0.0, 1.0
    while hi - lo > ALPHA_TOL * hi and hi > ALPHA_MIN:
        mid = 0.5 * (lo + hi)
        if _fits(T, x0, v0, x1, v1, vmin, vmax, mid * cmin, mid * cmax):
            hi = mid
        else:
            lo = mid
    while hi < 1.0 and not _within(x0, v0, profile(T, x0, v0, x1, v1, vmin, vmax, hi * cmin,
                                                    hi * cmax), xmin, xmax):
        hi = min(1.0, hi * 1.25)  # gentler would overshoot a position limit: firmer
    return hi


@njit
def profiles_at(T: np.ndarray, q: np.ndarray, v: np.ndarray, lim: np.ndarray,
                cap: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(alpha (K, n), profiles (6, K, n), ok (K,)): every joint's gentlest profile
    of duration T[k] on every active segment (the others: coasting at 0, not a
    motion to use); ok[k] is False where some joint cannot make T[k] (its row of
    alpha is then -1 and its profiles are not filled)."""
    K, n = T.shape[0], q.shape[1]
    alpha = np.full((K, n), -1.0)
    prof = np.zeros((6, K, n))
    ok = np.ones(K, dtype=np.bool_)
    for k in range(K):
        if not active[k]:
            prof[4, k, :] = T[k]  # t2: a placeholder piece of the right duration
            continue
        for j in range(n):
            a = gentle(T[k], q[k, j], v[k, j], q[k + 1, j], v[k + 1, j], lim, j,
                       cap[0, k, j], cap[1, k, j])
            if a < 0.0:
                ok[k] = False
                break
            alpha[k, j] = a
            p = profile(T[k], q[k, j], v[k, j], q[k + 1, j], v[k + 1, j], lim[2, j],
                        lim[3, j], a * cap[0, k, j], a * cap[1, k, j])
            for i in range(6):
                prof[i, k, j] = p[i]
    return alpha, prof, ok


@njit
def samples(starts: np.ndarray, durations: np.ndarray, q: np.ndarray, qd: np.ndarray,
            qdd: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(index (S * count,), q, qd (S * count, n)): the states at ``count`` evenly
    spaced fractions (both ends included) of every plan segment, by exact
    integration; index is each sample's segment."""
    S, n = q.shape
    idx = np.empty(S * count, dtype=np.int64)
    xs = np.empty((S * count, n))
    vs = np.empty((S * count, n))
    for s in range(S):
        for i in range(count):
            tau = durations[s] * (i / (count - 1)) if count > 1 else 0.0
            r = s * count + i
            idx[r] = s
            for j in range(n):
                xs[r, j] = q[s, j] + qd[s, j] * tau + 0.5 * qdd[s, j] * tau * tau
                vs[r, j] = qd[s, j] + qdd[s, j] * tau
    return idx, xs, vs


@njit
def torques(d: np.ndarray, e: np.ndarray, qdd: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """tau (m, n) = D (m, n, n) · qdd[idx] + E (m, n): Paul's split at the samples."""
    m, n = e.shape
    out = np.empty((m, n))
    for r in range(m):
        a = qdd[idx[r]]
        for i in range(n):
            acc = e[r, i]
            for j in range(n):
                acc += d[r, i, j] * a[j]
            out[r, i] = acc
    return out
