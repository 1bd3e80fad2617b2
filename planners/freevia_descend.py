"""The free-via search's descent, read-back and levels (compiled with numba).

One level: candidates around the current states (``freevia_grid``), their
tables (``freevia_search.tables``), a descent on the segment durations tau
from the current ones (so never worse), one chain per joint read back, the
exact synchronized durations of that chain, kept if shorter. Each level's
grid is re-centred on the result, with half-width ``widths[level % len]``.

Units: s; arrays (W, n) for states, (K,) for durations.
"""

from __future__ import annotations

import numpy as np

from planners.freevia_grid import candidates
from planners.freevia_search import (
    backward,
    forward,
    least,
    segment_times,
    step_backward,
    step_forward,
    tables,
)
from planners.jit import njit


@njit
def _exchange_up(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, tau: np.ndarray,
                 k: int, Rf: np.ndarray, Rb: np.ndarray, factors: np.ndarray,
                 buf: np.ndarray) -> None:
    """Raise tau_k by each factor and re-minimise tau_{k+1}; keep the best pair
    if it is shorter. Rf (n, m) reaches waypoint k, Rb (n, m) leaves k + 2."""
    best, best_k, best_k1 = tau[k] + tau[k + 1], tau[k], tau[k + 1]
    for f in factors:
        t = tau[k] * f
        step_forward(M, count, k, Rf, t, buf)
        nxt = least(M, gapped, count, k + 1, buf, Rb)
        if t + nxt < best:
            best, best_k, best_k1 = t + nxt, t, nxt
    tau[k], tau[k + 1] = best_k, best_k1


@njit
def _exchange_down(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, tau: np.ndarray,
                   k: int, Rf: np.ndarray, Rb: np.ndarray, factors: np.ndarray,
                   buf: np.ndarray) -> None:
    """Raise tau_{k+1} by each factor and re-minimise tau_k (as _exchange_up)."""
    best, best_k, best_k1 = tau[k] + tau[k + 1], tau[k], tau[k + 1]
    for f in factors:
        t = tau[k + 1] * f
        step_backward(M, count, k + 1, Rb, t, buf)
        prev = least(M, gapped, count, k, Rf, buf)
        if t + prev < best:
            best, best_k, best_k1 = t + prev, prev, t
    tau[k], tau[k + 1] = best_k, best_k1


@njit
def _gauss_seidel(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, tau: np.ndarray,
                  skip: int) -> None:
    """One forward pass of exact least tau_k (k != skip) given the others."""
    K = tau.shape[0]
    n, m = count.shape[1], M.shape[3]
    Rb = backward(M, count, tau)
    Rf = np.zeros((n, m), dtype=np.bool_)
    nxt = np.zeros((n, m), dtype=np.bool_)
    Rf[:, 0] = True
    for k in range(K):
        if k != skip:
            tau[k] = min(tau[k], least(M, gapped, count, k, Rf, Rb[k + 1]))
        step_forward(M, count, k, Rf, tau[k], nxt)
        Rf[:, :] = nxt


@njit
def _raise_one(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, tau: np.ndarray,
               factors: np.ndarray) -> None:
    """For each k and factor: tau_k times the factor, every other tau re-minimised
    (two passes); the best total is kept if shorter."""
    K = tau.shape[0]
    best = tau.sum()
    keep = tau.copy()
    for k in range(K):
        for f in factors:
            trial = keep.copy()
            trial[k] *= f
            _gauss_seidel(M, gapped, count, trial, k)
            _gauss_seidel(M, gapped, count, trial, -1)
            if trial.sum() < best:
                best = trial.sum()
                tau[:] = trial
        keep[:] = tau


