"""One joint in the phase plane: minimum time, profiles of a given duration,
infeasible durations. Pure functions on floats or arrays (broadcast across
joints and candidates).

A profile from (x0, v0) to (x1, v1) is *accelerate – coast – accelerate*:
full acceleration ``a1`` from v0 to the coast velocity ``vc`` (t1 s), coast
at ``vc`` (t2 s), full acceleration ``a3`` from vc to v1 (t3 s), with
``a1 = amax if vc >= v0 else amin`` and ``a3 = amin if vc >= v1 else amax``.
In the (x, v²) plane every phase is a straight line; the switching points are
where they meet. The profile is a function of ``vc`` alone:

    R(vc) = D - d1 - d3 = c - alpha vc²      (distance left for the coast)
    t2    = R(vc) / vc >= 0,     T(vc) = t1 + t2 + t3
    dT/dvc = -R / vc²

so on each sign of vc the duration is monotone in |vc|, and R is unimodal on
each side of 0: the feasible durations are at most two intervals, one of
them unbounded (the motion through vc -> 0), hence at most one gap. The
minimum time is bang-bang (t2 = 0, the lines' intersection) or coasts at a
velocity bound. Every duration T outside the gap has exactly one profile per
side; :func:`profile_from` takes, among them, the one whose coast velocity
is nearest the straight-line velocity D/T (the longest coast, the shortest
ramps: the motion closest to uniform motion along the line).

Position bounds are not needed here: every such profile reaches its position
extremes at the braking points of its end states (where v crosses 0 during a
ramp), which ``problem.build`` validates.

The closed forms of the minimum time, the gap and the common duration of
several joints are in ``phase_bounds`` (re-exported here); the same
operations on floats, compiled, are ``planners.switching.profile``. These numpy
functions are the vectorised reference (and what ``freevia`` uses on its
candidate tables).

Units: x in rad or m, v in /s, a in /s², times in s. ``vmin < 0 < vmax`` and
``amin < 0 < amax`` are assumed (validated by ``problem``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planners.switching.profile import DURATION_TOL, ROUND_TOL
from tests.reference.phase_bounds import (  # re-exported: phase is the public module
    EPS,
    ArrayLike,
    common_duration,
    infeasible_interval,
    min_time,
)

__all__ = ["DURATION_TOL", "EPS", "ROUND_TOL", "Pieces", "Profile", "common_duration",
           "end_state", "feasible_durations", "infeasible_interval", "min_time", "pieces",
           "profile", "profile_from", "state_at"]


@dataclass(frozen=True, eq=False)
class Pieces:
    """The four vc-pieces of the profile family, arrays (..., 4). Piece k has
    fixed ``a1``, ``a3``; ``sigma`` is the sign of vc on it; ``u_a <= u_b``
    bound |vc| on its feasible part; ``t_lo <= t_hi`` are the durations it
    reaches (``t_hi`` = inf when it reaches vc -> 0); ``ok`` marks non-empty
    pieces. ``v0, v1, D`` (..., 1) are the boundary data."""

    a1: np.ndarray
    a3: np.ndarray
    alpha: np.ndarray
    c: np.ndarray
    sigma: np.ndarray
    u_a: np.ndarray
    u_b: np.ndarray
    t_lo: np.ndarray
    t_hi: np.ndarray
    ok: np.ndarray
    v0: np.ndarray
    v1: np.ndarray
    D: np.ndarray


@dataclass(frozen=True, eq=False)
class Profile:
    """An accelerate–coast–accelerate profile, arrays (...)."""

    a1: np.ndarray
    a3: np.ndarray
    vc: np.ndarray
    t1: np.ndarray
    t2: np.ndarray
    t3: np.ndarray

    @property
    def duration(self) -> np.ndarray:
        return self.t1 + self.t2 + self.t3


def _duration_at(vc: np.ndarray, v0: np.ndarray, v1: np.ndarray, a1: np.ndarray,
                 a3: np.ndarray, alpha: np.ndarray, c: np.ndarray) -> np.ndarray:
    """T(vc) = t1 + t3 + R/vc; at vc = 0: t1 + t3 if R(0) = 0 (wait at rest), else inf."""
    scale = np.abs(c) + np.abs(v0 * v0 / a1) + np.abs(v1 * v1 / a3)
    at_rest = np.where(np.abs(c) <= 8.0 * np.finfo(float).eps * scale, 0.0, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        t2 = np.where(vc == 0.0, at_rest, (c - alpha * vc * vc) / vc)
    t2 = np.maximum(t2, 0.0)
    return np.maximum((vc - v0) / a1, 0.0) + np.maximum((v1 - vc) / a3, 0.0) + t2


def pieces(x0: ArrayLike, v0: ArrayLike, x1: ArrayLike, v1: ArrayLike, vmin: ArrayLike,
           vmax: ArrayLike, amin: ArrayLike, amax: ArrayLike) -> Pieces:
    """The profile family split at vc in {v0, v1, 0}; arrays (..., 4)."""
    x0, v0, x1, v1, vmin, vmax, amin, amax = (
        np.asarray(a, dtype=float)[..., None] for a in (x0, v0, x1, v1, vmin, vmax, amin, amax))
    D = x1 - x0
    shape = np.broadcast_shapes(D.shape, v0.shape, v1.shape, vmin.shape, vmax.shape)
    low, high = np.minimum(v0, v1), np.maximum(v0, v1)
    pts = np.empty((*shape[:-1], 5))  # vmin <= sorted(v0, v1, 0) <= vmax
    pts[..., 0:1], pts[..., 4:5] = vmin, vmax
    pts[..., 1:2], pts[..., 3:4] = np.minimum(low, 0.0), np.maximum(high, 0.0)
    pts[..., 2:3] = np.clip(0.0, low, high)
    lo, hi = pts[..., :-1], pts[..., 1:]
    mid = 0.5 * (lo + hi)
    a1 = np.where(mid >= v0, amax, amin)
    a3 = np.where(mid >= v1, amin, amax)
    alpha = 0.5 / a1 - 0.5 / a3
    c = D + 0.5 * v0 * v0 / a1 - 0.5 * v1 * v1 / a3
    sigma = np.where(mid >= 0.0, 1.0, -1.0)
    ulo = np.minimum(np.abs(lo), np.abs(hi))
    uhi = np.maximum(np.abs(lo), np.abs(hi))
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(alpha != 0.0, c / alpha, 0.0)
    root = np.sqrt(np.maximum(w, 0.0))
    sa = sigma * alpha
    # sigma*alpha > 0: feasible for u <= sqrt(w); < 0: for u >= sqrt(w); 0: all or none.
    # rounding slack: a distance of 1e-13 of the move's scale counts as zero
    tol_d = ROUND_TOL * (np.abs(D) + np.abs(v0 * v0 / a1) + np.abs(v1 * v1 / a3))
    with np.errstate(divide="ignore", invalid="ignore"):
        tol_w = np.where(alpha != 0.0, tol_d / np.abs(alpha), 0.0)
    u_a = np.where(sa < 0.0, np.minimum(np.maximum(ulo, root), uhi), ulo)
    u_b = np.where(sa > 0.0, np.maximum(np.minimum(uhi, root), ulo), uhi)
    ok = np.where(sa > 0.0, w >= ulo * ulo - tol_w,
                  np.where(sa < 0.0, w <= uhi * uhi + tol_w, sigma * c >= -tol_d))
    ok &= (hi > lo) & (u_a <= u_b)
    t_lo = _duration_at(sigma * u_b, v0, v1, a1, a3, alpha, c)
    t_hi = np.where(u_a == 0.0, np.inf, _duration_at(sigma * u_a, v0, v1, a1, a3, alpha, c))
    t_lo = np.where(ok, t_lo, np.inf)
    t_hi = np.where(ok, t_hi, -np.inf)
    return Pieces(a1, a3, alpha, c, sigma, u_a, u_b, t_lo, t_hi, ok, v0, v1, D)


def feasible_durations(p: Pieces) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t_min, gap_lo, gap_hi), arrays (...): every T >= t_min has a profile
    except T in the open gap (gap_lo, gap_hi); no gap: gap_lo = gap_hi = t_min."""
    pos = p.sigma > 0
    lo_p = np.min(np.where(pos, p.t_lo, np.inf), axis=-1)
    hi_p = np.max(np.where(pos, p.t_hi, -np.inf), axis=-1)
    lo_n = np.min(np.where(~pos, p.t_lo, np.inf), axis=-1)
    hi_n = np.max(np.where(~pos, p.t_hi, -np.inf), axis=-1)
    t_min = np.minimum(lo_p, lo_n)
    # the bounded side ends at b_hi, the other side starts at u_lo
    first_hi = np.where(lo_p <= lo_n, hi_p, hi_n)
    second_lo = np.where(lo_p <= lo_n, lo_n, lo_p)
    tol = DURATION_TOL * (1.0 + np.abs(second_lo))
    has_gap = np.isfinite(second_lo) & (second_lo > first_hi + tol)
    gap_lo = np.where(has_gap, first_hi, t_min)
    gap_hi = np.where(has_gap, second_lo, t_min)
    return t_min, gap_lo, gap_hi


