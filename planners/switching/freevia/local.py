"""The free-via search's local moves, compiled (numba): each trial changes the
segment durations tau in a window of ``WINDOW`` segments either side of the
segment k it is about, re-minimises only there, and is kept only if the window
is shorter and still joins the unchanged rest: O(1) work per segment, so a
pass over all segments is linear in the waypoints.

A window [lo, hi] needs the forward reachability at waypoint lo (it depends
only on tau before lo) and the backward one at waypoint hi + 1 (only on tau
after hi): the passes go forward in k, step the first along as lo advances and
take the second from one backward pass at the start (no window has touched
tau beyond hi + 1 yet). The moves:

- :func:`raise_one`: tau_k times a factor, the rest of the window re-minimised
  (a joint that needs a longer segment lets its neighbours be shorter);
- :func:`lower_one`: the rest of the window times a factor, tau_k re-minimised
  first (a shorter segment whose joints need both sides longer);
- :func:`collapse`: tau_k to 0 where every joint's edge spans beyond segment k
  (two vias at one instant), its duration given to both neighbours.

Each pass stops early, tau feasible, when the clock passes its deadline.

The graph G = (M, gapped, count, span) is as in ``freevia.search``. Units: s.
"""

from __future__ import annotations

import numpy as np

from planners.jit import njit
from planners.switching.freevia.clock import now
from planners.switching.freevia.search import (
    backward,
    edge_duration,
    least,
    ok,
    step_backward,
    step_forward,
)

Graph = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]

#: Segments either side of k that a local move re-minimises.
WINDOW = 4


@njit
def window_pass(G: Graph, tau: np.ndarray, lo: int, hi: int, skip: int, rf_lo: np.ndarray,
                rb_end: np.ndarray) -> np.ndarray:
    """One forward pass of exact least tau_k over k = lo..hi (k != skip) given
    the others, from the reachability rf_lo (n, m) at waypoint lo to rb_end at
    waypoint hi + 1; returns the reachability at waypoint hi + 1."""
    M, gapped, count, span = G
    n, m = rf_lo.shape
    rb = np.empty((hi - lo + 2, n, m), dtype=np.bool_)
    rb[hi - lo + 1] = rb_end
    for k in range(hi, lo - 1, -1):
        step_backward(M, count, span, k, rb[k + 1 - lo], tau, rb[k - lo])
    rf, nxt = rf_lo.copy(), np.empty_like(rf_lo)
    for k in range(lo, hi + 1):
        if k != skip:
            tau[k] = min(tau[k], least(M, gapped, count, span, k, rf, rb[k + 1 - lo], tau))
        step_forward(M, count, span, k, rf, tau, nxt)
        rf[:, :] = nxt
    return rf


@njit
def reach(G: Graph, tau: np.ndarray, lo: int, hi: int, rf_lo: np.ndarray) -> np.ndarray:
    """The forward reachability at waypoint hi + 1 from rf_lo at waypoint lo."""
    M, _, count, span = G
    rf, nxt = rf_lo.copy(), np.empty_like(rf_lo)
    for k in range(lo, hi + 1):
        step_forward(M, count, span, k, rf, tau, nxt)
        rf[:, :] = nxt
    return rf


@njit
def joins(G: Graph, tau: np.ndarray, b: int, rf: np.ndarray, rb: np.ndarray) -> bool:
    """Whether every joint has a chain through waypoint b: rf (n, m) reachable
    from the start, rb (n, m) reaching the goal (at a via a joint ignores, the
    values of its edge's ends: the edge itself must hold its duration)."""
    M, _, count, span = G
    for j in range(count.shape[1]):
        s, e = span[0, b, j], span[1, b, j]
        hit = False
        if s == b:
            for a in range(count[b, j]):
                hit = hit or (rf[j, a] and rb[j, a])
        else:
            D = edge_duration(tau, s, e)
            for a in range(count[s, j]):
                for c in range(count[e, j]):
                    hit = hit or (rf[j, a] and rb[j, c] and ok(M, s, j, a, c, D))
        if not hit:
            return False
    return True


@njit
def _settle(G: Graph, tau: np.ndarray, lo: int, hi: int, skip: int, rf: np.ndarray,
            rb: np.ndarray) -> bool:
    """Re-minimise the window (skipping ``skip``, then all) and say whether it
    still joins the rest at waypoint hi + 1."""
    window_pass(G, tau, lo, hi, skip, rf, rb)
    end = window_pass(G, tau, lo, hi, -1, rf, rb)
    return joins(G, tau, hi + 1, end, rb) and bool(np.all(np.isfinite(tau[lo:hi + 1])))


