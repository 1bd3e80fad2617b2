"""The paper's recurrence form of the arm's dynamics (section IV), written once
against :mod:`dynamics.ops` (numpy single state or batch, casadi SX, counter,
fixed point).

Indices are 0-based in code (joint ``j`` is the paper's j+1). For each joint,
in order (W_0 = the arm's base, V_0 = P_0 = L_0 = 0):

    A_j  = C0 + sin q_j Cs + cos q_j Cc          (revolute; C0 + q_j Cs prismatic)
    U_jj = W_{j-1} (Q_j A_j),   U_ji = U_{j-1,i} A_j   (i < j)
    W_j  = W_{j-1} A_j
    V_j  = V_{j-1} A_j + U_jj q̇_j                                  (= dW_j/dt)
    P_j  = P_{j-1} A_j + U_jj q̈_j
    L_j  = L_{j-1} A_j + (2 q̇_j V_{j-1} + q̇_j² W_{j-1} Q_j) (Q_j A_j)

The last line is the paper's ``L_{j-1} A_j + 2 V_{j-1} Q_j A_j q̇_j + U_jjj q̇_j²``
(U_jjj = W_{j-1} Q_j Q_j A_j) with the common right factor Q_j A_j taken out:
one 4x4 product instead of two. Q_j A_j = dA_j/dq_j holds for any joint
(``model.Joint``); for DH joints Q_j is the paper's Q and Q_j·X only moves and
negates entries.

Forces (the paper's F_i, with its gravity term rewritten as a trace):

    F_i = Σ_{j≥i} tr(U_ji N_jᵀ),   N_j = (P_j + L_j) J_j − G_j,   G_j = g ⊗ (m_j r̄_j)

because m_j g U_ji r̄_j = tr(U_ji (g ⊗ m_j r̄_j)ᵀ) and J_j is symmetric
(tr(U J Mᵀ) = tr(U (M J)ᵀ)). G_j is a model constant.

Only what the forces need is computed: W_j and V_j of the last link are not
(they feed nothing), nor anything that a locked joint's zero q̇, q̈ makes zero.
Locked joints: q̇ = q̈ = 0 (the given values are ignored); their force is held
by the brake and not computed — NaN in the result.

Paul's partial precomputation F = D(q) q̈ + E(q, q̇):
D_ik = Σ_{j≥max(i,k)} tr(U_ji J_j U_jkᵀ), E_i = Σ_{j≥i} tr(U_ji (L_j J_j − G_j)ᵀ).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from dynamics import ops as O
from dynamics.cache import arm_cache
from dynamics.counting import Counting
from dynamics.errors import InvalidRequest
from dynamics.model import Arm


@dataclass(frozen=True)
class _Consts:
    c0: tuple[Any, ...]
    cs: tuple[Any, ...]
    cc: tuple[Any, ...]
    q: tuple[Any, ...]
    j: tuple[Any, ...]
    g: tuple[Any, ...]
    base: Any
    revolute: tuple[bool, ...]


def gravity_matrices(arm: Arm) -> np.ndarray:
    """G_j = g ⊗ (J_j e4) = g ⊗ m_j r̄_j for every link, (n, 4, 4) (N·m... kg·m²/s²)."""
    jj = arm.pseudo_inertias()
    return np.einsum("a,jb->jab", arm.gravity_h(), jj[:, :, 3])


@arm_cache(256, key=lambda ops: ops.const_key)
def constants(arm: Arm, ops: O.Ops) -> _Consts:
    """The model constants of ``arm`` converted for ``ops`` (cached per arm and backend)."""
    jj, gg = arm.pseudo_inertias(), gravity_matrices(arm)
    c = _Consts(tuple(ops.const(j.C0) for j in arm.joints),
                tuple(ops.const(j.Cs) for j in arm.joints),
                tuple(ops.const(j.Cc) for j in arm.joints),
                tuple(ops.const(j.Q) for j in arm.joints),
                tuple(ops.const(x) for x in jj), tuple(ops.const(x) for x in gg),
                ops.const(arm.base), tuple(j.revolute for j in arm.joints))
    return c


def locked_set(arm: Arm, locked: Iterable[int]) -> frozenset[int]:
    """Validated 0-based locked joint indices (raises InvalidRequest at /locked)."""
    out = frozenset(int(i) for i in locked)
    bad = [i for i in out if not 0 <= i < arm.dof]
    if bad:
        raise InvalidRequest(f"locked joints must be in 0..{arm.dof - 1}, got {sorted(bad)}",
                             pointer="/locked", value=sorted(bad), dof=arm.dof)
    return out


def _component(x: Any, i: int, ops: O.Ops) -> Any:
    return ops.scalar(x[..., i] if isinstance(x, np.ndarray) else x[i])


@dataclass
class Sweep:
    """Per-link results of one outward sweep (lists indexed by link; entries are
    backend matrices or ZERO). ``u[j][i]`` is U_ji (None when not needed)."""

    u: list[list[Any]]
    p: list[Any]
    lacc: list[Any]


def sweep(arm: Arm, q: Any, qd: Any, qdd: Any | None, ops: O.Ops = O.NUMPY,
          locked: Iterable[int] = (), need_all_u: bool = False) -> Sweep:
    """The outward recurrences. ``qdd=None`` skips P (for E). ``need_all_u``
    keeps U_ji of locked i (for D)."""
    n, c = arm.dof, constants(arm, ops)
    lock = locked_set(arm, locked)
    free = [j for j in range(n) if j not in lock]
    last_free = max(free) if free else -1
    w, v, p, lacc = c.base, O.ZERO, O.ZERO, O.ZERO
    u_prev: list[Any] = []
    us, ps, ls = [], [], []
    for j in range(n):
        qj = _component(q, j, ops)
        if c.revolute[j]:
            a = ops.transform(c.c0[j], c.cs[j], ops.sin(qj), c.cc[j], ops.cos(qj))
        else:
            a = ops.transform(c.c0[j], c.cs[j], qj, O.ZERO, O.ZERO)
        moving = j not in lock
        qdj = _component(qd, j, ops) if moving else O.ZERO
        qa = ops.mul(c.q[j], a) if (moving or need_all_u) else None
        u_row = [ops.mul(u_prev[i], a) if u_prev[i] is not None else None for i in range(j)]
        u_row.append(ops.mul(w, qa) if qa is not None else None)
        ujj = u_row[j]
        if qdd is not None:
            qddj = _component(qdd, j, ops) if moving else O.ZERO
            p = ops.add(ops.mul(p, a), ops.scale(qddj, ujj) if moving else O.ZERO)
            ps.append(p)
        if moving and v is O.ZERO:
            extra = ops.scale(ops.smul(qdj, qdj), ops.mul(w, ops.mul(c.q[j], qa)))
        elif moving:
            k = ops.add(ops.scale(ops.smul(2.0, qdj), v),
                        ops.scale(ops.smul(qdj, qdj), ops.mul(w, c.q[j])))
            extra = ops.mul(k, qa)
        else:
            extra = O.ZERO
        lacc = ops.add(ops.mul(lacc, a), extra)
        ls.append(lacc)
        if j < last_free:  # V_j feeds only later moving joints' L terms
            v = ops.add(ops.mul(v, a), ops.scale(qdj, ujj) if moving else O.ZERO)
        if j < last_free or (need_all_u and j + 1 < n):
            w = ops.mul(w, a)
        us.append(u_row)
        u_prev = u_row
    return Sweep(us, ps, ls)



def collect(ops: O.Ops, values: Sequence[Any], like: Any) -> Any:
    """Stack per-joint scalars into a (..., n) array / SX column."""
    if isinstance(ops, O.CasadiOps):
        return ops.ca.vertcat(*[ops.ca.SX(0.0 if x is O.ZERO else x) for x in values])
    zero = np.zeros(np.shape(like)[:-1])
    return np.stack([zero + (0.0 if x is O.ZERO else np.asarray(x, dtype=float))
                     for x in values], axis=-1)


def _inertias(arm: Arm, ops: O.Ops, last: tuple[Any, Any] | None) -> tuple[list[Any], list[Any]]:
    """Every link's J_j and G_j for ``ops``; ``last`` = (J_n, G_n) replaces the last
    link's (symbols: a payload as an input of a compiled function)."""
    c = constants(arm, ops)
    js, gs = list(c.j), list(c.g)
    if last is not None:
        js[-1], gs[-1] = last
    return js, gs


