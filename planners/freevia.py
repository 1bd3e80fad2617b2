"""Choosing free via velocities and free via positions to minimise the total
time of the switching planner.

Every via gets, per joint, m candidate states: the current one, rest (v = 0),
the neighbours' positions (free position), the states the joint passes when
it ignores the via (free position and velocity: its own profile from the
previous to the next waypoint over the two segments' time), then a grid
over the allowed velocity window (2-D when the position is free too). Every
segment gets tables M_k[a, b, j] of joint j's minimum time and infeasible
gap from candidate a to candidate b (closed forms, ``phase.min_time`` and
``phase.infeasible_interval``). In the epigraph form

    min sum_k tau_k   s.t. for every joint a chain of candidates such that
                           tau_k is feasible from a_{k-1} to a_k for all k

the joints decouple for fixed tau: reachability is a boolean forward /
backward pass over the chain, and the least tau_k with the others fixed is
exact: max_j min { M_k[a, b, j] : a reachable from the start, b reaching the
goal } (then pushed past the gaps). The search:

1. start from the stop-at-every-via solution (free velocities 0, free
   positions interpolated between given ones), so the result is never worse
   than stopping;
2. a Gauss–Seidel sweep over the tau_k, each exact over all candidate
   combinations, then pair exchanges both ways (raise tau_k by a few
   factors and re-minimise tau_{k+1}, and the reverse);
3. read one chain per joint back (nearest the straight-line velocity), take
   the exact synchronized durations, keep the result only if it is better,
   re-centre a finer grid (half-widths ``WIDTHS``: 1, 1/4, 1/16 of the
   window; more levels cycle back to a wide grid), repeat.

Cost per level: closed forms on (K, m, m, n) arrays (K segments, m = 11
candidates, n joints) and O(K) boolean array passes; a 6-joint 5-waypoint
search (3 levels) takes ~6-7 ms on this machine, about half of it the
closed-form tables (``phase._min_time_up``, ``phase._gap_positive`` on
(K, m, m, n) arrays) and a quarter ``_least``; edges are memoised per level.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from planners import phase
from planners.problem import Limits, Problem, velocity_window

LEVELS = 3
CANDIDATES = 11
#: Stretch factors of the 'ignore the via' candidates (free position and velocity).
PASSING = (1.0, 1.15, 1.3, 0.9, 1.5, 2.0, 0.8)
#: Grid half-widths per level, as fractions of the allowed window.
WIDTHS = (1.0, 0.25, 0.0625)
SWEEPS = 1
#: Trial factors for tau_k in the pair exchange.
EXCHANGE = np.array([1.0, 1.02, 1.05, 1.1, 1.2, 1.4])


def choose(problem: Problem, levels: int = LEVELS,
           m: int = CANDIDATES) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """Waypoint positions and velocities (W, n), free components chosen, and
    facts about the search (levels, sweeps, stop-at-every-via duration)."""
    lim = problem.limits
    q = np.stack([w.q for w in problem.waypoints])
    v = np.stack([w.qd for w in problem.waypoints])
    free_q, free_v = np.isnan(q), np.isnan(v)
    q = _initial_positions(q, v, free_q, lim)
    v = np.where(free_v, 0.0, v)
    info: dict[str, Any] = {"levels": 0, "sweeps": 0, "free_velocities": int(free_v.sum()),
                            "free_positions": int(free_q.sum())}
    if not np.any(free_v | free_q):
        return q, v, info
    seg = _segment_times(q, v, lim)
    info["stop_duration"] = float(seg.sum())
    for level in range(levels):
        width = WIDTHS[level % len(WIDTHS)]
        X, V = _candidates(q, v, seg, np.arange(1, q.shape[0] - 1), free_q, free_v, lim,
                           width, m)
        X = np.concatenate((np.broadcast_to(q[0], X[:1].shape), X,
                            np.broadcast_to(q[-1], X[:1].shape)))
        V = np.concatenate((np.broadcast_to(v[0], V[:1].shape), V,
                            np.broadcast_to(v[-1], V[:1].shape)))
        M = _tables(X, V, lim)
        if not np.any(M[2] > M[1]):
            M = M[:1]  # no candidate pair has a gap: t_min alone decides
        # (3, K, m, m, n): t_min, gap_lo, gap_hi
        edges = _Edges(M)
        tau, sweeps = _descend(edges, seg.copy())
        info["sweeps"] += sweeps
        pick = _read_back(edges, tau, q, v, V)
        q_new, v_new = X[np.arange(len(X))[:, None], pick, np.arange(q.shape[1])], \
            V[np.arange(len(V))[:, None], pick, np.arange(q.shape[1])]
        seg_new = _segment_times(q_new, v_new, lim)
        if seg_new.sum() < seg.sum():
            q, v, seg = q_new, v_new, seg_new
        info["levels"] += 1
    info["duration"] = float(seg.sum())
    return q, v, info


def _tables(X: np.ndarray, V: np.ndarray, lim: Limits) -> np.ndarray:
    """(3, K, m, m, n): t_min, gap_lo, gap_hi from candidate a to b of every
    segment; the start's and the goal's m copies are evaluated once."""
    lims = (lim.min_velocity, lim.max_velocity, lim.min_acceleration, lim.max_acceleration)

    def table(xa: np.ndarray, va: np.ndarray, xb: np.ndarray, vb: np.ndarray) -> np.ndarray:
        args = (xa[:, :, None], va[:, :, None], xb[:, None], vb[:, None], *lims)
        return np.stack((phase.min_time(*args), *phase.infeasible_interval(*args)))

    K, m, n = X.shape[0] - 1, X.shape[1], X.shape[2]
    first = table(X[:1, :1], V[:1, :1], X[1:2], V[1:2])
    last = table(X[-2:-1], V[-2:-1], X[-1:, :1], V[-1:, :1])
    parts = [np.broadcast_to(first, (3, 1, m, m, n))]
    if K > 2:
        parts.append(table(X[1:-2], V[1:-2], X[2:-1], V[2:-1]))
    if K > 1:
        parts.append(np.broadcast_to(last, (3, 1, m, m, n)))
    return np.concatenate(parts, axis=1)


def _edge(M: np.ndarray, tau: np.ndarray | float) -> np.ndarray:
    """Whether duration tau is feasible from candidate a to b for joint j:
    M (3, ..., m, m, n) = (t_min, gap_lo, gap_hi), or (1, ...) when no pair has
    a gap; tau broadcast on the left."""
    if not isinstance(tau, float):
        tau = np.asarray(tau)[..., None, None, None]
    if M.shape[0] == 1:
        return M[0] <= tau
    return (M[0] <= tau) & ~((M[1] < tau) & (tau < M[2]))


class _Edges:
    """``_edge(M[:, k], tau)`` for scalar tau, memoised on (k, tau): the
    sweeps and the read-back ask for the same edges many times."""

    def __init__(self, M: np.ndarray) -> None:
        self.M = M
        self.memo: dict[tuple[int, float], np.ndarray] = {}

    def __call__(self, k: int, tau: float) -> np.ndarray:
        key = (k, float(tau))
        out = self.memo.get(key)
        if out is None:
            out = self.memo[key] = _edge(self.M[:, k], float(tau))
        return out


def _forward(edge: _Edges, tau: np.ndarray) -> np.ndarray:
    """Rf[k] (K+1, m, n): candidates of via k reachable from the start."""
    _, K, m, _, n = edge.M.shape
    R = np.empty((K + 1, m, n), dtype=bool)
    R[0] = True
    for k in range(K):
        R[k + 1] = (R[k][:, None, :] & edge(k, tau[k])).any(axis=0)
    return R


def _backward(edge: _Edges, tau: np.ndarray) -> np.ndarray:
    """Rb[k] (K+1, m, n): candidates of via k from which the goal is reachable."""
    _, K, m, _, n = edge.M.shape
    R = np.empty((K + 1, m, n), dtype=bool)
    R[K] = True
    for k in range(K - 1, -1, -1):
        R[k] = (R[k + 1][None, :, :] & edge(k, tau[k])).any(axis=1)
    return R


def _least(Mk: np.ndarray, ra: np.ndarray, rb: np.ndarray) -> np.ndarray:
    """The least common duration of one segment given the reachable sets
    ra (..., m, n) before and rb (..., m, n) after it: the smallest tau with,
    for every joint, a pair (a, b) for which tau is feasible. Mk (3, m, m, n)."""
    ok = ra[..., :, None, :] & rb[..., None, :, :]
    tau = np.where(ok, Mk[0], np.inf).min(axis=(-3, -2)).max(axis=-1)
    if Mk.shape[0] == 1:
        return tau
    t_min, lo, hi = Mk[0], Mk[1], Mk[2]
    for _ in range(2 * Mk.shape[-1] + 2):
        t = tau[..., None, None, None]
        nxt = np.where(t_min > t, t_min, np.where((lo < t) & (t < hi), hi, t))
        new = np.where(ok, nxt, np.inf).min(axis=(-3, -2)).max(axis=-1)
        if (new <= tau).all():
            break
        tau = np.maximum(tau, new)
    return tau


def _descend(edge: _Edges, tau: np.ndarray) -> tuple[np.ndarray, int]:
    """Gauss–Seidel over tau_k and pair exchanges; tau (K,) stays feasible."""
    M = edge.M
    K = M.shape[1]
    sweeps = 0
    for _ in range(SWEEPS):
        before = float(tau.sum())
        Rb = _backward(edge, tau)
        Rf = np.ones((M.shape[2], M.shape[4]), dtype=bool)
        for k in range(K):  # forward sweep: exact least tau_k
            tau[k] = min(tau[k], float(_least(M[:, k], Rf, Rb[k + 1])))
            Rf = (Rf[:, None, :] & edge(k, tau[k])).any(axis=0)
        Rf_all = _forward(edge, tau)  # valid below k while k decreases
        Rb = _backward(edge, tau)  # kept valid above k incrementally
        for k in range(K - 2, -1, -1):  # pair exchange: raise tau_k, re-minimise tau_{k+1}
            trial = tau[k] * EXCHANGE
            Rk = (Rf_all[k][None, :, None, :] & _edge(M[:, k], trial)).any(axis=1)
            nxt = _least(M[:, k + 1], Rk, np.broadcast_to(Rb[k + 2], Rk.shape))
            best = int(np.argmin(trial + nxt))
            if trial[best] + nxt[best] < tau[k] + tau[k + 1]:
                tau[k], tau[k + 1] = trial[best], nxt[best]
            Rb[k + 1] = (Rb[k + 2][None, :, :] & edge(k + 1, tau[k + 1])).any(axis=1)
        Rf = np.ones((M.shape[2], M.shape[4]), dtype=bool)  # kept valid below k + 1
        for k in range(K - 1):  # the other way: raise tau_{k+1}, re-minimise tau_k
            trial = tau[k + 1] * EXCHANGE
            Rk = (Rb[k + 2][None, None, :, :] & _edge(M[:, k + 1], trial)).any(axis=2)
            prev = _least(M[:, k], np.broadcast_to(Rf, Rk.shape), Rk)
            best = int(np.argmin(trial + prev))
            if trial[best] + prev[best] < tau[k] + tau[k + 1]:
                tau[k], tau[k + 1] = prev[best], trial[best]
            Rf = (Rf[:, None, :] & edge(k, tau[k])).any(axis=0)
        sweeps += 1
        if before - float(tau.sum()) <= 1e-12 * before:
            break
    return tau, sweeps


def _read_back(edges: _Edges, tau: np.ndarray, q: np.ndarray, v: np.ndarray,
               V: np.ndarray) -> np.ndarray:
    """One chain per joint meeting tau: candidate indices (W, n), each via's
    candidate nearest the straight-line velocity among the admissible ones."""
    _, K, _m, _, n = edges.M.shape
    Rf = _forward(edges, tau)
    pick = np.zeros((K + 1, n), dtype=int)
    cols = np.arange(n)
    for k in range(K - 1, 0, -1):
        edge = edges(k, tau[k])[:, pick[k + 1], cols]  # (m, n): a -> chosen b
        ok = Rf[k] & edge
        line = q[k + 1] - q[k - 1]
        target = line / max(float(tau[k - 1] + tau[k]), 1e-300)
        score = np.where(ok, np.abs(V[k] - target), np.inf)
        score[0] = np.where(ok[0], score[0] - 1e-300, np.inf)  # prefer the current on ties
        pick[k] = np.argmin(score, axis=0)
    return pick


def _initial_positions(q: np.ndarray, v: np.ndarray, free_q: np.ndarray,
                       lim: Limits) -> np.ndarray:
    """Free positions: linear in the waypoint index between given ones, then
    moved into the range where the given velocity (if any) can be braked."""
    if not free_q.any():
        return q
    q = q.copy()
    idx = np.arange(q.shape[0])
    for j in np.flatnonzero(free_q.any(axis=0)):
        known = ~free_q[:, j]
        q[~known, j] = np.interp(idx[~known], idx[known], q[known, j])
    vv = np.where(np.isnan(v), 0.0, v)
    lo = lim.min_position + vv * vv / (2.0 * lim.max_acceleration)
    hi = lim.max_position + vv * vv / (2.0 * lim.min_acceleration)
    return np.where(free_q, np.clip(q, lo, np.maximum(lo, hi)), q)


def _segment_times(q: np.ndarray, v: np.ndarray, lim: Limits) -> np.ndarray:
    """Exact synchronized duration of every segment (K,) (closed forms)."""
    args = (q[:-1], v[:-1], q[1:], v[1:], lim.min_velocity, lim.max_velocity,
            lim.min_acceleration, lim.max_acceleration)
    return phase.common_duration(phase.min_time(*args), *phase.infeasible_interval(*args))


def _grid(center: np.ndarray, extra: np.ndarray, lo: np.ndarray, hi: np.ndarray,
          width: float, count: int) -> np.ndarray:
    """count values (..., count): center, the extra values (..., e) clipped
    into [lo, hi], then a grid over [lo, hi] narrowed to +-width*(hi - lo)
    around center."""
    half = width * (hi - lo)
    a = np.maximum(lo, center - half)
    b = np.minimum(hi, center + half)
    e = min(extra.shape[-1], count - 1)
    t = np.linspace(0.0, 1.0, count - 1 - e)
    return np.concatenate((center[..., None], np.clip(extra[..., :e], lo[..., None],
                                                      hi[..., None]),
                           a[..., None] + (b - a)[..., None] * t), axis=-1)


def _passing(q: np.ndarray, v: np.ndarray, seg: np.ndarray, vias: np.ndarray, lim: Limits,
             stretch: float) -> tuple[np.ndarray, np.ndarray]:
    """The state (P, n) each joint would pass at the via's time if it ignored
    the via: its profile from the previous to the next waypoint over the two
    segments' time (times ``stretch``, at least its own minimum)."""
    args = (q[vias - 1], v[vias - 1], q[vias + 1], v[vias + 1], lim.min_velocity,
            lim.max_velocity, lim.min_acceleration, lim.max_acceleration)
    span = (seg[vias - 1] + seg[vias])[:, None] * stretch
    t_min = phase.min_time(*args)
    T = phase.common_duration(np.maximum(t_min, span)[..., None],
                              *(g[..., None] for g in phase.infeasible_interval(*args)))
    frac = np.where(span > 0, seg[vias - 1][:, None] * stretch / np.where(span > 0, span, 1), 0)
    return phase.state_at(q[vias - 1], v[vias - 1], phase.profile(T, *args), frac * T)


