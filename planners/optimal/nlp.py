"""The free-time NLP of the IPOPT baseline: decision-vector layout, constraints,
bounds, and the built IPOPT solver (CasADi).

Each of the M waypoint intervals is split into K segments of constant joint
acceleration ``a_k`` (n,) and free duration ``h_k >= 0``. Node states
(q_k, q̇_k) are variables tied by the exact constant-acceleration integration

    q_{k+1} = q_k + q̇_k h_k + ½ a_k h_k²,    q̇_{k+1} = q̇_k + a_k h_k.

Waypoints and position/velocity/acceleration limits are variable bounds, so one
built solver serves every request of the same shape (``bounds`` recomputes only
the numbers). The Bézier control point ``q_k + q̇_k h_k / 2`` of each quadratic
position piece is bounded too (convex hull: exact position limits on the whole
segment, slightly conservative). With torque limits, |F(q, q̇, a_k)| <= max_effort
at ``TORQUE_FRACTIONS`` of every segment (see ``planners.optimal`` for how far the
torque can exceed between them). Units: SI (rad or m, s, N·m).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from dynamics import recurrence
from planners.problem import Problem

#: Segments per interval with torque limits (the optimum is no longer bang-bang
#: in a few pieces; more pieces approximate it better and cost more).
TORQUE_SEGMENTS = 6
#: Where on each segment (fraction of its duration) the torque is evaluated. Measured
#: worst excess between them (PUMA 560, benchmarks.bench_baselines torque set, 65
#: Pinocchio points per segment): ends only +80%; (0, ½, 1) +12.6%; (0, ½, 1) with
#: the hull +14.3%; quarters +1.75%; quarters with the hull +0.24%.
TORQUE_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)
#: Bound the Bézier control points of the quadratics through consecutive check points
#: (0, ¼, ½ and ½, ¾, 1) instead of the torques at ¼ and ¾ (see ``torque_rows``): same
#: cost, and the quadratic interpolant of the torque stays within the limit.
TORQUE_HULL = True
IPOPT_OPTIONS: dict[str, Any] = {
    "tol": 1e-9,
    "acceptable_tol": 1e-6,
    "constr_viol_tol": 1e-9,
    "bound_relax_factor": 1e-10,
    "max_iter": 3000,
    "mu_strategy": "adaptive",
    "print_level": 0,
    "sb": "yes",
    "linear_solver": "mumps",
}
#: Kinematic NLPs: warm starts sit on bounds (bang-bang); pushing them only 1e-6
#: inside and starting at a small barrier parameter cut IPOPT's iterations from a
#: switching-plan warm start (PUMA, 5 waypoints: 152 -> 18, 38 -> 30) and left cold
#: starts unchanged. With torque limits it did not help, so it is not used there.
KINEMATIC_OPTIONS: dict[str, Any] = {"bound_push": 1e-6, "bound_frac": 1e-6, "mu_init": 1e-4}


def ipopt_options(torque: bool) -> dict[str, Any]:
    """The IPOPT options of a torque-limited or kinematic NLP (without the wall time)."""
    return dict(IPOPT_OPTIONS, **({} if torque else KINEMATIC_OPTIONS))


@dataclass(frozen=True)
class Layout:
    """Where each quantity sits in the decision vector x.
    S = M*K segments; x = [h (S), a (S, n), q (S+1, n), qd (S+1, n)]."""

    n: int
    intervals: int
    per_interval: int

    @property
    def segments(self) -> int:
        return self.intervals * self.per_interval

    @property
    def size(self) -> int:
        s, n = self.segments, self.n
        return s + s * n + 2 * (s + 1) * n

    def split(self, x: Any) -> tuple[Any, Any, Any, Any]:
        """x -> (h (S,), a (S, n), q (S+1, n), qd (S+1, n)); numpy or casadi."""
        s, n = self.segments, self.n
        i1, i2, i3 = s, s + s * n, s + s * n + (s + 1) * n
        if isinstance(x, np.ndarray):
            return (x[:i1], x[i1:i2].reshape(s, n), x[i2:i3].reshape(s + 1, n),
                    x[i3:].reshape(s + 1, n))
        # casadi reshape is column-major: build (n, S) then transpose.
        return (x[:i1], ca.reshape(x[i1:i2], n, s).T, ca.reshape(x[i2:i3], n, s + 1).T,
                ca.reshape(x[i3:], n, s + 1).T)

    def pack(self, h: np.ndarray, a: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """(h (S,), a (S, n), q (S+1, n), qd (S+1, n)) -> x (size,)."""
        return np.concatenate([h, a.ravel(), q.ravel(), qd.ravel()])


class Deadline(ca.Callback):
    """IPOPT iteration callback: asks IPOPT to stop once ``deadline`` (perf_counter s) passes."""

    def __init__(self, nx: int, ng: int) -> None:
        ca.Callback.__init__(self)
        self.nx, self.ng = nx, ng
        self.deadline = float("inf")
        self.construct("deadline", {})

    def get_n_in(self) -> int:
        return int(ca.nlpsol_n_out())

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return str(ca.nlpsol_out(i))

    def get_name_out(self, i: int) -> str:
        return "ret"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        name = ca.nlpsol_out(i)
        if name == "f":
            return ca.Sparsity.scalar()
        if name in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        if name in ("g", "lam_g"):
            return ca.Sparsity.dense(self.ng)
        return ca.Sparsity(0, 0)

    def eval(self, arg: Any) -> Any:
        return [1 if time.perf_counter() > self.deadline else 0]


@dataclass
class Built:
    """A built IPOPT solver for one NLP shape; ``deadline`` is set per solve."""

    solver: ca.Function
    layout: Layout
    torque: bool
    ng: int
    deadline: Deadline
    build_time: float
    uses: int = 0


def torque_function(problem: Problem) -> ca.Function:
    """F(q, q̇, q̈) -> τ, the paper's recurrence in casadi SX (cached per arm)."""
    return recurrence.casadi_function(problem.arm)