def profile(T: ArrayLike, x0: ArrayLike, v0: ArrayLike, x1: ArrayLike, v1: ArrayLike,
            vmin: ArrayLike, vmax: ArrayLike, amin: ArrayLike, amax: ArrayLike) -> Profile:
    """The profile of duration exactly T (see :func:`profile_from`)."""
    return profile_from(pieces(x0, v0, x1, v1, vmin, vmax, amin, amax), T)


def profile_from(p: Pieces, T: ArrayLike) -> Profile:
    """Profile of duration T on the family ``p`` (arrays (...)). T must be
    feasible (>= t_min, outside the gap, within DURATION_TOL); among the
    candidate profiles the coast velocity nearest D/T is taken."""
    T = np.asarray(T, dtype=float)[..., None]
    tol = DURATION_TOL * (1.0 + T)
    strict = p.ok & (p.t_lo <= T) & (p.t_hi >= T)
    inside = p.ok & (p.t_lo - tol <= T) & (p.t_hi + tol >= T)
    inside = np.where(np.any(strict, axis=-1, keepdims=True), strict, inside)
    # vc T = D + (vc - v0)²/(2 a1) - (v1 - vc)²/(2 a3):  alpha vc² + (beta - T) vc + c = 0
    beta = p.v1 / p.a3 - p.v0 / p.a1
    b = beta - T
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        disc = np.sqrt(np.maximum(b * b - 4.0 * p.alpha * p.c, 0.0))
        q = -0.5 * (b + np.where(b >= 0.0, disc, -disc))
        r1 = np.where(p.alpha != 0.0, q / p.alpha, np.nan)
        r2 = np.where(q != 0.0, p.c / q, 0.0)
        lin = np.where(b != 0.0, -p.c / b, 0.0)
    lo_v = np.where(p.sigma > 0, p.u_a, -p.u_b)
    hi_v = np.where(p.sigma > 0, p.u_b, -p.u_a)
    r1 = np.where(np.isfinite(r1), r1, lin)
    # pick the root that lies in the piece's feasible range (nearest if rounding)
    d1 = np.abs(r1 - np.clip(r1, lo_v, hi_v))
    d2 = np.abs(r2 - np.clip(r2, lo_v, hi_v))
    d1 = np.where(np.isfinite(d1), d1, np.inf)
    root = np.where(p.alpha == 0.0, lin, np.where(d1 <= d2, r1, r2))
    vc = np.clip(np.where(np.isfinite(root), root, 0.0), lo_v, hi_v)
    target = np.where(T > 0, p.D / np.where(T > 0, T, 1.0), 0.0)
    # the distance this piece's profile misses by (clipping to its range)
    resid = np.abs(p.alpha * vc * vc + b * vc + p.c)
    exact = inside & (resid <= ROUND_TOL * (np.abs(p.D) + np.abs(p.v0 * p.v0 / p.a1)
                                            + np.abs(p.v1 * p.v1 / p.a3) + np.abs(vc * T)))
    some = np.any(exact, axis=-1, keepdims=True)
    score = np.where(some, np.where(exact, np.abs(vc - target), np.inf),
                     np.where(inside, resid, np.inf))
    hot = np.arange(score.shape[-1]) == np.argmin(score, axis=-1)[..., None]  # one-hot
    vc_k = np.sum(np.where(hot, vc, 0.0), axis=-1)
    a1 = np.sum(np.where(hot, p.a1, 0.0), axis=-1)
    a3 = np.sum(np.where(hot, p.a3, 0.0), axis=-1)
    v0, v1, Tk = p.v0[..., 0], p.v1[..., 0], T[..., 0]
    t1 = np.maximum((vc_k - v0) / a1, 0.0)
    t3 = np.maximum((v1 - vc_k) / a3, 0.0)
    t2 = np.maximum(Tk - t1 - t3, 0.0)
    return Profile(a1, a3, vc_k, t1, t2, t3)