@njit
def descend(M: np.ndarray, gapped: np.ndarray, count: np.ndarray, tau: np.ndarray,
            factors: np.ndarray, sweeps: int, raise_one: bool) -> int:
    """Improve the feasible durations tau (K,) in place: per sweep, exact
    least tau_k forward, then pair exchanges backward and forward; stops when
    a sweep gains less than 1e-12 relative. Returns the sweeps run."""
    K = tau.shape[0]
    n, m = count.shape[1], M.shape[3]
    Rf = np.zeros((n, m), dtype=np.bool_)
    nxt = np.zeros((n, m), dtype=np.bool_)
    buf = np.zeros((n, m), dtype=np.bool_)
    done = 0
    for _ in range(sweeps):
        before = tau.sum()
        Rb = backward(M, count, tau)
        Rf[:, :] = False
        Rf[:, 0] = True
        for k in range(K):  # exact least tau_k given the others
            tau[k] = min(tau[k], least(M, gapped, count, k, Rf, Rb[k + 1]))
            step_forward(M, count, k, Rf, tau[k], nxt)
            Rf[:, :] = nxt
        Rf_all = forward(M, count, tau)  # valid below k while k decreases
        Rb = backward(M, count, tau)  # kept valid above k + 1
        for k in range(K - 2, -1, -1):
            _exchange_up(M, gapped, count, tau, k, Rf_all[k], Rb[k + 2], factors, buf)
            step_backward(M, count, k + 1, Rb[k + 2], tau[k + 1], Rb[k + 1])
        Rf[:, :] = False
        Rf[:, 0] = True
        for k in range(K - 1):
            _exchange_down(M, gapped, count, tau, k, Rf, Rb[k + 2], factors, buf)
            step_forward(M, count, k, Rf, tau[k], nxt)
            Rf[:, :] = nxt
        done += 1
        if before - tau.sum() <= 1e-12 * before:
            break
    if raise_one:
        _raise_one(M, gapped, count, tau, factors)
    return done


@njit
def read_back(M: np.ndarray, count: np.ndarray, tau: np.ndarray, q: np.ndarray,
              V: np.ndarray) -> np.ndarray:
    """One chain per joint meeting tau, candidate indices (W, n): backward from
    the goal, at each via the admissible candidate (reachable from the start,
    feasible to the next pick) whose velocity is nearest the straight line
    through the neighbours' positions q (W, n); the lowest index on ties."""
    W, n = count.shape
    Rf = forward(M, count, tau)
    pick = np.zeros((W, n), dtype=np.int64)
    for k in range(W - 2, 0, -1):
        span = max(tau[k - 1] + tau[k], 1e-300)
        for j in range(n):
            target = (q[k + 1, j] - q[k - 1, j]) / span
            best = np.inf
            for a in range(count[k, j]):
                if Rf[k, j, a] and M[0, k, j, a, pick[k + 1, j]] <= tau[k] and not (
                        M[1, k, j, a, pick[k + 1, j]] < tau[k] < M[2, k, j, a, pick[k + 1, j]]):
                    score = abs(V[k, a, j] - target)
                    if score < best:
                        best, pick[k, j] = score, a
    return pick


@njit
def run_levels(q: np.ndarray, v: np.ndarray, free_q: np.ndarray, free_v: np.ndarray,
               lim: np.ndarray, levels: int, m: int, widths: np.ndarray,
               splits: np.ndarray, factors: np.ndarray, sweeps: int,
               raise_one: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, float]:
    """(q, v, seg, sweeps run, stop duration): the waypoint states (W, n) after ``levels``
    levels from the given ones (free components already at a start value),
    and their exact segment durations (K,)."""
    q, v = q.copy(), v.copy()
    seg = segment_times(q, v, lim)
    stop = seg.sum()
    total = 0
    W, n = q.shape
    for level in range(levels):
        X, V, count = candidates(q, v, seg, free_q, free_v, lim, widths[level % len(widths)],
                                 m, splits)
        M, gapped = tables(X, V, count, lim)
        tau = seg.copy()
        total += descend(M, gapped, count, tau, factors, sweeps, raise_one)
        pick = read_back(M, count, tau, q, V)
        q_new, v_new = np.empty_like(q), np.empty_like(v)
        for w in range(W):
            for j in range(n):
                q_new[w, j], v_new[w, j] = X[w, pick[w, j], j], V[w, pick[w, j], j]
        seg_new = segment_times(q_new, v_new, lim)
        if seg_new.sum() < seg.sum():
            q, v, seg = q_new, v_new, seg_new
    return q, v, seg, total, stop