def torque_states(h: Any, a: Any, q: Any, qd: Any, stack: Any) -> tuple[Any, Any, Any]:
    """(q, q̇, q̈) at the TORQUE_FRACTIONS of every segment, each (n, F*S): columns are
    states. ``h`` (S, 1) or (S, n); numpy or casadi (``stack`` joins row blocks)."""
    qs, vs = [], []
    for frac in TORQUE_FRACTIONS:
        tau = frac * h
        qs.append(q[:-1, :] + qd[:-1, :] * tau + 0.5 * a * tau * tau)
        vs.append(qd[:-1, :] + a * tau)
    return stack(qs).T, stack(vs).T, stack([a] * len(TORQUE_FRACTIONS)).T


def torque_rows(tau: Any, segments: int) -> Any:
    """The constrained torque quantities (n, F*S) from the torques ``tau`` (n, F*S) at
    ``torque_states`` (column block f: fraction f of every segment). Without
    ``TORQUE_HULL`` the torques themselves. With it (evenly spaced fractions, odd
    count), each odd block becomes the Bézier control point 2 τ_f − (τ_{f−1} + τ_{f+1})/2
    of the quadratic through its neighbours, so |·| <= max_effort bounds those whole
    quadratics (and still τ_f, their average). numpy or casadi."""
    if not TORQUE_HULL:
        return tau
    s = segments
    blocks = [tau[:, f * s:(f + 1) * s] for f in range(len(TORQUE_FRACTIONS))]
    rows = [2 * b - 0.5 * (blocks[f - 1] + blocks[f + 1]) if f % 2 else b
            for f, b in enumerate(blocks)]
    return ca.horzcat(*rows) if isinstance(tau, ca.SX | ca.MX) else np.hstack(rows)


