"""Exact time-optimal baseline: the planning problem as a free-time NLP (CasADi + IPOPT).

Each of the M waypoint intervals is split into K segments of constant joint
acceleration ``a_k`` (n,) and free duration ``h_k >= 0``; the switching times
are decision variables, not grid points. Node states (q_k, q̇_k) are
variables too, tied by the exact constant-acceleration integration

    q_{k+1} = q_k + q̇_k h_k + ½ a_k h_k²,    q̇_{k+1} = q̇_k + a_k h_k.

Waypoints (fixed components), position/velocity/acceleration limits are plain
variable bounds, so one built solver serves every request of the same shape
(robot, M, K, torque limits on/off): only the bounds change. Velocity is
linear on a segment, so node bounds are exact; position is quadratic, and its
Bézier control point ``q_k + q̇_k h_k / 2`` is also bounded (convex hull: the
whole segment stays inside, slightly conservative). With torque limits,
|F(q, q̇, a_k)| <= max_effort at the start, middle and end of every segment, F from
``dynamics.recurrence.casadi_function`` (the paper's recurrence in casadi
symbols); between nodes the verifier may find small excesses. The switching
plan's duration is then reported as the kinematic lower bound (a true bound
only where the switching plan is the kinematic optimum).

The answer is re-integrated exactly from the start state after a minimum-norm
correction of the accelerations (``polish``) that removes IPOPT's accumulated
integration defects (~1e-9), so waypoints are met to rounding error.

The solve is warm-started from a plan (normally the switching plan); without
one, from a synchronised three-phase profile that stops at every via.
IPOPT (MUMPS, inside the casadi wheel) is not thread-safe: run solves in
processes (``plan_in_subprocess`` gives a hard kill at the time limit).
Units: SI (rad or m, s).
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from dynamics import recurrence
from dynamics.model import Arm
from planners.plan import Plan, Segment, Status
from planners.problem import Limits, Problem, Waypoint

METHOD = "optimal"
_BUCKETS = (2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64)
#: Segments per interval with torque limits (the optimum is no longer bang-bang
#: in a few pieces; more pieces approximate it better and cost more).
TORQUE_SEGMENTS = 6
#: Where on each segment (fraction of its duration) |F| <= max_effort is imposed. The
#: ends alone let IPOPT exceed the limit by up to 80% mid-segment (PUMA, 5 waypoints).
TORQUE_FRACTIONS = (0.0, 0.5, 1.0)
#: Warm-start pieces shorter than this (s) are ignored (IPOPT leaves unused pieces at ~0).
MIN_PIECE = 1e-7
WALL_BUCKETS = (0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0)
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
_OK = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
_TIMEOUT = ("Maximum_WallTime_Exceeded", "Maximum_CpuTime_Exceeded", "User_Requested_Stop")
_INFEASIBLE = ("Infeasible_Problem_Detected",)


class _Deadline(ca.Callback):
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
        return np.concatenate([h, a.ravel(), q.ravel(), qd.ravel()])


@dataclass
class _Built:
    solver: ca.Function
    layout: Layout
    torque: bool
    ng: int
    deadline: _Deadline
    build_time: float
    uses: int = 0


_CACHE: dict[tuple[Any, ...], _Built] = {}
_CACHE_SIZE = 16


def _torque_function(problem: Problem) -> ca.Function:
    """F(q, q̇, q̈) -> τ, the paper's recurrence in casadi SX (cached per arm)."""
    return recurrence.casadi_function(problem.arm)


def _build(problem: Problem, layout: Layout, wall: float, graph: str) -> _Built:
    """Build the NLP and the IPOPT solver for this shape (no JIT). Kinematic NLPs are
    SX. With torque limits, ``graph="sx"`` (default) inlines the recurrence: build
    ~50 ms per torque evaluation (2 per segment), IPOPT iterations ~4x cheaper than
    ``graph="mx"``, which wraps the mapped recurrence function in MX (build ~0.1 s).
    Measured on PUMA 560, 2 waypoints, K = 12: sx 1.1 s build + 1.4 s solve, mx 0.1 s
    + 4.8 s (115 iterations)."""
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
        fmap = _torque_function(problem).map(len(TORQUE_FRACTIONS) * layout.segments)
        g.append(ca.vec(fmap(*_torque_states(hh, a, q, qd, lambda m: ca.vertcat(*m)))))
    gg = ca.vertcat(*g)
    deadline = _Deadline(layout.size, gg.shape[0])
    ipopt = dict(IPOPT_OPTIONS, **({} if torque else KINEMATIC_OPTIONS))
    opts: Any = {"ipopt": dict(ipopt, max_wall_time=float(wall)), "print_time": False,
            "iteration_callback": deadline, "error_on_fail": False}
    nlp: dict[str, Any] = {"x": x, "f": ca.sum1(h), "g": gg}
    solver = ca.nlpsol("optimal", "ipopt", nlp, opts)
    return _Built(solver, layout, torque, int(gg.shape[0]), deadline, time.perf_counter() - t0)


