"""One joint in the phase plane, compiled (numba, ``planners.jit``): the
minimum time, the infeasible gap of durations and the profile of a given
duration, on floats.

A profile from (x0, v0) to (x1, v1) is *accelerate – coast – accelerate*:
full acceleration ``a1`` from v0 to the coast velocity ``vc`` (t1 s), coast
at ``vc`` (t2 s), full acceleration ``a3`` from vc to v1 (t3 s), with
``a1 = amax if vc >= v0 else amin`` and ``a3 = amin if vc >= v1 else amax``.
In the (x, v²) plane every phase is a straight line; the switching points are
where they meet. The profile is a function of ``vc`` alone (R(vc) = D - d1 -
d3 = c - alpha vc² is the distance left for the coast, t2 = R / vc, dT/dvc =
-R / vc²), so the feasible durations are at most two intervals: at most one
open gap. The minimum time is bang-bang (the lines' intersection) or coasts at
a velocity bound. Of the profiles of a duration T outside the gap,
:func:`profile` takes the one whose coast velocity is nearest D/T.

:func:`profile` and :func:`min_time_gap` are the kernels ``synchronize`` and
the free-via search call from compiled code. The vectorised numpy statement
of the same closed forms, in the same operation order, is the test oracle
``tests/reference/phase.py`` (IEEE double arithmetic, no fastmath: the
results agree bit for bit up to the sign of a zero; tests/test_phase.py).

Units: x in rad or m, v in /s, a in /s², T in s; ``vmin < 0 < vmax`` and
``amin < 0 < amax`` (validated by ``planners.problem``).
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit

INF = math.inf
EPS = float(np.finfo(float).eps)
EPS8 = 8.0 * EPS
#: Relative tolerance used to accept a duration at an interval end.
DURATION_TOL = 1e-9
#: Relative slack on distances when deciding whether a piece is feasible.
ROUND_TOL = 1e-13
#: Absolute slack (s) on a gap's lower end, beyond its own rounding: another
#: joint's minimum time, rounded up by ~eps x its v/a, must not land in the gap
#: of a joint whose feasible durations below the gap shrink to one (a
#: full-acceleration ramp); a profile that much too long ends ~v x 1e-13 off.
GAP_SLACK = 1e-13


@njit
def _duration_at(vc: float, v0: float, v1: float, a1: float, a3: float, alpha: float,
                 c: float) -> float:
    scale = abs(c) + abs(v0 * v0 / a1) + abs(v1 * v1 / a3)
    at_rest = 0.0 if abs(c) <= EPS8 * scale else INF  # vc = 0: wait at rest if R(0) = 0
    t2 = at_rest if vc == 0.0 else (c - alpha * vc * vc) / vc
    t2 = 0.0 if t2 < 0.0 else t2  # = max(t2, 0.0), without the call
    r1, r3 = (vc - v0) / a1, (v1 - vc) / a3
    return (0.0 if r1 < 0.0 else r1) + (0.0 if r3 < 0.0 else r3) + t2


# columns of the per-piece table in profile
_STRICT, _INSIDE, _A1, _A3, _ALPHA, _C, _SIGMA, _UA, _UB, _BETA = range(10)
_EXACT, _RESID, _OFF, _VC = range(10, 14)


@njit
def piece_span(D: float, v0: float, v1: float, lo: float, hi: float, amin: float,
               amax: float) -> tuple[bool, float, float, float, float, float, float, float,
                                     float, float]:
    """(ok, a1, a3, alpha, c, sigma, u_a, u_b, t_lo, t_hi) of the piece vc in
    [lo, hi] of phase.pieces: whether some coast velocity there has a profile,
    its ramps' accelerations, R(vc) = c - alpha vc², the feasible |vc| range
    [u_a, u_b] (sign sigma) and the durations (s) it spans (T is monotone on it)."""
    mid = 0.5 * (lo + hi)
    a1 = amax if mid >= v0 else amin
    a3 = amin if mid >= v1 else amax
    alpha = 0.5 / a1 - 0.5 / a3
    c = D + 0.5 * v0 * v0 / a1 - 0.5 * v1 * v1 / a3
    sigma = 1.0 if mid >= 0.0 else -1.0
    ulo = min(abs(lo), abs(hi))
    uhi = max(abs(lo), abs(hi))
    w = c / alpha if alpha != 0.0 else 0.0
    root = math.sqrt(max(w, 0.0))
    sa = sigma * alpha
    tol_d = ROUND_TOL * (abs(D) + abs(v0 * v0 / a1) + abs(v1 * v1 / a3))
    tol_w = tol_d / abs(alpha) if alpha != 0.0 else 0.0
    u_a = min(max(ulo, root), uhi) if sa < 0.0 else ulo
    u_b = max(min(uhi, root), ulo) if sa > 0.0 else uhi
    if sa > 0.0:
        ok = w >= ulo * ulo - tol_w
    elif sa < 0.0:
        ok = w <= uhi * uhi + tol_w
    else:
        ok = sigma * c >= -tol_d
    ok = ok and hi > lo and u_a <= u_b
    if ok:
        t_lo = _duration_at(sigma * u_b, v0, v1, a1, a3, alpha, c)
        t_hi = INF if u_a == 0.0 else _duration_at(sigma * u_a, v0, v1, a1, a3, alpha, c)
    else:
        t_lo, t_hi = INF, -INF
    return ok, a1, a3, alpha, c, sigma, u_a, u_b, t_lo, t_hi


@njit
def _piece(k: int, buf: np.ndarray, T: float, D: float, v0: float, v1: float, lo: float,
           hi: float, amin: float, amax: float) -> bool:
    """Row k of ``buf``: piece k (vc in [lo, hi]) of phase.pieces and whether
    it holds T strictly (phase.profile_from's ``strict``)."""
    tol = DURATION_TOL * (1.0 + T)
    ok, a1, a3, alpha, c, sigma, u_a, u_b, t_lo, t_hi = piece_span(D, v0, v1, lo, hi, amin,
                                                                    amax)
    strict = ok and t_lo <= T and t_hi >= T
    inside = ok and t_lo - tol <= T and t_hi + tol >= T
    row = buf[k]
    row[_STRICT] = 1.0 if strict else 0.0
    row[_INSIDE] = 1.0 if inside else 0.0
    row[_A1], row[_A3], row[_ALPHA], row[_C] = a1, a3, alpha, c
    row[_SIGMA], row[_UA], row[_UB] = sigma, u_a, u_b
    row[_BETA] = v1 / a3 - v0 / a1 - T
    return strict


@njit
def _score(row: np.ndarray, T: float, D: float, v0: float, v1: float, target: float,
           any_strict: bool) -> bool:
    """phase.profile_from's root, residual and score of one piece (row of
    ``buf``, filled in); returns whether the root is exact."""
    inside = row[_STRICT] != 0.0 if any_strict else row[_INSIDE] != 0.0
    a1, a3, alpha, c = row[_A1], row[_A3], row[_ALPHA], row[_C]
    sigma, u_a, u_b, b = row[_SIGMA], row[_UA], row[_UB], row[_BETA]
    disc = math.sqrt(max(b * b - 4.0 * alpha * c, 0.0))
    q = -0.5 * (b + (disc if b >= 0.0 else -disc))
    r1 = q / alpha if alpha != 0.0 else math.nan
    r2 = c / q if q != 0.0 else 0.0
    lin = -c / b if b != 0.0 else 0.0
    lo_v, hi_v = (u_a, u_b) if sigma > 0 else (-u_b, -u_a)
    if not math.isfinite(r1):
        r1 = lin
    d1 = abs(r1 - min(max(r1, lo_v), hi_v))
    d2 = abs(r2 - min(max(r2, lo_v), hi_v))
    if not math.isfinite(d1):
        d1 = INF
    root = lin if alpha == 0.0 else (r1 if d1 <= d2 else r2)
    vc = min(max(root if math.isfinite(root) else 0.0, lo_v), hi_v)
    resid = abs(alpha * vc * vc + b * vc + c)
    exact = inside and resid <= ROUND_TOL * (abs(D) + abs(v0 * v0 / a1)
                                             + abs(v1 * v1 / a3) + abs(vc * T))
    row[_INSIDE] = 1.0 if inside else 0.0
    row[_EXACT] = 1.0 if exact else 0.0
    row[_RESID], row[_OFF], row[_VC] = resid, abs(vc - target), vc
    return exact


@njit
def profile(T: float, x0: float, v0: float, x1: float, v1: float, vmin: float, vmax: float,
            amin: float, amax: float) -> tuple[float, float, float, float, float, float]:
    """(a1, a3, vc, t1, t2, t3) of the profile of duration T (phase.profile)."""
    low, high = min(v0, v1), max(v0, v1)
    pts = (vmin, min(low, 0.0), min(max(0.0, low), high), max(high, 0.0), vmax)
    return profile_on(T, x1 - x0, v0, v1, pts, amin, amax)


@njit
def profile_on(T: float, D: float, v0: float, v1: float,
               pts: tuple[float, float, float, float, float], amin: float, amax: float
               ) -> tuple[float, float, float, float, float, float]:
    """:func:`profile` with the pieces' coast-velocity breakpoints ``pts`` given
    (``box`` narrows them where a position limit forbids turning back)."""
    buf = np.empty((4, 14))
    any_strict = False
    for k in range(4):
        strict = _piece(k, buf, T, D, v0, v1, pts[k], pts[k + 1], amin, amax)
        any_strict = any_strict or strict
    target = D / T if T > 0 else 0.0
    some = False
    for k in range(4):
        exact = _score(buf[k], T, D, v0, v1, target, any_strict)
        some = some or exact
    best, best_score = 0, INF
    for k in range(4):
        row = buf[k]
        if some:
            score = row[_OFF] if row[_EXACT] != 0.0 else INF
        else:
            score = row[_RESID] if row[_INSIDE] != 0.0 else INF
        if score < best_score:  # first minimum, as argmin
            best, best_score = k, score
    vc, a1, a3 = buf[best, _VC], buf[best, _A1], buf[best, _A3]
    t1 = max((vc - v0) / a1, 0.0)
    t3 = max((v1 - vc) / a3, 0.0)
    t2 = max(T - t1 - t3, 0.0)
    return a1, a3, vc, t1, t2, t3


@njit
def _nanmin(a: float, b: float) -> float:
    """np.minimum for floats (NaN propagates)."""
    return math.nan if a != a or b != b else (b if b < a else a)


@njit
def _nanmax(a: float, b: float) -> float:
    """np.maximum for floats (NaN propagates)."""
    return math.nan if a != a or b != b else (b if b > a else a)


@njit
def _min_time_up(x0: float, v0: float, x1: float, v1: float, vmax: float, amin: float,
                 amax: float) -> float:
    """phase._min_time_up for floats."""
    D = x1 - x0
    b = -amin
    s = (2.0 * amax * b * D + b * v0 * v0 + amax * v1 * v1) / (amax + b)
    top = _nanmax(v0, v1)
    tol = 64 * EPS * (top * top + abs(s) + (b * v0 * v0 + amax * v1 * v1) / (amax + b))
    root = math.sqrt(_nanmax(s, 0.0))
    if abs(s - top * top) <= tol:  # a one-phase profile up to rounding
        vp = top
    else:
        vp = -root if (top < 0.0 and s <= top * top) else _nanmax(root, top)
    valid = s >= -tol and (top < 0.0 or s >= top * top - tol)
    if vp > vmax:
        t = ((vmax - v0) / amax + (vmax - v1) / b
             + (D - (vmax * vmax - v0 * v0) / (2.0 * amax)
                - (vmax * vmax - v1 * v1) / (2.0 * b)) / vmax)
    else:
        t = (vp - v0) / amax + (vp - v1) / b
    return _nanmax(t, 0.0) if valid else INF


@njit
def _gap_positive(x0: float, v0: float, x1: float, v1: float, vmin: float, amin: float,
                  amax: float) -> tuple[float, float]:
    """phase._gap_positive for floats (vmin < 0, as validated limits are)."""
    if not (v0 > 0 and v1 > 0):
        return 0.0, 0.0
    b = -amin
    k = 0.5 / b + 0.5 / amax
    c = (x1 - x0) - 0.5 * v0 * v0 / b - 0.5 * v1 * v1 / amax
    top = _nanmin(v0, v1)
    u = math.sqrt(_nanmax(-c / k, 0.0))
    near = u <= top * (1.0 + 1e-9) + 1e-12
    u = _nanmin(u, top)
    lo = (v0 - u) / b + (v1 - u) / amax + (64 * EPS * (v0 / b + v1 / amax) + GAP_SLACK)
    if u <= -vmin:
        w = _nanmax(u, 0.0)
        hi = (v0 + w) / b + (v1 + w) / amax
    else:
        hi = (v0 - vmin) / b + (v1 - vmin) / amax + (c + k * vmin * vmin) / vmin
    return (lo, hi) if (c < 0 and near and hi > lo) else (0.0, 0.0)


@njit
def min_time_gap(x0: float, v0: float, x1: float, v1: float, vmin: float, vmax: float,
                  amin: float, amax: float) -> tuple[float, float, float]:
    """(phase.min_time, *phase.infeasible_interval) for floats."""
    t = _nanmin(_min_time_up(x0, v0, x1, v1, vmax, amin, amax),
                _min_time_up(-x0, -v0, -x1, -v1, -vmin, -amax, -amin))
    up = _gap_positive(x0, v0, x1, v1, vmin, amin, amax)
    down = _gap_positive(-x0, -v0, -x1, -v1, -vmax, -amax, -amin)
    return t, _nanmax(up[0], down[0]), _nanmax(up[1], down[1])
