"""One joint's minimum time and infeasible durations in closed form, and the
common duration of several joints (the bounds half of ``phase``; ``phase``
re-exports every public name here).

The minimum time is bang-bang (the two full-acceleration lines of the
(x, v²) plane meet) or coasts at a velocity bound; the durations above it
are feasible except at most one open gap, which needs both boundary
velocities of one sign and a move too short to stop and start again.
Pure functions on floats or arrays (broadcast). Units: x in rad or m, v in
/s, a in /s², times in s; ``vmin < 0 < vmax``, ``amin < 0 < amax``.
"""

from __future__ import annotations

import numpy as np

from planners.switching.profile import EPS, GAP_SLACK

ArrayLike = float | np.ndarray


def min_time(x0: ArrayLike, v0: ArrayLike, x1: ArrayLike, v1: ArrayLike, vmin: ArrayLike,
             vmax: ArrayLike, amin: ArrayLike, amax: ArrayLike) -> np.ndarray:
    """Minimum time (s), closed form: the better of the *up* family (amax then
    amin, peak velocity clipped to vmax with a coast) and its mirror image."""
    up = _min_time_up(*(np.asarray(a, dtype=float) for a in (x0, v0, x1, v1, vmax, amin, amax)))
    down = _min_time_up(*(-np.asarray(a, dtype=float)
                          for a in (x0, v0, x1, v1, vmin, amax, amin)))
    return np.minimum(up, down)


def _min_time_up(x0: np.ndarray, v0: np.ndarray, x1: np.ndarray, v1: np.ndarray,
                 vmax: np.ndarray, amin: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Bang-bang amax then amin through peak vp >= max(v0, v1); inf if none."""
    D = x1 - x0
    b = -amin
    s = (2.0 * amax * b * D + b * v0 * v0 + amax * v1 * v1) / (amax + b)  # vp²
    top = np.maximum(v0, v1)
    # rounding slack on vp² (a peak equal to v0 or v1 is a one-phase profile)
    tol = 64 * EPS * (top * top + np.abs(s) + (b * v0 * v0 + amax * v1 * v1) / (amax + b))
    root = np.sqrt(np.maximum(s, 0.0))
    # the smallest valid peak: -sqrt(s) when it is still >= top (top < 0), else +sqrt(s);
    # top itself when s = top² up to rounding (between identical states: exactly 0 s)
    vp = np.where(np.abs(s - top * top) <= tol, top,
                  np.where((top < 0.0) & (s <= top * top), -root, np.maximum(root, top)))
    valid = (s >= -tol) & ((top < 0.0) | (s >= top * top - tol))
    bang = (vp - v0) / amax + (vp - v1) / b
    over = vp > vmax
    if not over.any():  # no peak reaches vmax: no coast (same values, fewer operations)
        return np.where(valid, np.maximum(bang, 0.0), np.inf)
    coast = ((vmax - v0) / amax + (vmax - v1) / b
             + (D - (vmax * vmax - v0 * v0) / (2.0 * amax)
                - (vmax * vmax - v1 * v1) / (2.0 * b)) / vmax)
    t = np.where(over, coast, bang)
    return np.where(valid, np.maximum(t, 0.0), np.inf)



def infeasible_interval(x0: ArrayLike, v0: ArrayLike, x1: ArrayLike, v1: ArrayLike,
                        vmin: ArrayLike, vmax: ArrayLike, amin: ArrayLike,
                        amax: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The open interval of durations above the minimum with no profile
    (gap_lo, gap_hi); empty (gap_lo == gap_hi == 0) when there is none.

    Closed form: a gap needs v0, v1 of one sign, say > 0, and a move too short
    to stop and start again (c = D - v0²/(2|amin|) - v1²/(2 amax) < 0). Near
    vc = 0 the distance left for a coast is c + k vc², k = 1/(2|amin|) +
    1/(2 amax), so the bang-bang troughs are vc = ±u, u = sqrt(-c/k). If
    u <= min(v0, v1) the forward profiles end at trough +u and the reversing
    ones start at trough -u (or at a coast at vmin when u > |vmin|)."""
    up = _gap_positive(*(np.asarray(a, dtype=float) for a in (x0, v0, x1, v1, vmin, amin, amax)))
    down = _gap_positive(*(-np.asarray(a, dtype=float)
                           for a in (x0, v0, x1, v1, vmax, amax, amin)))
    return np.maximum(up[0], down[0]), np.maximum(up[1], down[1])


def _gap_positive(x0: np.ndarray, v0: np.ndarray, x1: np.ndarray, v1: np.ndarray,
                  vmin: np.ndarray, amin: np.ndarray,
                  amax: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The gap for v0, v1 > 0 (zeros elsewhere)."""
    same = (v0 > 0) & (v1 > 0)
    if not same.any():  # no joint/candidate pair moves forward at both ends: no gap
        zero = np.zeros(np.broadcast_shapes(x0.shape, v0.shape, x1.shape, v1.shape,
                                            vmin.shape, amin.shape, amax.shape))
        return zero, zero.copy()
    b = -amin
    k = 0.5 / b + 0.5 / amax
    c = (x1 - x0) - 0.5 * v0 * v0 / b - 0.5 * v1 * v1 / amax
    top = np.minimum(v0, v1)
    u = np.sqrt(np.maximum(-c / k, 0.0))
    # u <= top up to rounding: min_time may then still use the forward branch
    near = u <= top * (1.0 + 1e-9) + 1e-12
    u = np.minimum(u, top)
    # plus the rounding of lo's cancelling terms, so that a rigid profile (full
    # acceleration, feasible for one duration only: t_min = lo) stays feasible
    # when another joint's t_min rounds a hair above it
    lo = (v0 - u) / b + (v1 - u) / amax + (64 * EPS * (v0 / b + v1 / amax) + GAP_SLACK)
    w = np.maximum(u, 0.0)
    reverse = (v0 + w) / b + (v1 + w) / amax
    with np.errstate(divide="ignore", invalid="ignore"):
        coast = ((v0 - vmin) / b + (v1 - vmin) / amax + (c + k * vmin * vmin) / vmin)
    hi = np.where(u <= -vmin, reverse, coast)
    gap = same & (c < 0) & near & (hi > lo)
    return np.where(gap, lo, 0.0), np.where(gap, hi, 0.0)


def common_duration(t_min: np.ndarray, gap_lo: np.ndarray, gap_hi: np.ndarray) -> np.ndarray:
    """Smallest T >= max_j t_min that lies in no joint's open gap; arrays
    (..., n) -> (...)."""
    T = np.max(t_min, axis=-1)
    for _ in range(t_min.shape[-1] + 1):
        blocked = (gap_lo < T[..., None]) & (T[..., None] < gap_hi)
        if not np.any(blocked):
            break
        T = np.maximum(T, np.max(np.where(blocked, gap_hi, -np.inf), axis=-1))
    return T
