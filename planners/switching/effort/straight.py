"""Straight segments of an effort-limited plan retimed along their line
(``line``: piecewise-constant path acceleration, the phase plane in the path
coordinate), where that is faster than the gentle profiles and certified.

A waypoint segment qualifies when both its boundary velocities lie along its
displacement Δ with ṡ >= 0 (rest to rest, or proportional): then the motion can
stay on the straight line, every joint's acceleration Δ u constant per piece.
Its pieces replace the segment's if they are shorter and pass the certificate
(``DENSE`` samples per piece plus the bound between them, as ``timing.evaluate``
certifies; the pieces are short, so fewer samples each). Units: SI.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from planners.switching.effort import line
from planners.switching.effort.gentle import samples
from planners.switching.effort.timing import ROUNDING, Dynamics


class Straightened(NamedTuple):
    """A plan's arrays after ``straighten``: durations T (K,), pieces td (2, S) and
    states (3, S, n), waypoint times (W,), rho (K,) and which segments are straight."""

    T: np.ndarray
    td: np.ndarray
    states: np.ndarray
    times: np.ndarray
    rho: np.ndarray
    straight: np.ndarray


#: Relative tolerance on a boundary velocity's component off the line.
ALONG = 1e-9
#: Certificate samples per piece (80 pieces: 400 per segment, ends included).
DENSE = 5
#: The first try holds the effort this much lower, over the pieces (the excess
#: between the checks, measured: ~0.03 / pieces).
SLACK = 0.04
#: Tries with the effort held lower where the certificate finds it exceeded.
MARGINS = 4


def _speed(v: np.ndarray, delta: np.ndarray) -> float | None:
    """ṡ with v = Δ ṡ (>= 0), or None if v is not along Δ."""
    sigma = float(v @ delta / (delta @ delta))
    off = np.abs(v - sigma * delta).max()
    if sigma < -ALONG or off > ALONG * (1.0 + np.abs(v).max()):
        return None
    return max(sigma, 0.0)


def _bounds(delta: np.ndarray, lim: np.ndarray, acc: np.ndarray) -> tuple[float, float, float]:
    """(the largest ṡ² the velocity bounds allow, u's bounds from the accelerations)."""
    xv, ulo, uhi = np.inf, -np.inf, np.inf
    for j in np.flatnonzero(delta):
        d = delta[j]
        vb = lim[3, j] if d > 0 else lim[2, j]
        xv = min(xv, (vb / d) ** 2)
        a, b = sorted((acc[0, j] / d, acc[1, j] / d))
        ulo, uhi = max(ulo, a), min(uhi, b)
    return xv, ulo, uhi


def along(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray, lim: np.ndarray,
          acc: np.ndarray, dynamics: Dynamics, effort: np.ndarray,
          pieces: int = line.PIECES) -> tuple[np.ndarray, np.ndarray, float] | None:
    """(durations (N,) s, joint accelerations (N, n), certified max |tau| / effort)
    of the fastest motion along q0 -> q1 (states (n,); lim (4, n); acc (2, n) this
    segment's acceleration bounds), or None (not along the line, or not feasible)."""
    delta = q1 - q0
    if not np.any(delta):
        return None
    s0, s1 = _speed(v0, delta), _speed(v1, delta)
    if s0 is None or s1 is None:
        return None
    xv, ulo, uhi = _bounds(delta, lim, acc)
    grid = np.linspace(0.0, 1.0, 2 * pieces + 1)
    q = np.ascontiguousarray(q0 + grid[:, None] * delta)
    d, e = dynamics.terms(q, np.ascontiguousarray(np.broadcast_to(delta, q.shape)))
    _, g = dynamics.terms(q, np.zeros_like(q))
    m = np.ascontiguousarray(np.einsum("pij,j->pi", d, delta))
    c, g = np.ascontiguousarray(e - g), np.ascontiguousarray(g)
    held = effort * (1.0 - SLACK / pieces)  # what the certificate finds between checks
    for _ in range(MARGINS):
        x, ok = line.profile(m, c, g, held, s0 * s0, s1 * s1, xv, ulo, uhi)
        if not ok:
            return None
        dt, u = line.timing(x)
        if not np.all(np.isfinite(dt)) or dt.max() >= 1e299:
            return None
        qdd = np.ascontiguousarray(u[:, None] * delta[None, :])
        rho = _ratio(q0, v0, dt, qdd, dynamics, effort)
        if (rho <= 1.0 + ROUNDING).all():
            return dt, qdd, float(rho.max())
        # the torques between the check points exceed: hold those joints lower
        held = held / np.maximum(rho, 1.0) ** 2 * (1.0 - 1e-6)
        if np.any(np.abs(g).max(axis=0) >= held):
            return None
    return None


def _ratio(q0: np.ndarray, v0: np.ndarray, dt: np.ndarray, qdd: np.ndarray,
           dynamics: Dynamics, effort: np.ndarray) -> np.ndarray:
    """Each joint's max |tau| / effort (n,) over the pieces, with the bound between
    the ``DENSE`` samples of every piece (as ``timing.evaluate`` certifies)."""
    starts = np.concatenate([[0.0], np.cumsum(dt)[:-1]])
    q, qd = _integrate(q0, v0, dt, qdd)
    idx, xs, vs = samples(starts, dt, q, qd, qdd, DENSE)
    tau = dynamics.torques(xs, vs, np.ascontiguousarray(qdd[idx]))
    per = tau.reshape(len(dt), DENSE, -1)
    bend = np.abs(per[:, 2:] - 2.0 * per[:, 1:-1] + per[:, :-2]).max(axis=1) / 8.0
    return np.asarray(((np.abs(per).max(axis=1) + bend) / effort).max(axis=0))


def straighten(q: np.ndarray, v: np.ndarray, lim: np.ndarray, acc: np.ndarray,
               dynamics: Dynamics, effort: np.ndarray, T: np.ndarray, td: np.ndarray,
               states: np.ndarray, times: np.ndarray, rho: np.ndarray) -> Straightened:
    """A certified plan (waypoint states q, v (W, n); durations T (K,); pieces td
    (2, S), states (3, S, n); waypoint times (W,); rho (K,)) with every segment that
    ``along`` makes shorter replaced by its straight pieces; acc (2, K, n)."""
    K = T.shape[0]
    owner = np.searchsorted(times, td[0] + 0.5 * td[1], side="right") - 1
    dur, acc_pieces, starts_q, starts_v = [], [], [], []
    T_new, rho_new, straight = T.copy(), rho.copy(), np.zeros(K, dtype=bool)
    for k in range(K):
        r = along(q[k], v[k], q[k + 1], v[k + 1], lim, acc[:, k], dynamics, effort)
        if r is not None and r[0].sum() < T[k] * (1.0 - 1e-9):
            dt, qdd, worst = r
            xs, vs = _integrate(q[k], v[k], dt, qdd)
            T_new[k], rho_new[k], straight[k] = dt.sum(), worst, True
        else:
            own = owner == k
            dt, qdd, xs, vs = td[1, own], states[2, own], states[0, own], states[1, own]
        dur.append(dt)
        acc_pieces.append(qdd)
        starts_q.append(xs)
        starts_v.append(vs)
    d = np.concatenate(dur)
    new_td = np.stack((np.concatenate([[0.0], np.cumsum(d)[:-1]]), d))
    new_states = np.stack((np.concatenate(starts_q), np.concatenate(starts_v),
                           np.concatenate(acc_pieces)))
    new_times = np.concatenate([[0.0], np.cumsum(T_new)])
    return Straightened(T_new, new_td, new_states, new_times, rho_new, straight)


def _integrate(q0: np.ndarray, v0: np.ndarray, dt: np.ndarray, qdd: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray]:
    """The states (N, n) at the starts of constant-acceleration pieces (durations
    dt (N,), accelerations qdd (N, n)) from q0, v0 (n,)."""
    dv = qdd * dt[:, None]
    v = v0 + np.concatenate((np.zeros((1, v0.shape[0])), np.cumsum(dv[:-1], axis=0)))
    dq = v * dt[:, None] + 0.5 * dv * dt[:, None]
    q = q0 + np.concatenate((np.zeros((1, q0.shape[0])), np.cumsum(dq[:-1], axis=0)))
    return q, v