def _candidates(q: np.ndarray, v: np.ndarray, seg: np.ndarray, vias: np.ndarray,
                free_q: np.ndarray, free_v: np.ndarray, lim: Limits, width: float,
                m: int) -> tuple[np.ndarray, np.ndarray]:
    """Candidate positions and velocities (P, m, n) for the vias: the current
    state, rest (v = 0), the neighbours' positions (a free position), the
    states the joint passes when it ignores the via (free position and
    velocity), then grids."""
    qk, vk, fq, fv = q[vias], v[vias], free_q[vias], free_v[vias]
    side = max(1, int(np.sqrt(m - 2)))
    pad = m - side * side  # pad the 2-D grid with copies of the current state
    lo_x = np.broadcast_to(lim.min_position, qk.shape)
    hi_x = np.broadcast_to(lim.max_position, qk.shape)
    lo_v = np.broadcast_to(lim.min_velocity, qk.shape)
    hi_v = np.broadcast_to(lim.max_velocity, qk.shape)
    x_extra = np.stack((q[vias - 1], q[vias + 1]), axis=-1)
    v_extra = np.zeros((*vk.shape, 1))

    passing = [_passing(q, v, seg, vias, lim, s) for s in PASSING[:pad]] if fq.any() else []
    pad_x = np.stack([qk] + [x for x, _ in passing] + [qk] * (pad - len(passing)), axis=-1)
    pad_v = np.stack([vk] + [w for _, w in passing] + [vk] * (pad - len(passing)), axis=-1)

    def square(grid: np.ndarray, extra: np.ndarray) -> np.ndarray:
        return np.concatenate((extra[..., 1:], grid), axis=-1)

    xg = _grid(qk, x_extra, lo_x, hi_x, width, m)
    x_both = square(np.repeat(_grid(qk, x_extra, lo_x, hi_x, width, side), side, -1),
                    pad_x)
    both = fq & fv
    X = np.where(both[..., None], x_both, np.where(fq[..., None], xg, qk[..., None]))
    X = np.moveaxis(X, -1, -2)  # (P, m, n)
    vlo, vhi = velocity_window(X, lim)
    vg = _grid(vk, v_extra, lo_v, hi_v, width, m)
    v_both = square(np.tile(_grid(vk, v_extra, lo_v, hi_v, width, side), side), pad_v)
    V = np.where(both[..., None], v_both, np.where(fv[..., None], vg, vk[..., None]))
    V = np.moveaxis(V, -1, -2)
    V = np.where(fv[:, None, :], np.clip(V, vlo, np.maximum(vlo, vhi)), V)
    # a free position under a given velocity stays where that velocity can brake
    xlo = lim.min_position + V * V / (2.0 * lim.max_acceleration)
    xhi = lim.max_position + V * V / (2.0 * lim.min_acceleration)
    X = np.where(fq[:, None, :] & ~fv[:, None, :], np.clip(X, xlo, np.maximum(xlo, xhi)), X)
    return X, V