def wall_bucket(time_limit: float) -> float:
    """IPOPT's ``max_wall_time`` for a time limit (s): the limit rounded up to one of
    ``WALL_BUCKETS`` so that solvers are shared across nearby limits; the exact limit
    is enforced between iterations by the deadline callback."""
    return next((b for b in WALL_BUCKETS if b >= time_limit), float(time_limit))


def _torque_states(h: Any, a: Any, q: Any, qd: Any, stack: Any) -> tuple[Any, Any, Any]:
    """(q, q̇, q̈) at the TORQUE_FRACTIONS of every segment, each (n, F*S): columns are
    states. ``h`` (S, 1) or (S, n); numpy or casadi (``stack`` joins row blocks)."""
    qs, vs = [], []
    for frac in TORQUE_FRACTIONS:
        tau = frac * h
        qs.append(q[:-1, :] + qd[:-1, :] * tau + 0.5 * a * tau * tau)
        vs.append(qd[:-1, :] + a * tau)
    return stack(qs).T, stack(vs).T, stack([a] * len(TORQUE_FRACTIONS)).T


def _solver(problem: Problem, per_interval: int, wall: float,
            graph: str = "sx") -> tuple[_Built, bool]:
    """A cached solver for (robot, M, K, torque limits, graph, wall-time bucket);
    returns (built, fresh)."""
    layout = Layout(problem.dof, len(problem.waypoints) - 1, per_interval)
    bucket = wall_bucket(wall)
    key = (problem.arm, layout, problem.torque_limits, bucket,
           graph if problem.torque_limits else "sx")
    built = _CACHE.get(key)
    if built is not None:
        return built, False
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    built = _build(problem, layout, bucket, graph)
    _CACHE[key] = built
    return built, True


def prebuild(arm: Arm, n_waypoints: int, *, time_limit: float = 10.0,
             graph: str = "sx") -> float:
    """Build (and cache) the torque-limited solver for ``arm`` with ``n_waypoints``
    waypoints ahead of the first request, e.g. in a worker's initializer: its build
    (~1.3 s for 2 waypoints, ~6 s for 5 on PUMA 560) is then not charged to a
    request's time limit. Only the shape matters (bounds come with each request).
    Returns the build time (s; 0 if already cached)."""
    dummy = Waypoint(np.zeros(arm.dof), np.zeros(arm.dof))
    prob = Problem(arm, (dummy,) * n_waypoints, Limits.from_arm(arm), torque_limits=True)
    built, fresh = _solver(prob, TORQUE_SEGMENTS, time_limit, graph)
    return built.build_time if fresh else 0.0


def _bounds(problem: Problem, built: _Built) -> tuple[np.ndarray, ...]:
    """Variable and constraint bounds from the problem's waypoints and limits."""
    lay, lim = built.layout, problem.limits
    s, n, k = lay.segments, lay.n, lay.per_interval
    inf = np.inf
    lo_q, hi_q = np.tile(lim.min_position, (s + 1, 1)), np.tile(lim.max_position, (s + 1, 1))
    lo_v, hi_v = np.tile(lim.min_velocity, (s + 1, 1)), np.tile(lim.max_velocity, (s + 1, 1))
    for m, wp in enumerate(problem.waypoints):
        fq, fv = ~wp.free_q, ~wp.free_qd
        lo_q[m * k, fq] = hi_q[m * k, fq] = wp.q[fq]
        lo_v[m * k, fv] = hi_v[m * k, fv] = wp.qd[fv]
    lbx = lay.pack(np.zeros(s), np.tile(lim.min_acceleration, (s, 1)), lo_q, lo_v)
    ubx = lay.pack(np.full(s, inf), np.tile(lim.max_acceleration, (s, 1)), hi_q, hi_v)
    lbg = np.concatenate([np.zeros(2 * s * n), np.tile(lim.min_position, s)])
    ubg = np.concatenate([np.zeros(2 * s * n), np.tile(lim.max_position, s)])
    if built.torque:
        eff = np.tile(lim.max_effort, len(TORQUE_FRACTIONS) * s)
        lbg, ubg = np.concatenate([lbg, -eff]), np.concatenate([ubg, eff])
    return lbx, ubx, lbg, ubg


