"""Position limits in the phase plane, compiled (numba): which coast velocities
keep one joint's profile inside its position limits, and the minimum time, gap
and profile of a duration under that restriction.

An accelerate–coast–accelerate profile from (x0, v0) to (x1, v1) turns back
(its velocity changes sign) at most in its first ramp and in its last ramp, and
only there can it leave the range between x0 and x1. A turn in the first ramp
(v0 > 0 and coast velocity vc <= 0) reaches x0 + v0²/(2|amin|), the least
overshoot any motion from v0 has; a turn in the last ramp (v1 < 0 and vc >= 0)
comes from x1 + v1²/(2|amin|), the least any motion arriving with v1 has (and
mirrored for the other signs, with amax). So where such a turn point lies beyond
a position limit, *every* motion that turns there leaves the limits, and the
profiles that do not turn are exactly those with vc on the other side of 0:
:func:`coast_bounds` narrows the velocity range [vmin, vmax] to [0, vmax] or
[vmin, 0]. Both at once: no motion exists (the proof ``planners.limits`` states).

On one side of vc = 0 a joint's feasible durations are one interval (T(vc) is
monotone there, ``profile``): :func:`time_gap` returns its start as the minimum
time and the rest as a gap (t_max, inf) when the interval ends. Unrestricted
(position limits infinite or far), every function here returns exactly what
``profile.min_time_gap`` and ``profile.profile`` return.

Units: x in rad or m, v in /s, a in /s², T in s.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit
from planners.switching.profile import min_time_gap, piece_span, profile, profile_on

INF = math.inf
#: Slack (relative to the position range, at least 1 rad or m) before a turn
#: point counts as beyond a limit: the rounding of the braking distance.
TURN_TOL = 1e-12


@njit
def turns(x0: float, v0: float, x1: float, v1: float, pmin: float, pmax: float,
          amin: float, amax: float) -> tuple[bool, bool]:
    """(must keep vc > 0, must keep vc < 0): whether turning back in the first
    or last ramp would pass a position limit (see the module docstring)."""
    tol = TURN_TOL * max(1.0, abs(pmin) + abs(pmax))
    up = ((v0 > 0.0 and x0 - 0.5 * v0 * v0 / amin > pmax + tol)
          or (v1 > 0.0 and x1 - 0.5 * v1 * v1 / amax < pmin - tol))
    down = ((v0 < 0.0 and x0 - 0.5 * v0 * v0 / amax < pmin - tol)
            or (v1 < 0.0 and x1 - 0.5 * v1 * v1 / amin > pmax + tol))
    return up, down


@njit
def coast_bounds(x0: float, v0: float, x1: float, v1: float, pmin: float, pmax: float,
                 vmin: float, vmax: float, amin: float, amax: float) -> tuple[float, float]:
    """The coast velocities (lo, hi) whose profiles stay inside [pmin, pmax]:
    [vmin, vmax] narrowed to [0, vmax] or [vmin, 0] (both: [0, 0], nothing)."""
    up, down = turns(x0, v0, x1, v1, pmin, pmax, amin, amax)
    return (0.0 if up else vmin), (0.0 if down else vmax)


@njit
def _breakpoints(v0: float, v1: float, lo: float, hi: float
                 ) -> tuple[float, float, float, float, float]:
    """``profile``'s piece breakpoints clipped to the coast range [lo, hi]."""
    low, high = min(v0, v1), max(v0, v1)
    inner = (min(low, 0.0), min(max(0.0, low), high), max(high, 0.0))
    return (lo, min(max(inner[0], lo), hi), min(max(inner[1], lo), hi),
            min(max(inner[2], lo), hi), hi)


@njit
def _one_side(x0: float, v0: float, x1: float, v1: float, lo: float, hi: float,
              amin: float, amax: float) -> tuple[float, float, float]:
    """(t_min, gap_lo, gap_hi) with the coast velocity in [lo, hi] (one side of
    0): the durations of the pieces there form one interval [t_min, t_max]."""
    pts = _breakpoints(v0, v1, lo, hi)
    t_min, t_max = INF, -INF
    for k in range(4):
        span = piece_span(x1 - x0, v0, v1, pts[k], pts[k + 1], amin, amax)
        if span[0]:
            t_min = min(t_min, span[8])
            t_max = max(t_max, span[9])
    if t_min == INF:
        return INF, 0.0, 0.0
    if t_max < INF:
        return t_min, t_max, INF
    return t_min, 0.0, 0.0


@njit
def time_gap(x0: float, v0: float, x1: float, v1: float, pmin: float, pmax: float,
             vmin: float, vmax: float, amin: float, amax: float) -> tuple[float, float, float]:
    """``profile.min_time_gap`` inside the position limits: (t_min, gap_lo,
    gap_hi) s; t_min inf when no profile stays inside, gap_hi inf when the
    joint cannot take longer than gap_lo without turning back."""
    lo, hi = coast_bounds(x0, v0, x1, v1, pmin, pmax, vmin, vmax, amin, amax)
    if lo == vmin and hi == vmax:
        return min_time_gap(x0, v0, x1, v1, vmin, vmax, amin, amax)
    return _one_side(x0, v0, x1, v1, lo, hi, amin, amax)


@njit
def profile_in(T: float, x0: float, v0: float, x1: float, v1: float, lo: float, hi: float,
               vmin: float, vmax: float, amin: float, amax: float
               ) -> tuple[float, float, float, float, float, float]:
    """``profile.profile`` of duration T with the coast velocity in [lo, hi]
    (``coast_bounds``): (a1, a3, vc, t1, t2, t3)."""
    if lo == vmin and hi == vmax:
        return profile(T, x0, v0, x1, v1, vmin, vmax, amin, amax)
    return profile_on(T, x1 - x0, v0, v1, _breakpoints(v0, v1, lo, hi), amin, amax)


@njit
def segment_sets(q: np.ndarray, v: np.ndarray, pmin: np.ndarray, pmax: np.ndarray,
                 vmin: np.ndarray, vmax: np.ndarray, amin: np.ndarray, amax: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Every joint's feasible durations on every segment between the states
    q, v (W, n) (NaN = free: that joint's entries NaN): sets (3, K, n) of
    (t_min, gap_lo, gap_hi) s (``time_gap``) and the turn flags (2, K, n) (must
    keep vc > 0, must keep vc < 0); limits (n,)."""
    W, n = q.shape
    sets = np.full((3, W - 1, n), np.nan)
    flags = np.zeros((2, W - 1, n), dtype=np.bool_)
    for k in range(W - 1):
        for j in range(n):
            x0, v0, x1, v1 = q[k, j], v[k, j], q[k + 1, j], v[k + 1, j]
            if x0 != x0 or v0 != v0 or x1 != x1 or v1 != v1:
                continue
            t = time_gap(x0, v0, x1, v1, pmin[j], pmax[j], vmin[j], vmax[j], amin[j], amax[j])
            sets[0, k, j], sets[1, k, j], sets[2, k, j] = t
            flags[0, k, j], flags[1, k, j] = turns(x0, v0, x1, v1, pmin[j], pmax[j], amin[j],
                                                   amax[j])
    return sets, flags
