"""The fastest motion along a straight joint-space segment, piecewise constant in
path acceleration (compiled with numba): the paper's phase plane in the path
coordinate.

On q(s) = q0 + s Δ, s in [0, 1], a constant path acceleration u = s̈ is a constant
joint acceleration Δ u, and ṡ² (= x) is linear in s: the (s, x) plane of the
paper's Fig. III.1 for the path. The torques are

    tau(s, x, u) = m(s) u + c(s) x + g(s),   m = D Δ,  c = E(q, Δ) - g,  g = E(q, 0)

(Paul's terms: E(q, Δ ṡ) = ṡ² (E(q, Δ) - g) + g). The segment is cut into N equal
pieces of s; on each, u is constant and every joint's torque is held within the
effort at the piece's two ends and its middle (x there follows u), as are the
velocity bounds (x <= the largest ṡ² they allow) and the acceleration bounds
(Δ u within them). Every constraint is linear in (x, u) on a piece, so the
states x at a piece's start from which some admissible u reaches a given
interval at its end form an interval: a backward pass builds these controllable
sets from the goal's x, a forward pass from the start takes the greatest u that
stays in them (reachability analysis, as TOPP-RA: Pham & Pham 2018; where the
torque limits dip inside the segment, this is what keeps the forward pass from
running into a maximum-velocity curve it cannot brake under). With constant u
per piece this is the time-optimal motion on the grid's checks.
Whatever it gives is checked like every other plan (``timing.evaluate`` with the
certificate): it replaces a segment only where it is feasible and shorter.

Used for segments whose boundary velocities are along Δ (rest to rest, say).
Units: s dimensionless, x and u per s² (of s), joint quantities SI.
"""

from __future__ import annotations

import math

import numpy as np

from planners.jit import njit

#: Pieces per straight segment.
PIECES = 80
_BIG = 1e300
#: Golden-section steps (locating a controllable x) and bisection steps (the
#: controllable interval's ends, to ~1e-16 of the velocity bound).
_GOLDEN = 40
_BISECT = 54


@njit
def _u_range(m: np.ndarray, c: np.ndarray, g: np.ndarray, p: int, x0: float, lever: float,
             effort: np.ndarray, lo: float, hi: float) -> tuple[float, float]:
    """The admissible u at check point p where x = x0 + lever u: every joint
    |m u + c x + g| <= effort, intersected with [lo, hi]."""
    for j in range(m.shape[1]):
        a = m[p, j] + c[p, j] * lever  # tau_j = a u + b
        b = c[p, j] * x0 + g[p, j]
        if a > 0.0:
            lo, hi = max(lo, (-effort[j] - b) / a), min(hi, (effort[j] - b) / a)
        elif a < 0.0:
            lo, hi = max(lo, (effort[j] - b) / a), min(hi, (-effort[j] - b) / a)
        elif abs(b) > effort[j]:
            return 1.0, -1.0
    return lo, hi


@njit
def _piece_range(m: np.ndarray, c: np.ndarray, g: np.ndarray, i: int, x: float, ds: float,
                 forward: bool, effort: np.ndarray, ulo: float, uhi: float) -> tuple[float, float]:
    """Admissible u on piece i knowing x at its start (forward) or end: the checks at
    its start, middle and end (points 2i, 2i + 1, 2i + 2)."""
    lo, hi = ulo, uhi
    for k in range(3):
        s = 0.5 * k * ds if forward else -(1.0 - 0.5 * k) * ds  # from the known end
        lo, hi = _u_range(m, c, g, 2 * i + k, x, 2.0 * s, effort, lo, hi)
    return lo, hi


@njit
def _gap(m: np.ndarray, c: np.ndarray, g: np.ndarray, i: int, x: float, ds: float,
         effort: np.ndarray, ulo: float, uhi: float, nlo: float, nhi: float) -> float:
    """lo - hi of the u admissible on piece i from x at its start that end it in
    [nlo, nhi]: <= 0 where x is controllable (convex in x, so its zero set is an
    interval)."""
    lo, hi = _piece_range(m, c, g, i, x, ds, True, effort, ulo, uhi)
    lo, hi = max(lo, (nlo - x) / (2.0 * ds)), min(hi, (nhi - x) / (2.0 * ds))
    return lo - hi