def _status(ipopt: str, timed_out: bool) -> Status:
    if ipopt in _OK:
        return "ok"
    if ipopt in _TIMEOUT or timed_out:
        return "timeout"
    if ipopt in _INFEASIBLE:
        return "infeasible"
    return "failed"


def chain(q0: np.ndarray, qd0: np.ndarray, durations: np.ndarray, accels: np.ndarray,
          t0: float = 0.0) -> list[Segment]:
    """Contiguous constant-acceleration segments from the start state (n,), durations
    (S,) s and accelerations (S, n), each start state the exact integration of the
    segment before. Zero-duration pieces are dropped and consecutive pieces with the
    same acceleration merged (both leave the motion unchanged)."""
    segs: list[Segment] = []
    q, qd, t = np.asarray(q0, float).copy(), np.asarray(qd0, float).copy(), float(t0)
    for h, a in zip(np.asarray(durations, float), np.asarray(accels, float), strict=True):
        if h <= 0.0:
            continue
        last = segs[-1] if segs else None
        if last is not None and np.all(np.abs(last.qdd - a) <= 1e-9 * (1 + np.abs(a))):
            # The same acceleration continues: one longer segment is the same motion.
            seg = Segment(last.t, last.duration + float(h), last.q, last.qd, last.qdd)
            segs[-1] = seg
        else:
            seg = Segment(t, float(h), q, qd, a.copy())
            segs.append(seg)
        q, qd = seg.end_state()
        t += float(h)
    return segs