def build(problem: Problem, layout: Layout, wall: float, graph: str) -> Built:
    """Build the NLP and the IPOPT solver for this shape (no JIT); ``wall`` is IPOPT's
    ``max_wall_time`` (s). Kinematic NLPs are SX. With torque limits, ``graph="sx"``
    (default) inlines the recurrence: build ~50 ms per torque evaluation (one per
    check point and segment), IPOPT iterations ~4x cheaper than ``graph="mx"``, which
    wraps the mapped recurrence function in MX (build ~0.1 s). Measured on PUMA 560,
    2 waypoints, K = 12, 2 evaluations per segment: sx 1.1 s build + 1.4 s solve,
    mx 0.1 s + 4.8 s. K = 6 and 5 evaluations per segment against 3 (same process,
    loaded machine): 2 waypoints build 3.8 s vs 1.6 s, 41 vs 18 ms per iteration;
    5 waypoints build 14.9 s vs 9.7 s, 163 vs 119 ms per iteration."""
    t0 = time.perf_counter()
    torque = problem.torque_limits
    sym = ca.MX if torque and graph == "mx" else ca.SX
    x = sym.sym("x", layout.size)
    h, a, q, qd = layout.split(x)
    hh = ca.repmat(h, 1, layout.n)
    g = [ca.vec((q[1:, :] - q[:-1, :] - qd[:-1, :] * hh - 0.5 * a * hh * hh).T),
         ca.vec((qd[1:, :] - qd[:-1, :] - a * hh).T),
         ca.vec((q[:-1, :] + 0.5 * qd[:-1, :] * hh).T)]
    if torque:
        fmap = torque_function(problem).map(len(TORQUE_FRACTIONS) * layout.segments)
        tau = fmap(*torque_states(hh, a, q, qd, lambda m: ca.vertcat(*m)))
        g.append(ca.vec(torque_rows(tau, layout.segments)))
    gg = ca.vertcat(*g)
    deadline = Deadline(layout.size, gg.shape[0])
    opts: Any = {"ipopt": dict(ipopt_options(torque), max_wall_time=float(wall)),
                 "print_time": False, "iteration_callback": deadline, "error_on_fail": False}
    nlp: dict[str, Any] = {"x": x, "f": ca.sum1(h), "g": gg}
    solver = ca.nlpsol("optimal", "ipopt", nlp, opts)
    return Built(solver, layout, torque, int(gg.shape[0]), deadline, time.perf_counter() - t0)


def bounds(problem: Problem, built: Built) -> tuple[np.ndarray, ...]:
    """(lbx, ubx, lbg, ubg): variable and constraint bounds from the problem's
    waypoints (fixed components pin the node at each interval boundary) and limits."""
    lay, lim = built.layout, problem.limits
    s, n, k = lay.segments, lay.n, lay.per_interval
    lo_q, hi_q = np.tile(lim.min_position, (s + 1, 1)), np.tile(lim.max_position, (s + 1, 1))
    lo_v, hi_v = np.tile(lim.min_velocity, (s + 1, 1)), np.tile(lim.max_velocity, (s + 1, 1))
    for m, wp in enumerate(problem.waypoints):
        fq, fv = ~wp.free_q, ~wp.free_qd
        lo_q[m * k, fq] = hi_q[m * k, fq] = wp.q[fq]
        lo_v[m * k, fv] = hi_v[m * k, fv] = wp.qd[fv]
    lbx = lay.pack(np.zeros(s), np.tile(lim.min_acceleration, (s, 1)), lo_q, lo_v)
    ubx = lay.pack(np.full(s, np.inf), np.tile(lim.max_acceleration, (s, 1)), hi_q, hi_v)
    lbg = np.concatenate([np.zeros(2 * s * n), np.tile(lim.min_position, s)])
    ubg = np.concatenate([np.zeros(2 * s * n), np.tile(lim.max_position, s)])
    if built.torque:
        eff = np.tile(lim.max_effort, len(TORQUE_FRACTIONS) * s)
        lbg, ubg = np.concatenate([lbg, -eff]), np.concatenate([ubg, eff])
    return lbx, ubx, lbg, ubg
