"""Uicker/Kahn's Lagrangian form of the arm's dynamics, as the paper writes it
(section IV): O(n⁴), readable, not fast. Written against :mod:`dynamics.ops`
so that its operation count comes from running it.

    F_i = Σ_{j=i..n} Σ_{k=1..j} tr(U_jk J_j U_jiᵀ) q̈_k
        + Σ_{j=i..n} Σ_{k=1..j} Σ_{m=1..j} tr(U_jkm J_j U_jiᵀ) q̇_k q̇_m
        − Σ_{j=i..n} m_j g U_ji r̄_j

Every U_jk = W_0 A_1 … A_{k-1} (Q_k A_k) … A_j and U_jkm (Q inserted before
A_k and before A_m, twice when k = m) is formed from scratch as its own chain
of products — no prefix is shared, which is what the recurrence does instead.
Each term is then formed as written: the product U_jk J_j (per term, per i),
and the trace of its product with U_jiᵀ (a trace of a product: only the
diagonal is needed). ``triple_products=True`` forms the second product
(U J)·Uᵀ in full before taking its trace, as a naive program would. The
gravity term uses the same constant G_j = g ⊗ m_j r̄_j as ``recurrence.py``:
m_j g U_ji r̄_j = tr(U_ji G_jᵀ).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from dynamics import ops as O
from dynamics.counting import Counting
from dynamics.model import Arm
from dynamics.recurrence import collect, constants, locked_set


def _transforms(arm: Arm, q: Any, ops: O.Ops) -> list[Any]:
    c = constants(arm, ops)
    out = []
    for j in range(arm.dof):
        qj = q[..., j] if isinstance(q, np.ndarray) else q[j]
        if c.revolute[j]:
            out.append(ops.transform(c.c0[j], c.cs[j], ops.sin(qj), c.cc[j], ops.cos(qj)))
        else:
            out.append(ops.transform(c.c0[j], c.cs[j], qj, O.ZERO, O.ZERO))
    return out


def _chain(arm: Arm, a: list[Any], j: int, marks: tuple[int, ...], ops: O.Ops) -> Any:
    """W_0 A_1 … A_j with Q_k inserted before A_k for every k in ``marks``."""
    c = constants(arm, ops)
    x = c.base
    for t in range(j + 1):
        factor = a[t]
        for _ in range(marks.count(t)):
            factor = ops.mul(c.q[t], factor)
        x = ops.mul(x, factor)
    return x


def _term(u_a: Any, jj: Any, u_i: Any, ops: O.Ops, triple: bool) -> Any:
    x = ops.mul(u_a, jj)
    if triple:
        return ops.trace(ops.mul(x, ops.transpose(u_i)), ops.const(np.eye(4), known=False))
    return ops.trace(x, u_i)


def torques(arm: Arm, q: Any, qd: Any, qdd: Any, *, ops: O.Ops = O.NUMPY,
            locked: Iterable[int] = (), triple_products: bool = False) -> Any:
    """Joint forces τ (..., n) in N·m (N for prismatic joints) by Uicker/Kahn;
    q, q̇, q̈ of shape (..., n) (numpy) or SX columns (casadi). ``locked``
    joints (0-based) have q̇ = q̈ = 0 (zero flags: their terms are skipped) and
    NaN force (held by the brake), as in ``recurrence.torques``."""
    if ops is O.NUMPY or isinstance(ops, Counting):
        for name, value in (("q", q), ("qd", qd), ("qdd", qdd)):
            arm.check_q(value, name)
    n, c = arm.dof, constants(arm, ops)
    lock = locked_set(arm, locked)
    a = _transforms(arm, q, ops)

    def comp(x: Any, k: int) -> Any:
        if k in lock:
            return O.ZERO
        return x[..., k] if isinstance(x, np.ndarray) else x[k]

    chains: dict[tuple[int, tuple[int, ...]], Any] = {}

    def u(j: int, *marks: int) -> Any:  # U_jk or U_jkm, formed once, from scratch
        key = (j, marks)
        if key not in chains:
            chains[key] = _chain(arm, a, j, marks, ops)
        return chains[key]

    out: list[Any] = []
    for i in range(n):
        if i in lock:
            out.append(float("nan"))
            continue
        f = O.ZERO
        for j in range(i, n):
            for k in range(j + 1):
                if comp(qdd, k) is not O.ZERO:
                    t = _term(u(j, k), c.j[j], u(j, i), ops, triple_products)
                    f = ops.sadd(f, ops.smul(t, comp(qdd, k)))
                for m in range(j + 1):
                    if comp(qd, k) is O.ZERO or comp(qd, m) is O.ZERO:
                        continue
                    t = _term(u(j, k, m), c.j[j], u(j, i), ops, triple_products)
                    f = ops.sadd(f, ops.smul(ops.smul(t, comp(qd, k)), comp(qd, m)))
            f = ops.ssub(f, ops.trace(u(j, i), c.g[j]))
        out.append(f)
    return collect(ops, out, q)