def _chain_matrices(h: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Node times t (S+1,) and the linear maps from piece accelerations (S,) to node
    velocities and positions: v_k = v0 + V a, q_k = q0 + v0 t_k + P a, (S+1, S) each."""
    t = np.concatenate([[0.0], np.cumsum(h)])
    k, i = np.arange(len(t))[:, None], np.arange(len(h))[None, :]
    before = i < k
    vmat = np.where(before, h[None, :], 0.0)
    pmat = np.where(before, 0.5 * h * h + h * (t[:, None] - t[1:][None, :]), 0.0)
    return t, vmat, pmat


def polish(problem: Problem, layout: Layout, h: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Accelerations (S, n) corrected so that the exact integration from the start
    state meets every specified waypoint component to rounding error.

    IPOPT satisfies each node's integration equality to its tolerance (~1e-10); over
    many segments the defects add up. With the durations fixed the waypoint states
    are linear in the accelerations, so a weighted minimum-norm correction per joint
    removes the miss; pieces at an acceleration bound or coasting at a velocity bound
    get a tiny weight (they move by ~1e-12 relative instead of ~1e-9)."""
    lim = problem.limits
    t, vmat, pmat = _chain_matrices(h)
    start = problem.waypoints[0]
    out = a.copy()
    nodes = [m * layout.per_interval for m in range(1, layout.intervals + 1)]
    for j in range(layout.n):
        rows, rhs = [], []
        v = start.qd[j] + vmat @ a[:, j]
        q = start.q[j] + start.qd[j] * t + pmat @ a[:, j]
        for m, node in enumerate(nodes, start=1):
            wp = problem.waypoints[m]
            if not np.isnan(wp.q[j]):
                rows.append(pmat[node])
                rhs.append(wp.q[j] - q[node])
            if not np.isnan(wp.qd[j]):
                rows.append(vmat[node])
                rhs.append(wp.qd[j] - v[node])
        if not rows:
            continue
        amp = np.maximum(lim.max_acceleration[j], -lim.min_acceleration[j])
        vmp = np.maximum(lim.max_velocity[j], -lim.min_velocity[j])
        at_a = np.minimum(lim.max_acceleration[j] - a[:, j], a[:, j] - lim.min_acceleration[j])
        at_v = np.minimum(lim.max_velocity[j] - np.maximum(v[:-1], v[1:]),
                          np.minimum(v[:-1], v[1:]) - lim.min_velocity[j])
        weight = np.where((at_a < 1e-7 * amp) | (at_v < 1e-7 * vmp), 1e-6, 1.0) * h * h
        mat = np.array(rows)
        gram = (mat * weight) @ mat.T
        lam = np.linalg.lstsq(gram, np.array(rhs), rcond=1e-14)[0]
        out[:, j] = a[:, j] + weight * (mat.T @ lam)
    return out


def _to_plan(problem: Problem, layout: Layout, x: np.ndarray) -> tuple[list[Segment], list[float]]:
    """Decision vector -> segments re-integrated exactly from the start state (a
    segment boundary at every waypoint) after ``polish``, and the waypoint times (s)."""
    h, a, _, _ = layout.split(x)
    h = np.clip(h, 0.0, None)
    a = polish(problem, layout, h, a)
    h = h.reshape(layout.intervals, -1)
    a = a.reshape(layout.intervals, layout.per_interval, layout.n)
    start = problem.waypoints[0]
    q, qd, t = np.asarray(start.q, float), np.asarray(start.qd, float), 0.0
    segs: list[Segment] = []
    times = [0.0]
    for hm, am in zip(h, a, strict=True):
        part = chain(q, qd, hm, am, t)
        if part:
            segs.extend(part)
            q, qd = part[-1].end_state()
            t = part[-1].t + part[-1].duration
        times.append(t)
    return segs, times


def solve_once(problem: Problem, x0: np.ndarray, built: _Built, deadline: float,
               ) -> dict[str, Any]:
    """One IPOPT solve from x0 (packed as ``built.layout``) until ``deadline``
    (perf_counter s). Returns a dict: x, status, ipopt status, iterations, solve_time."""
    lbx, ubx, lbg, ubg = _bounds(problem, built)
    x0 = np.clip(x0, lbx, ubx)
    built.deadline.deadline = deadline
    t0 = time.perf_counter()
    sol = built.solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    solve_time = time.perf_counter() - t0
    stats = built.solver.stats()
    ipopt = str(stats.get("return_status", "unknown"))
    built.uses += 1
    x = np.asarray(sol["x"]).ravel()
    return {"x": x, "status": _status(ipopt, time.perf_counter() > deadline),
            "solver_status": ipopt, "iterations": int(stats.get("iter_count", -1)),
            "solve_time": solve_time, "duration": float(np.sum(np.clip(x[:built.layout.segments],
                                                                          0, None)))}


# ---------------------------------------------------------------- initial guesses

def _pieces_from_plan(plan: Plan, n_intervals: int) -> list[list[tuple[float, float]]]:
    """Per interval, the (start time, duration) of the plan's constant-acceleration
    pieces, cut at the plan's waypoint times."""
    wt = np.asarray(plan.waypoint_times, float)
    cuts = np.union1d([s.t for s in plan.segments], wt)
    out: list[list[tuple[float, float]]] = []
    for m in range(n_intervals):
        inside = cuts[(cuts >= wt[m]) & (cuts <= wt[m + 1])]
        pts = np.union1d(inside, [wt[m], wt[m + 1]])
        out.append([(float(t0), float(t1 - t0)) for t0, t1 in itertools.pairwise(pts)
                    if t1 - t0 > MIN_PIECE])
    return out


def _subdivide(pieces: list[tuple[float, float]], k: int) -> list[tuple[float, float]]:
    """Split the longest piece in half until there are k pieces."""
    pieces = list(pieces)
    while len(pieces) < k:
        i = int(np.argmax([d for _, d in pieces]))
        t0, d = pieces[i]
        pieces[i:i + 1] = [(t0, d / 2), (t0 + d / 2, d / 2)]
    return pieces


def _x_from_plan(plan: Plan, layout: Layout) -> np.ndarray:
    """Pack a plan (e.g. the switching plan) as a decision vector of ``layout``:
    exactly when an interval has at most K pieces; otherwise K equal pieces with the
    plan's mean acceleration on each (nodes on the plan, so a near-feasible guess)."""
    traj = plan.trajectory()
    pieces: list[tuple[float, float]] = []
    exact = []
    for iv in _pieces_from_plan(plan, layout.intervals):
        if len(iv) <= layout.per_interval:
            pieces += _subdivide(iv, layout.per_interval)
            exact += [True] * layout.per_interval
        else:
            cuts = np.linspace(iv[0][0], iv[-1][0] + iv[-1][1], layout.per_interval + 1)
            pieces += [(float(a), float(b - a)) for a, b in itertools.pairwise(cuts)]
            exact += [False] * layout.per_interval
    starts = np.array([p[0] for p in pieces])
    h = np.array([p[1] for p in pieces])
    q, qd, _ = traj.at_time(np.append(starts, starts[-1] + h[-1]))
    mean = (qd[1:] - qd[:-1]) / h[:, None]
    a = np.where(np.array(exact)[:, None], traj.at_time(starts + h / 2)[2], mean)
    return layout.pack(h, a, q, qd)


def fill_free(problem: Problem) -> tuple[np.ndarray, np.ndarray]:
    """Waypoint q (M+1, n) with free components linearly interpolated along the
    waypoint index from the specified ones; free velocities set to 0."""
    q = np.array([wp.q for wp in problem.waypoints], float)
    qd = np.nan_to_num(np.array([wp.qd for wp in problem.waypoints], float))
    idx = np.arange(len(q))
    lim = problem.limits
    for j in range(q.shape[1]):
        known = ~np.isnan(q[:, j])
        if known.any():
            q[:, j] = np.interp(idx, idx[known], q[known, j])
        else:
            q[:, j] = 0.5 * (lim.min_position[j] + lim.max_position[j])
    return q, qd


def _x_three_phase(problem: Problem, layout: Layout) -> np.ndarray:
    """A synchronised three-phase profile per interval (equal thirds), slow enough for
    the acceleration and velocity limits, stopping where a velocity is free."""
    qw, vw = fill_free(problem)
    lim = problem.limits
    hs, acc = [], []
    for m in range(layout.intervals):
        d, v0, v1 = qw[m + 1] - qw[m], vw[m], vw[m + 1]
        for total in 0.05 * 1.25 ** np.arange(60):
            t = total / 3
            vc = (d / t - 0.5 * (v0 + v1)) / 2
            a1, a3 = (vc - v0) / t, (v1 - vc) / t
            ok_a = all(np.all((x >= lim.min_acceleration) & (x <= lim.max_acceleration))
                       for x in (a1, a3))
            if ok_a and np.all((vc >= lim.min_velocity) & (vc <= lim.max_velocity)):
                break
        pieces = _subdivide([(0.0, t), (t, t), (2 * t, t)], layout.per_interval)
        for p0, dur in pieces:
            hs.append(dur)
            acc.append(a1 if p0 < t - 1e-12 else (np.zeros_like(a1) if p0 < 2 * t - 1e-12 else a3))
    h, a = np.array(hs), np.array(acc)
    start = problem.waypoints[0]
    q, qd = [np.asarray(start.q, float)], [np.asarray(start.qd, float)]
    for hk, ak in zip(h, a, strict=True):
        q.append(q[-1] + qd[-1] * hk + 0.5 * ak * hk * hk)
        qd.append(qd[-1] + ak * hk)
    return layout.pack(h, a, np.array(q), np.array(qd))


def _scaled(x: np.ndarray, layout: Layout, s: float) -> np.ndarray:
    """The same path run ``s`` times slower: h·s, a/s², q̇/s."""
    h, a, q, qd = layout.split(x)
    return layout.pack(h * s, a / (s * s), q, qd / s)


def _torque_ratio(problem: Problem, x: np.ndarray, layout: Layout) -> float:
    """max |F| / max_effort at the TORQUE_FRACTIONS of every segment of x."""
    h, a, q, qd = layout.split(x)
    f = _torque_function(problem).map(len(TORQUE_FRACTIONS) * layout.segments)
    tau = np.asarray(f(*_torque_states(h[:, None], a, q, qd, np.vstack)))
    return float(np.max(np.abs(tau).T / problem.limits.max_effort))


def _slow_enough(problem: Problem, x: np.ndarray, layout: Layout) -> tuple[np.ndarray, float]:
    """The least uniform time scale s in [1, 8] (bisection to 1%) at which x's node
    torques are within the limits; s = 8 if none is."""
    if _torque_ratio(problem, x, layout) <= 1.0:
        return x, 1.0
    lo, hi = 1.0, 8.0
    if _torque_ratio(problem, _scaled(x, layout, hi), layout) > 1.0:
        return _scaled(x, layout, hi), hi
    while hi / lo > 1.01:
        mid = float(np.sqrt(lo * hi))
        if _torque_ratio(problem, _scaled(x, layout, mid), layout) <= 1.0:
            hi = mid
        else:
            lo = mid
    return _scaled(x, layout, hi), hi


def _per_interval(problem: Problem, warm: Plan | None, segments: int | None) -> int:
    """K, the pieces per interval: ``segments`` if given; with torque limits
    ``TORQUE_SEGMENTS``; else the warm start's largest piece count plus slack (or
    3n + 1 without one), rounded up to a bucket so that solvers are reused."""
    if segments is not None:
        return max(int(segments), 3)
    if problem.torque_limits:
        return TORQUE_SEGMENTS
    need = 3 * problem.dof + 1
    if warm is not None:
        need = max(len(p) for p in _pieces_from_plan(warm, len(problem.waypoints) - 1)) + 2
    return next((b for b in _BUCKETS if b >= need), need)


# ---------------------------------------------------------------- the planner

def _check_time_limit(time_limit: float) -> float:
    from dynamics.errors import InvalidRequest

    if not (isinstance(time_limit, int | float) and np.isfinite(time_limit) and time_limit > 0):
        raise InvalidRequest(f"allowed_planning_time must be a positive finite number of "
                             f"seconds, got {time_limit!r}",
                             pointer="/options/allowed_planning_time", value=str(time_limit))
    return float(time_limit)


def _starts(problem: Problem, layout: Layout, warm: Plan | None, extra: int,
            ) -> tuple[list[tuple[str, np.ndarray]], dict[str, Any]]:
    """Initial points: the warm start (torque-scaled if needed), then ``extra`` others."""
    notes: dict[str, Any] = {}
    primary = _x_from_plan(warm, layout) if warm is not None else _x_three_phase(problem, layout)
    name = "warm_start" if warm is not None else "three_phase"
    if problem.torque_limits:
        notes["warm_start_torque_ratio"] = _torque_ratio(problem, primary, layout)
        primary, scale = _slow_enough(problem, primary, layout)
        notes["warm_start_time_scale"] = scale
    starts = [(name, primary)]
    rng = np.random.default_rng(0)
    for i in range(extra):
        if i == 0 and warm is not None:
            x = _x_three_phase(problem, layout)
            starts.append(("three_phase", _slow_enough(problem, x, layout)[0]
                           if problem.torque_limits else x))
        else:
            factor = float(rng.uniform(1.05, 1.6))
            starts.append((f"scaled_{factor:.3f}", _scaled(primary, layout, factor)))
    return starts, notes


def _kinematic_first(problem: Problem, time_limit: float) -> Plan | None:
    """Without a warm start, a torque-limited solve starts from the kinematic optimum."""
    from dataclasses import replace

    if time_limit <= 0:
        return None
    kin = plan(replace(problem, torque_limits=False), time_limit=time_limit)
    return kin if kin.ok else None


def plan(problem: Problem, *, warm_start: Plan | None = None, time_limit: float = 10.0,
         extra_starts: int = 0, segments: int | None = None, graph: str = "sx") -> Plan:
    """Minimum-time plan by IPOPT, in this process (not thread-safe: use processes).

    ``warm_start``: a plan of the same problem (normally the switching plan) used as
    the first initial point; with torque limits its duration is reported as
    ``info["kinematic_lower_bound"]``. ``time_limit`` (s) bounds build plus solves
    (IPOPT ``max_wall_time`` and an iteration callback); ``extra_starts`` more initial
    points are tried and the best is kept. ``segments``: pieces per interval (default:
    from the warm start; ``TORQUE_SEGMENTS`` with torque limits). ``graph``: "mx" or
    "sx" for the torque-limited NLP (see ``_build``).
    Returns a Plan with method "optimal"; status "timeout" if the limit was reached
    before any solve succeeded.
    """
    t_start = time.perf_counter()
    time_limit = _check_time_limit(time_limit)
    if graph not in ("sx", "mx"):
        from dynamics.errors import InvalidRequest

        raise InvalidRequest(f"graph must be 'sx' or 'mx', got {graph!r}",
                             pointer="/options/optimal_graph", value=str(graph))
    deadline = t_start + time_limit
    warm = warm_start if warm_start is not None and warm_start.ok else None
    info: dict[str, Any] = {"warm_start": warm.method if warm is not None else None}
    if warm is not None and (len(warm.waypoint_times) != len(problem.waypoints)
                             or warm.trajectory().dof != problem.dof):
        info.update(warm_start=None, warm_start_ignored="it does not match the problem's "
                    "waypoints or joints")
        warm = None
    if problem.torque_limits:
        if warm is None:
            warm = _kinematic_first(problem, deadline - time.perf_counter())
            info["warm_start"] = "optimal_kinematic" if warm is not None else None
        info["kinematic_lower_bound"] = warm.duration if warm is not None else None
    per_interval = _per_interval(problem, warm, segments)
    built, fresh = _solver(problem, per_interval, time_limit, graph)
    info.update(build_time=built.build_time if fresh else 0.0, solver_reused=not fresh,
                segments_per_interval=per_interval, graph=graph if built.torque else "sx",
                ipopt_options=dict(IPOPT_OPTIONS, **({} if built.torque else KINEMATIC_OPTIONS),
                                   max_wall_time=wall_bucket(time_limit)))
    starts, notes = _starts(problem, built.layout, warm, extra_starts)
    info.update(notes)
    runs: list[dict[str, Any]] = []
    for name, x0 in starts:
        if time.perf_counter() >= deadline:
            break
        run = solve_once(problem, x0, built, deadline)
        run["start"] = name
        runs.append(run)
    return _result(problem, built.layout, runs, info, time.perf_counter() - t_start)


def _result(problem: Problem, layout: Layout, runs: list[dict[str, Any]], info: dict[str, Any],
            elapsed: float) -> Plan:
    info["starts"] = [{k: v for k, v in r.items() if k != "x"} for r in runs]
    info["solve_time"] = float(sum(r["solve_time"] for r in runs))
    good = [r for r in runs if r["status"] == "ok"]
    if not good:
        last = runs[-1] if runs else None
        status: Status = last["status"] if last else "timeout"
        info.update(solver_status=last["solver_status"] if last else "not_started",
                    iterations=last["iterations"] if last else 0)
        reason = (f"IPOPT: {info['solver_status']}" if last else
                  f"time limit reached before the first IPOPT solve (build and warm start "
                  f"took {elapsed:.3g} s)")
        return Plan.failed(METHOD, status, reason, elapsed, **info)
    best = min(good, key=lambda r: r["duration"])
    info.update(solver_status=best["solver_status"], iterations=best["iterations"],
                best_start=best["start"])
    segs, times = _to_plan(problem, layout, best["x"])
    return Plan(METHOD, "ok", segs, times, elapsed, "", info)


# ---------------------------------------------------------------- hard time limit

def _child(conn: Any, problem: Problem, kwargs: dict[str, Any]) -> None:
    conn.send("started")
    try:
        conn.send(plan(problem, **kwargs))
    except Exception as exc:  # reported to the parent, which maps it to a status
        conn.send(exc)
    finally:
        conn.close()


def plan_in_subprocess(problem: Problem, *, warm_start: Plan | None = None,
                       time_limit: float = 10.0, extra_starts: int = 0,
                       segments: int | None = None, graph: str = "sx",
                       grace: float = 1.0) -> Plan:
    """``plan`` in a fresh 'forkserver' process, killed ``grace`` s after
    ``time_limit`` if it has not answered (status "timeout"). The child's own
    start-up (importing casadi) is not counted; the solver cache is the child's."""
    import multiprocessing as mp

    time_limit = _check_time_limit(time_limit)
    t0 = time.perf_counter()
    ctx = mp.get_context("forkserver")
    parent, child = ctx.Pipe(duplex=False)
    kwargs = {"warm_start": warm_start, "time_limit": time_limit,
              "extra_starts": extra_starts, "segments": segments, "graph": graph}
    proc = ctx.Process(target=_child, args=(child, problem, kwargs), daemon=True)
    proc.start()
    child.close()
    try:
        if not parent.poll(60.0) or parent.recv() != "started":
            raise TimeoutError("worker did not start")
        if not parent.poll(time_limit + grace):
            raise TimeoutError("killed at the time limit")
        answer = parent.recv()
    except (TimeoutError, EOFError) as exc:
        proc.kill()
        proc.join()
        timed_out = isinstance(exc, TimeoutError)
        reason = (f"worker process {exc} ({time_limit} s)" if timed_out else
                  f"worker process exited without an answer (exit code {proc.exitcode})")
        return Plan.failed(METHOD, "timeout" if timed_out else "failed", reason,
                           time.perf_counter() - t0,
                           solver_status="killed" if timed_out else "worker_died")
    finally:
        parent.close()
    proc.join(5.0)
    if isinstance(answer, Exception):
        raise answer
    return answer