@njit
def _moves(G: Graph, tau: np.ndarray, kind: int, factors: np.ndarray, width: int,
           deadline: float) -> None:
    """Every segment k in order, each trial of move ``kind`` (0 raise, 1 lower,
    2 collapse) on its window; the shortest feasible window kept if shorter
    (collapse: a tie too, the next level gains). Stops when the clock passes
    ``deadline`` (perf_counter s; tau stays feasible)."""
    M, _, count, span = G
    K = tau.shape[0]
    rb_all = backward(M, count, span, tau)
    rf = np.zeros((count.shape[1], M.shape[3]), dtype=np.bool_)
    rf[:, 0] = True
    nxt = np.empty_like(rf)
    trials = factors.shape[0] if kind != 2 else 1
    for k in range(K):
        if k % 16 == 15 and now() > deadline:
            return
        lo, hi = max(0, k - width), min(K - 1, k + width)
        if kind != 2 or (tau[k] > 0.0 and _spanned(span, k)):
            _best_trial(G, tau, kind, factors, trials, k, lo, hi, rf, rb_all[hi + 1])
        if k >= width and lo < K - 1:  # the next window starts one later
            step_forward(M, count, span, lo, rf, tau, nxt)
            rf[:, :] = nxt


@njit
def _best_trial(G: Graph, tau: np.ndarray, kind: int, factors: np.ndarray, trials: int,
                k: int, lo: int, hi: int, rf: np.ndarray, rb: np.ndarray) -> None:
    keep = tau[lo:hi + 1].copy()
    best, found = keep.sum(), keep.copy()
    for i in range(trials):
        tau[lo:hi + 1] = keep
        if kind == 0:
            tau[k] *= factors[i]
        elif kind == 1:
            tau[lo:hi + 1] *= factors[i]
            tau[k] = keep[k - lo]
            before = reach(G, tau, lo, k - 1, rf) if k > lo else rf
            after = window_rb(G, tau, k + 1, hi, rb)
            tau[k] = min(tau[k], least(G[0], G[1], G[2], G[3], k, before, after, tau))
        else:
            if k > lo:
                tau[k - 1] += keep[k - lo]
            if k < hi:
                tau[k + 1] += keep[k - lo]
            tau[k] = 0.0
            if not joins(G, tau, hi + 1, reach(G, tau, lo, hi, rf), rb):
                continue
        if _settle(G, tau, lo, hi, k, rf, rb):
            total = tau[lo:hi + 1].sum()
            if total < best or (kind == 2 and total <= best):
                best, found = total, tau[lo:hi + 1].copy()
    tau[lo:hi + 1] = found


@njit
def window_rb(G: Graph, tau: np.ndarray, lo: int, hi: int, rb_end: np.ndarray) -> np.ndarray:
    """The backward reachability at waypoint lo from rb_end at waypoint hi + 1."""
    M, _, count, span = G
    rb, out = rb_end.copy(), np.empty_like(rb_end)
    for k in range(hi, lo - 1, -1):
        step_backward(M, count, span, k, rb, tau, out)
        rb[:, :] = out
    return rb


@njit
def _spanned(span: np.ndarray, k: int) -> bool:
    """Whether every joint's edge over segment k spans another segment too."""
    for j in range(span.shape[2]):
        if span[0, k, j] == k and span[1, k + 1, j] == k + 1:
            return False
    return True


@njit
def raise_one(G: Graph, tau: np.ndarray, factors: np.ndarray, deadline: float,
              width: int = WINDOW) -> None:
    """For each k and factor: tau_k times the factor, its window (``width``
    segments either side) re-minimised."""
    _moves(G, tau, 0, factors, width, deadline)


@njit
def lower_one(G: Graph, tau: np.ndarray, factors: np.ndarray, deadline: float) -> None:
    """For each k and factor: the rest of its window times the factor, tau_k
    re-minimised first, then the window."""
    _moves(G, tau, 1, factors, WINDOW, deadline)


@njit
def collapse(G: Graph, tau: np.ndarray, deadline: float) -> None:
    """For each segment every joint's edge spans beyond: tau_k to 0, its
    duration added to both neighbours, the window re-minimised."""
    _moves(G, tau, 2, np.ones(1), WINDOW, deadline)