def forces(arm: Arm, sw: Sweep, m: list[Any], ops: O.Ops, lock: frozenset[int],
           last: tuple[Any, Any] | None = None) -> list[Any]:
    """F_i = Σ_{j≥i} tr(U_ji (M_j J_j − G_j)ᵀ) per joint (backend scalars; NaN
    for locked i), given M_j (P_j + L_j for τ, L_j for E); ``last`` as in
    :func:`_inertias`."""
    js, gs = _inertias(arm, ops, last)
    nmat = [ops.sub(ops.mul(m[j], js[j]), gs[j]) for j in range(arm.dof)]
    out: list[Any] = []
    for i in range(arm.dof):
        if i in lock:
            out.append(float("nan"))
            continue
        acc = O.ZERO
        for j in range(i, arm.dof):
            acc = ops.sadd(acc, ops.trace(sw.u[j][i], nmat[j]))
        out.append(acc)
    return out


def _check(arm: Arm, ops: O.Ops, **arrays: Any) -> None:
    if ops is O.NUMPY or isinstance(ops, Counting):
        for name, value in arrays.items():
            arm.check_q(value, name)


def torques(arm: Arm, q: Any, qd: Any, qdd: Any, *, ops: O.Ops = O.NUMPY,
            locked: Iterable[int] = (), last: tuple[Any, Any] | None = None) -> Any:
    """Joint forces τ (..., n) in N·m (N for prismatic joints) for joint
    positions q, velocities q̇, accelerations q̈ of shape (..., n) — one state
    or a batch (numpy); SX columns for the casadi backend. ``locked``: 0-based
    indices of locked joints (their entries are NaN: held by the brake).
    ``last``: the last link's (J, G) in place of the arm's (see :func:`_inertias`)."""
    _check(arm, ops, q=q, qd=qd, qdd=qdd)
    lock = locked_set(arm, locked)
    sw = sweep(arm, q, qd, qdd, ops, lock)
    m = [ops.add(sw.p[j], sw.lacc[j]) for j in range(arm.dof)]
    return collect(ops, forces(arm, sw, m, ops, lock, last), q)