@njit
def _controllable(m: np.ndarray, c: np.ndarray, g: np.ndarray, i: int, ds: float,
                  effort: np.ndarray, xv: float, ulo: float, uhi: float, nlo: float,
                  nhi: float) -> tuple[float, float]:
    """The x in [0, xv] at piece i's start from which an admissible u reaches
    [nlo, nhi] at its end, as (low, high); low > high where there is none. Golden
    section finds the gap's minimum, bisection the interval's ends (kept on the
    feasible side)."""
    a, b = 0.0, xv
    r = 0.5 * (math.sqrt(5.0) - 1.0)
    for _ in range(_GOLDEN):
        x1, x2 = b - r * (b - a), a + r * (b - a)
        if _gap(m, c, g, i, x1, ds, effort, ulo, uhi, nlo, nhi) <= _gap(
                m, c, g, i, x2, ds, effort, ulo, uhi, nlo, nhi):
            b = x2
        else:
            a = x1
    mid = 0.5 * (a + b)
    if _gap(m, c, g, i, mid, ds, effort, ulo, uhi, nlo, nhi) > 0.0:
        return 1.0, -1.0
    ends = np.empty(2)
    for side in range(2):
        ok, bad = mid, (0.0 if side == 0 else xv)
        if _gap(m, c, g, i, bad, ds, effort, ulo, uhi, nlo, nhi) <= 0.0:
            ends[side] = bad
            continue
        for _ in range(_BISECT):
            t = 0.5 * (ok + bad)
            if _gap(m, c, g, i, t, ds, effort, ulo, uhi, nlo, nhi) <= 0.0:
                ok = t
            else:
                bad = t
        ends[side] = ok
    return ends[0], ends[1]


@njit
def profile(m: np.ndarray, c: np.ndarray, g: np.ndarray, effort: np.ndarray, x_start: float,
            x_end: float, xv: float, ulo: float, uhi: float) -> tuple[np.ndarray, bool]:
    """x at the N+1 piece ends (N = (len(m) - 1) / 2), from x_start to x_end, and
    whether every piece's u is admissible: the controllable sets backward from
    x_end, then the greatest admissible u forward from x_start (reachability
    analysis, as TOPP-RA; Pham & Pham 2018)."""
    n_pieces = (m.shape[0] - 1) // 2
    ds = 1.0 / n_pieces
    band = 1e-12 * (1.0 + x_end)
    lo, hi = np.empty(n_pieces + 1), np.empty(n_pieces + 1)
    lo[n_pieces], hi[n_pieces] = max(x_end - band, 0.0), x_end + band
    x = np.zeros(n_pieces + 1)
    for i in range(n_pieces - 1, -1, -1):
        lo[i], hi[i] = _controllable(m, c, g, i, ds, effort, xv, ulo, uhi, lo[i + 1], hi[i + 1])
        if lo[i] > hi[i]:
            return x, False
    tol = 1e-12 * (1.0 + x_start)
    if not lo[0] - tol <= x_start <= hi[0] + tol:
        return x, False
    x[0] = x_start
    for i in range(n_pieces):
        ua, ub = _piece_range(m, c, g, i, x[i], ds, True, effort, ulo, uhi)
        ub = min(ub, (hi[i + 1] - x[i]) / (2.0 * ds))
        ua = max(ua, (lo[i + 1] - x[i]) / (2.0 * ds))
        x[i + 1] = max(x[i] + 2.0 * ds * max(ub, ua), 0.0)
    x[n_pieces] = x_end if abs(x[n_pieces] - x_end) <= 2.0 * band else x[n_pieces]
    ok = abs(x[-1] - x_end) <= 2.0 * band
    for i in range(n_pieces):
        u = (x[i + 1] - x[i]) / (2.0 * ds)
        ua, ub = _piece_range(m, c, g, i, x[i], ds, True, effort, ulo, uhi)
        scale = 1e-9 * (1.0 + abs(u))
        ok = ok and ua - scale <= u <= ub + scale
    return x, ok


@njit
def timing(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(durations (N,) s, path accelerations u (N,)) of the pieces between the x (N+1)."""
    n_pieces = x.shape[0] - 1
    ds = 1.0 / n_pieces
    dt = np.empty(n_pieces)
    u = np.empty(n_pieces)
    for i in range(n_pieces):
        a, b = math.sqrt(max(x[i], 0.0)), math.sqrt(max(x[i + 1], 0.0))
        u[i] = (x[i + 1] - x[i]) / (2.0 * ds)
        dt[i] = 2.0 * ds / (a + b) if a + b > 0.0 else _BIG
    return dt, u
