"""Fixed-point evaluation of the recurrence (the paper: "in fixed point a
further factor").

Format: every quantity (joint values, sin/cos, the matrices A, W, U, V, P, L,
the constants J and G, the forces) is a signed 64-bit integer x·2^f with
``frac_bits = f`` fraction bits (Q47.16 by default: 16 fraction bits, one
scale for all quantities). Each product (matrix entry, scaling, trace term) is
formed exactly in 64 bits and rounded back by an arithmetic shift of f bits
(round half up). Sums are exact. sin and cos are evaluated in floating point
and rounded to f bits — the model of a table look-up. The same recurrence code
as ``recurrence.py`` runs on :class:`FixedOps`.

Range: a product of two entries must stay below 2^63, i.e. |a|·|b|·4 < 2^(63−2f);
each product is checked and :class:`~dynamics.errors.InvalidRequest` is raised on
overflow (with f = 16 the bound is |a|·|b| < 2^29).

Accuracy (Puma 560, 2000 random states, ``benchmarks/bench_dynamics.py``; the
pseudo-inertias of the wrist links are ~1e-4 kg·m², so the absolute resolution
2^-f of J, not the arithmetic, dominates), measured by :func:`error_stats`:

==========  ==============  ==============  ======================
frac_bits   max |Δτ| N·m    rms N·m         max |Δτ| / max_effort
==========  ==============  ==============  ======================
12          0.078           0.010           4.2e-4
16          0.0050          0.00074         2.7e-5
20          0.00020         0.000033        1.3e-6
24          0.000016        0.0000023       9.7e-8
==========  ==============  ==============  ======================

(Stanford arm, 16 bits: 0.026 N·m max, 3.2e-5 of the effort limit.) Each extra
4 bits gains a factor ~16, as expected of rounding errors of size 2^-f.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np

from dynamics import ops as O
from dynamics import recurrence
from dynamics.errors import InvalidRequest
from dynamics.model import Arm


class FixedOps(O.Ops):
    """Integer backend with ``frac_bits`` fraction bits; arrays of int64 with
    leading batch axes, like the numpy backend."""

    name = "fixed"

    def __init__(self, frac_bits: int = 16) -> None:
        if not 1 <= frac_bits <= 28:
            raise InvalidRequest(f"frac_bits must be in 1..28, got {frac_bits}",
                                 pointer="/frac_bits", value=frac_bits)
        self.f = frac_bits
        self.one = 1 << frac_bits
        self.half = 1 << (frac_bits - 1)
        self.limit = 2.0 ** (61 - frac_bits)

    @property
    def const_key(self) -> tuple[object, ...]:
        return ("fixed", self.f)

    def quantize(self, x: Any) -> np.ndarray:
        return np.rint(np.asarray(x, dtype=float) * self.one).astype(np.int64)

    def value(self, x: Any) -> np.ndarray:
        return np.asarray(x, dtype=float) / self.one

    def _round(self, x: np.ndarray) -> np.ndarray:
        return (x + self.half) >> self.f

    def _guard(self, a: np.ndarray, b: np.ndarray) -> None:
        big = float(np.max(np.abs(a))) * float(np.max(np.abs(b))) / self.one
        if big * 4 >= self.limit:
            raise InvalidRequest(f"fixed-point overflow with {self.f} fraction bits "
                                 "(use fewer)", pointer="/frac_bits", frac_bits=self.f)

    def _lift(self, x: Any) -> Any:
        return self.quantize(x) if isinstance(x, float) else x

    def _const(self, m: np.ndarray) -> Any:
        return self.quantize(m)

    def scalar(self, x: Any) -> Any:
        return self.quantize(x)

    def _mul(self, a: Any, b: Any) -> Any:
        self._guard(a, b)
        return self._round(np.matmul(a, b))

    def _scale(self, s: Any, a: Any) -> Any:
        s = np.asarray(self._lift(s))
        self._guard(s, a)
        return self._round(s[..., None, None] * a)

    def _trace(self, a: Any, b: Any) -> Any:
        self._guard(a, b)
        return self._round(np.sum(a * b, axis=(-1, -2)))

    def _smul(self, a: Any, b: Any) -> Any:
        a, b = np.asarray(self._lift(a)), np.asarray(self._lift(b))
        self._guard(a, b)
        return self._round(a * b)

    def sin(self, x: Any) -> Any:
        return self.quantize(np.sin(self.value(x)))

    def cos(self, x: Any) -> Any:
        return self.quantize(np.cos(self.value(x)))


@cache
def fixed_ops(frac_bits: int = 16) -> FixedOps:
    """A shared :class:`FixedOps` per format (so model constants are cached)."""
    return FixedOps(frac_bits)


def torques(arm: Arm, q: Any, qd: Any, qdd: Any, frac_bits: int = 16) -> np.ndarray:
    """Joint forces τ (..., n) (N·m / N, as float64) evaluated in fixed point
    with ``frac_bits`` fraction bits, for states (..., n)."""
    q, qd, qdd = (arm.check_q(x, f) for x, f in ((q, "q"), (qd, "qd"), (qdd, "qdd")))
    ops = fixed_ops(int(frac_bits))
    sw = recurrence.sweep(arm, q, qd, qdd, ops)
    m = [ops.add(sw.p[j], sw.lacc[j]) for j in range(arm.dof)]
    forces = recurrence.forces(arm, sw, m, ops, frozenset())
    shape = np.broadcast_shapes(q.shape, qd.shape, qdd.shape)[:-1]
    return np.stack([np.zeros(shape) if x is O.ZERO else np.broadcast_to(ops.value(x), shape)
                     for x in forces], axis=-1)


def error_stats(arm: Arm, frac_bits: int = 16, count: int = 2000,
                seed: int = 0) -> dict[str, float]:
    """Fixed vs float64 recurrence over ``count`` random states (q in the box
    clipped to ±π, |q̇| ≤ max_velocity, |q̈| ≤ max_acceleration): max and rms
    absolute error (N·m) and the max error relative to each joint's effort limit."""
    rng = np.random.default_rng(seed)
    lo, hi = np.clip(arm.min_position, -np.pi, np.pi), np.clip(arm.max_position, -np.pi, np.pi)
    q = rng.uniform(lo, hi, (count, arm.dof))
    qd = rng.uniform(-1, 1, (count, arm.dof)) * arm.max_velocity
    qdd = rng.uniform(-1, 1, (count, arm.dof)) * arm.max_acceleration
    err = torques(arm, q, qd, qdd, frac_bits) - recurrence.torques(arm, q, qd, qdd)
    return {"frac_bits": float(frac_bits), "max_abs": float(np.max(np.abs(err))),
            "rms": float(np.sqrt(np.mean(err ** 2))),
            "max_rel_effort": float(np.max(np.abs(err) / arm.max_effort))}