def terms(arm: Arm, q: Any, qd: Any, *, ops: O.Ops = O.NUMPY,
          last: tuple[Any, Any] | None = None) -> tuple[Any, Any]:
    """Paul's D(q) (..., n, n) in kg·m² (mixed units for prismatic joints) and
    E(q, q̇) (..., n) in N·m, with τ = D q̈ + E; ``last`` as in :func:`torques`."""
    _check(arm, ops, q=q, qd=qd)
    n = arm.dof
    js, _ = _inertias(arm, ops, last)
    sw = sweep(arm, q, qd, None, ops)
    e = forces(arm, sw, sw.lacc, ops, frozenset(), last)
    y = [[ops.mul(sw.u[j][k], js[j]) for k in range(j + 1)] for j in range(n)]
    d: list[list[Any]] = [[O.ZERO] * n for _ in range(n)]
    for i in range(n):
        for k in range(i, n):
            acc = O.ZERO
            for j in range(k, n):
                acc = ops.sadd(acc, ops.trace(sw.u[j][i], y[j][k]))
            d[i][k] = d[k][i] = acc
    e_out = collect(ops, e, q)
    if isinstance(ops, O.CasadiOps):
        rows = [ops.ca.horzcat(*[ops.ca.SX(0) if x is O.ZERO else x for x in r]) for r in d]
        return ops.ca.vertcat(*rows), e_out
    d_out = np.stack([collect(ops, row, q) for row in d], axis=-2)
    return d_out, e_out


def forward(arm: Arm, q: Any, qd: Any, tau: Any) -> np.ndarray:
    """Forward dynamics q̈ = D⁻¹ (τ − E), shapes (..., n) (rad/s² or m/s²)."""
    arm.check_q(tau, "tau")
    d, e = terms(arm, q, qd)
    return np.linalg.solve(d, (np.asarray(tau, dtype=float) - e)[..., None])[..., 0]


@arm_cache(32)
def casadi_function(arm: Arm) -> Any:
    """``casadi.Function`` (q, qd, qdd) -> tau (all n x 1), built from the
    recurrence on SX symbols; cached per arm object."""
    import casadi as ca

    cops = O.casadi_ops()
    n = arm.dof
    q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n)
    tau = torques(arm, q, qd, qdd, ops=cops)
    return ca.Function(f"tau_{_safe(arm.name)}", [q, qd, qdd], [tau],
                       ["q", "qd", "qdd"], ["tau"])


@arm_cache(32)
def casadi_terms_function(arm: Arm) -> Any:
    """``casadi.Function`` (q, qd) -> (D n x n, E n x 1), cached per arm object."""
    import casadi as ca

    cops = O.casadi_ops()
    q, qd = ca.SX.sym("q", arm.dof), ca.SX.sym("qd", arm.dof)
    d, e = terms(arm, q, qd, ops=cops)
    return ca.Function(f"terms_{_safe(arm.name)}", [q, qd], [d, e], ["q", "qd"], ["D", "E"])


def _safe(name: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in name)


#: Configurations sampled (seeded, uniform in the position limits) by :func:`peak_acceleration`.
PEAK_SAMPLES = 512


@arm_cache(64)
def peak_acceleration(arm: Arm) -> np.ndarray:
    """An upper estimate of each joint's acceleration under its effort (n,), /s²:
    (max_effort + the largest |gravity torque|) / the least D_jj, over
    ``PEAK_SAMPLES`` seeded configurations within the position limits (the
    acceleration the whole effort, helped by gravity, could give the joint alone;
    coupling ignored), doubled. The acceleration box of torque-limited plans when
    the request sets none: wide enough that the effort, not the box, binds."""
    rng = np.random.default_rng(1973)
    lo, hi = arm.min_position, arm.max_position
    q = lo + (hi - lo) * rng.random((PEAK_SAMPLES, arm.dof))
    d, g = terms(arm, q, np.zeros_like(q))
    diag = np.einsum("mjj->mj", np.asarray(d))
    least = np.maximum(diag.min(axis=0), 1e-12)
    return np.asarray(2.0 * (arm.max_effort + np.abs(np.asarray(g)).max(axis=0)) / least)