def state_at(x0: ArrayLike, v0: ArrayLike, prof: Profile,
             tau: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Integrate a profile exactly up to local time tau (clipped to it): (x, v)."""
    x0, v0, tau = (np.asarray(a, dtype=float) for a in (x0, v0, tau))
    s1 = np.minimum(tau, prof.t1)
    s2 = np.clip(tau - prof.t1, 0.0, prof.t2)
    s3 = np.clip(tau - prof.t1 - prof.t2, 0.0, prof.t3)
    x = (x0 + v0 * s1 + 0.5 * prof.a1 * s1 * s1 + prof.vc * (s2 + s3)
         + 0.5 * prof.a3 * s3 * s3)
    v = np.where(tau <= prof.t1, v0 + prof.a1 * s1, prof.vc + prof.a3 * s3)
    return x, v


def end_state(x0: ArrayLike, v0: ArrayLike, prof: Profile) -> tuple[np.ndarray, np.ndarray]:
    """Integrate a profile exactly: the (x, v) it reaches."""
    x0 = np.asarray(x0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    x = (x0 + v0 * prof.t1 + 0.5 * prof.a1 * prof.t1 ** 2 + prof.vc * prof.t2
         + prof.vc * prof.t3 + 0.5 * prof.a3 * prof.t3 ** 2)
    v = prof.vc + prof.a3 * prof.t3
    return x, v
