"""Synchronising the joints of every waypoint segment, compiled (numba).

For K segments between states (K, n) this computes, in one compiled call,
what ``switching.synchronize`` promises: every joint's minimum time and
infeasible gap (``profile.min_time_gap``), the smallest common
duration outside every gap (``phase.common_duration``), each joint's profile
of that duration (``profile.profile``), and the critical joint's
profile scaled onto the joints whose boundary velocities are proportional to
their displacement (``follow_lead``). The operations are the numpy
reference's, in the same order, so the results are the same bit for bit
(``tests/test_switching.py`` compares them with ``phase.py`` on random
segments).

Profiles are one array (6, K, n): rows ``A1, A3, VC, T1, T2, T3`` (/s², /s,
s), as the fields of ``phase.Profile``.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit
from planners.switching.box import coast_bounds, profile_in, time_gap

A1, A3, VC, T1, T2, T3 = range(6)


@njit
def common_duration(t_min: np.ndarray, gap_lo: np.ndarray, gap_hi: np.ndarray) -> float:
    """``phase.common_duration`` of one segment: the smallest T >= max t_min
    (s) in no joint's open gap; arrays (n,)."""
    n = t_min.shape[0]
    T = -math.inf
    for j in range(n):  # np.max: NaN propagates
        T = math.nan if (T != T or t_min[j] != t_min[j]) else max(T, t_min[j])
    for _ in range(n + 1):
        top = -math.inf
        blocked = False
        for j in range(n):
            if gap_lo[j] < T < gap_hi[j]:
                blocked = True
                top = max(top, gap_hi[j])
        if not blocked:
            break
        T = max(T, top)
    return T


@njit
def _lead(t_min: np.ndarray) -> int:
    """np.argmax of (n,): the first maximum (the first NaN if any)."""
    best = 0
    for j in range(t_min.shape[0]):
        if t_min[j] != t_min[j]:
            return j
        if t_min[j] > t_min[best]:
            best = j
    return best


@njit
def follow_lead_row(prof: np.ndarray, k: int, t_min: np.ndarray, q0: np.ndarray,
                    v0: np.ndarray, q1: np.ndarray, v1: np.ndarray, vmin: np.ndarray,
                    vmax: np.ndarray, amin: np.ndarray, amax: np.ndarray) -> None:
    """Where a joint's boundary velocities are proportional to its displacement with
    the ratio of the segment's critical joint (rest to rest, say), give it the
    critical joint's profile scaled by D_j / D_lead: the same switching times,
    exactly on the straight joint-space line; only where the lead moves
    monotonically and the scaled velocity and accelerations respect the joint's own
    limits. Segment k of ``prof`` (6, K, n), in place; states (n,) of that segment,
    limits (n,) (accelerations: this segment's). The numpy statement is the test
    oracle ``tests/reference/switching.py``."""
    lead = _lead(t_min)
    d_lead = q1[lead] - q0[lead]
    a1, a3, vc = prof[A1, k, lead], prof[A3, k, lead], prof[VC, k, lead]
    t1, t2, t3 = prof[T1, k, lead], prof[T2, k, lead], prof[T3, k, lead]
    v0l, v1l = v0[lead], v1[lead]
    sign = 1.0 if d_lead > 0 else (-1.0 if d_lead < 0 else (0.0 if d_lead == 0 else d_lead))
    for j in range(q0.shape[0]):
        r = (q1[j] - q0[j]) / d_lead if d_lead != 0.0 else math.nan
        top = vmax[j] if (vmax[j] >= -vmin[j] or vmax[j] != vmax[j]) else -vmin[j]
        tol = 1e-12 * top
        ok = (abs(v0[j] - r * v0l) <= tol and abs(v1[j] - r * v1l) <= tol
              and sign * v0l >= 0 and sign * vc >= 0 and sign * v1l >= 0
              and r * vc <= vmax[j] and r * vc >= vmin[j])
        ok = ok and (t1 == 0 or (r * a1 <= amax[j] and r * a1 >= amin[j]))
        ok = ok and (t3 == 0 or (r * a3 <= amax[j] and r * a3 >= amin[j]))
        if ok and math.isfinite(r):
            prof[A1, k, j], prof[A3, k, j], prof[VC, k, j] = r * a1, r * a3, r * vc
            prof[T1, k, j], prof[T2, k, j], prof[T3, k, j] = t1, t2, t3


@njit
def synchronize_arrays(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray,
                       vmin: np.ndarray, vmax: np.ndarray, amin: np.ndarray,
                       amax: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Common durations T (K,) s and profiles (6, K, n) for K segments from
    states (q0, v0) to (q1, v1), (K, n) each; velocity limits (n,), acceleration
    limits per segment (K, n); no position limits."""
    n = q0.shape[1]
    return synchronize_box(q0, v0, q1, v1, np.full(n, -math.inf), np.full(n, math.inf),
                           vmin, vmax, amin, amax)


@njit
def synchronize_box(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray,
                    pmin: np.ndarray, pmax: np.ndarray, vmin: np.ndarray, vmax: np.ndarray,
                    amin: np.ndarray, amax: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`synchronize_arrays` inside the position limits pmin, pmax (n,):
    a joint whose turning back would pass a limit coasts on the other side of
    0 (``box``); a segment no common duration exists for gets T = inf."""
    K, n = q0.shape
    T = np.empty(K)
    prof = np.empty((6, K, n))
    t_min, lo, hi = np.empty(n), np.empty(n), np.empty(n)
    clo, chi = np.empty(n), np.empty(n)
    for k in range(K):
        for j in range(n):
            clo[j], chi[j] = coast_bounds(q0[k, j], v0[k, j], q1[k, j], v1[k, j], pmin[j],
                                          pmax[j], vmin[j], vmax[j], amin[k, j], amax[k, j])
            t_min[j], lo[j], hi[j] = time_gap(q0[k, j], v0[k, j], q1[k, j], v1[k, j],
                                              pmin[j], pmax[j], vmin[j], vmax[j], amin[k, j],
                                              amax[k, j])
        Tk = common_duration(t_min, lo, hi)
        T[k] = Tk
        for j in range(n):
            p = profile_in(Tk, q0[k, j], v0[k, j], q1[k, j], v1[k, j], clo[j], chi[j],
                           vmin[j], vmax[j], amin[k, j], amax[k, j])
            for i in range(6):
                prof[i, k, j] = p[i]
        follow_lead_row(prof, k, t_min, q0[k], v0[k], q1[k], v1[k], clo, chi, amin[k],
                        amax[k])
    return T, prof
