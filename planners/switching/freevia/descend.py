"""The free-via search's descent and levels (compiled with numba).

One level: candidates around the current states (``freevia.grid``), their
tables (``freevia.search.tables``), a descent on the segment durations tau
from the current ones (so never worse; sweeps of exact single-duration
minima, pair exchanges and the exact pair move ``freevia.pair``, then the
local moves of ``freevia.local``), one chain per joint read back
(``freevia.readback``), the exact synchronized durations of that chain, kept
if shorter. Each level's
grid is re-centred on the result, with half-width ``widths[level % len]``.

The graph G = (M, gapped, count, span) is as in ``freevia.search``.
Units: s; arrays (W, n) for states, (K,) for durations.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from planners.jit import njit
from planners.switching.freevia import local, pair
from planners.switching.freevia.clock import now
from planners.switching.freevia.grid import candidates, spans
from planners.switching.freevia.readback import feasible, lifted_states, read_back, shortest_start
from planners.switching.freevia.search import (
    backward,
    forward,
    least,
    segment_times,
    step_backward,
    step_forward,
    tables,
)

Graph = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]



@njit
def _least(G: Graph, k: int, ra: np.ndarray, rb: np.ndarray, tau: np.ndarray) -> float:
    return least(G[0], G[1], G[2], G[3], k, ra, rb, tau)


@njit
def _exchange(G: Graph, tau: np.ndarray, k: int, up: bool, Rf: np.ndarray, Rb: np.ndarray,
              factors: np.ndarray, buf: np.ndarray) -> None:
    """up: raise tau_k by each factor and re-minimise tau_{k+1}; else raise
    tau_{k+1} and re-minimise tau_k. Rf (n, m): reachability at waypoint k,
    Rb (n, m): of the goal from waypoint k + 2. Keeps the best pair if shorter."""
    M, _, count, span = G
    old_k, old_k1 = tau[k], tau[k + 1]
    best, best_k, best_k1 = old_k + old_k1, old_k, old_k1
    for f in factors:
        if up:
            tau[k] = old_k * f
            step_forward(M, count, span, k, Rf, tau, buf)
            tau[k + 1] = _least(G, k + 1, buf, Rb, tau)
        else:
            tau[k + 1] = old_k1 * f
            step_backward(M, count, span, k + 1, Rb, tau, buf)
            tau[k] = _least(G, k, Rf, buf, tau)
        if tau[k] + tau[k + 1] < best:
            best, best_k, best_k1 = tau[k] + tau[k + 1], tau[k], tau[k + 1]
        tau[k], tau[k + 1] = old_k, old_k1
    tau[k], tau[k + 1] = best_k, best_k1


@njit
def _gauss_seidel(G: Graph, tau: np.ndarray, skip: int) -> None:
    """One forward pass of exact least tau_k (k != skip) given the others."""
    M, _, count, span = G
    Rb = backward(M, count, span, tau)
    Rf = np.zeros((count.shape[1], M.shape[3]), dtype=np.bool_)
    nxt = np.zeros_like(Rf)
    Rf[:, 0] = True
    for k in range(tau.shape[0]):
        if k != skip:
            tau[k] = min(tau[k], _least(G, k, Rf, Rb[k + 1], tau))
        step_forward(M, count, span, k, Rf, tau, nxt)
        Rf[:, :] = nxt


@njit
def _exchanges(G: Graph, tau: np.ndarray, factors: np.ndarray) -> None:
    """Pair exchanges backward (raise tau_k, re-minimise tau_k+1) then forward
    (raise tau_k+1, re-minimise tau_k), each with the trial factors."""
    M, _, count, span = G
    K = tau.shape[0]
    Rf = np.zeros((count.shape[1], M.shape[3]), dtype=np.bool_)
    nxt, buf = np.zeros_like(Rf), np.zeros_like(Rf)
    Rf_all = forward(M, count, span, tau)  # valid below k while k decreases
    Rb = backward(M, count, span, tau)  # kept valid above k + 1
    for k in range(K - 2, -1, -1):
        _exchange(G, tau, k, True, Rf_all[k], Rb[k + 2], factors, buf)
        step_backward(M, count, span, k + 1, Rb[k + 2], tau, Rb[k + 1])
    Rf[:, 0] = True
    for k in range(K - 1):
        _exchange(G, tau, k, False, Rf, Rb[k + 2], factors, buf)
        step_forward(M, count, span, k, Rf, tau, nxt)
        Rf[:, :] = nxt


@njit
def descend(G: Graph, tau: np.ndarray, factors: np.ndarray, sweeps: int,
            raise_by: np.ndarray, lower_by: np.ndarray, deadline: float = np.inf,
            window: int = local.WINDOW, pairs: bool = False) -> int:
    """Improve the feasible durations tau (K,) in place: per sweep, exact
    least tau_k forward, then pair exchanges backward and forward with the trial
    factors (none: not made), then with ``pairs`` the exact pair move
    (``freevia.pair``) forward (stops when a sweep gains less than 1e-12
    relative); then the local moves
    (``freevia.local``: collapse, raise_one with factors raise_by on windows of
    ``window`` segments either side, lower_one with factors lower_by; either
    empty: not made), each linear in the segments.
    Past ``deadline`` (perf_counter s) it stops between passes, tau feasible.
    Returns the sweeps run."""
    done = 0
    for _ in range(sweeps):
        if now() > deadline:
            return done
        before = tau.sum()
        _gauss_seidel(G, tau, -1)
        if factors.shape[0]:
            _exchanges(G, tau, factors)
        if pairs:
            pair.pair_pass(G, tau, deadline)
        done += 1
        if before - tau.sum() <= 1e-12 * before:
            break
    local.collapse(G, tau, deadline)
    if raise_by.shape[0]:
        local.raise_one(G, tau, raise_by, deadline, window)
    if lower_by.shape[0]:
        local.lower_one(G, tau, lower_by, deadline)
    return done


class Search(NamedTuple):
    """The search's settings (``planners.switching.freevia`` documents each):
    levels, candidates per via and joint, grid half-widths per level, pair-exchange
    factors, Gauss–Seidel sweeps, RAISE factors and the first level using them,
    whether to descend from a second start on the first level, LOWER factors
    (empty: no LOWER move), the deadline (perf_counter s; inf: none), and the least
    relative gain of a cycle of len(widths) levels for the next to run, on how
    many of each cycle's last levels RAISE runs (from raise_from on), the RAISE
    move's window (segments either side of k), ``graded``: 0 = every factor of
    raise_by on every raising level; g > 0 = g consecutive factors of raise_by
    chosen by the level's width (:func:`graded_factors`), and ``pairs``: the
    sweeps make the exact pair move after the pair exchanges (if any factors)."""

    levels: int
    candidates: int
    widths: np.ndarray
    exchange: np.ndarray
    sweeps: int
    raise_by: np.ndarray
    raise_from: int
    second_start: bool
    lower_by: np.ndarray
    deadline: float = np.inf
    cycle_gain: float = 0.0
    raise_last: int = 1 << 30
    window: int = local.WINDOW
    graded: int = 0
    pairs: bool = False


#: Grid half-widths (fractions of the window) from which ``graded_factors`` steps
#: one factor up: a wide grid moves the states far, and only a large raise of tau_k
#: lets its neighbours gain; a fine grid gains with small raises (Puma 560 walks of
#: 100 waypoints: the best trial's factor falls from 1.25-1.5 at width 0.3 to
#: 1.02-1.05 at 0.01).
GRADES = (0.3, 0.1)


@njit
def graded_factors(raise_by: np.ndarray, width: float, trials: int) -> np.ndarray:
    """``trials`` consecutive factors of raise_by (ascending) centred on factor
    1 + (entries of GRADES the width reaches) (with RAISE: 1.05 below 0.1, 1.1
    from 0.1, 1.25 from 0.3), clipped to the ends; trials <= 0: all of them."""
    F = raise_by.shape[0]
    if trials <= 0 or trials >= F:
        return raise_by
    centre = 1
    for g in GRADES:
        if width >= g:
            centre += 1
    start = min(max(centre - trials // 2, 0), F - trials)
    return raise_by[start:start + trials]


@njit
def _second_start(G: Graph, seg: np.ndarray, s: Search, tau: np.ndarray) -> int:
    """Descend from every joint's own fastest chain (``shortest_start`` split like
    seg) with every move; copy the result into tau (K,) if shorter. Returns the
    sweeps run."""
    alt = shortest_start(G, seg)
    if not feasible(G, alt):
        return 0
    done = descend(G, alt, s.exchange, s.sweeps, s.raise_by, s.lower_by, s.deadline, s.window,
                   s.pairs)
    if alt.sum() < tau.sum():
        tau[:] = alt
    return done


@njit
def run_levels(q: np.ndarray, v: np.ndarray, free_q: np.ndarray, free_v: np.ndarray,
               lim: np.ndarray, acc: np.ndarray, s: Search
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, float, bool, int]:
    """(q, v, seg, sweeps run, stop duration, late, levels run): the waypoint
    states (W, n) after at most ``s.levels`` levels from the given ones (free
    components already at a start value; a cycle of len(widths) levels runs only
    if the one before gained ``s.cycle_gain``), and their exact segment durations
    (K,) (s); late: the deadline cut the search short (the states are the best
    found by then)."""
    q, v = q.copy(), v.copy()
    seg = segment_times(q, v, lim, acc)
    stop = seg.sum()
    total = 0
    cycle, start = len(s.widths), stop
    for level in range(s.levels):
        if now() > s.deadline:
            return q, v, seg, total, stop, True, level
        if level > 0 and level % cycle == 0:
            if start - seg.sum() <= s.cycle_gain * start:
                return q, v, seg, total, stop, False, level
            start = seg.sum()
        X, V, count = candidates(q, v, free_q, free_v, lim, acc,
                                 s.widths[level % len(s.widths)], s.candidates)
        span = spans(count)
        M, gapped, complete = tables(X, V, count, span, lim, acc, s.deadline)
        if not complete:
            return q, v, seg, total, stop, True, level
        G = (M, gapped, count, span)
        tau = seg.copy()
        raising = level >= s.raise_from and level % cycle >= cycle - s.raise_last
        width = s.widths[level % len(s.widths)]
        raise_by = graded_factors(s.raise_by, width, s.graded) if raising else s.raise_by[:0]
        last = level == s.levels - 1 or level % cycle == cycle - 1  # of a cycle, or all
        lower = s.lower_by if last else s.lower_by[:0]  # and the second start
        total += descend(G, tau, s.exchange, s.sweeps, raise_by, lower, s.deadline, s.window,
                         s.pairs)
        if s.second_start and level == 0:  # the joints' own fastest chains
            total += _second_start(G, seg, s, tau)
        q_new, v_new, seg_new = lifted_states(G, tau, X, V, read_back(G, tau, q, V), lim,
                                                 acc)
        if seg_new.sum() < seg.sum():
            q, v, seg = q_new, v_new, seg_new
    return q, v, seg, total, stop, now() > s.deadline, s.levels
