"""The counting backend: numpy on one state, tallying every operation.

:class:`Counting` runs the recurrence or Uicker/Kahn's form exactly as the numpy
backend does and tallies each operation in ``tally``; ``opcount.py`` reads the
tallies, so the counts come from running the code, never from a formula.
Operations resolved by ZERO / IDENTITY (``ops.py``) never reach it.

Shuffles
    A model constant (``Ops.const``) whose entries are 0 or ±1 with at most one
    nonzero per row and per column (a signed selector, e.g. the paper's Q for
    every DH joint) becomes a :class:`Shuffle`:
    a product with it moves and negates entries and costs no arithmetic. It is
    tallied under ``shuffles``, not ``matrix_products``, unless
    ``Counting(shuffle_as_product=True)``.

Counting convention (dense 4x4, no structure exploited; scalar tallies include
the work inside the matrix operations):

=====================  =========================  ======  ======
operation              tallied as                 mults   adds
=====================  =========================  ======  ======
4x4 · 4x4              matrix_products            64      48
4x4 + 4x4 (or −)       matrix_sums                0       16
scalar · 4x4           matrix_scalings            16      0
tr(A Bᵀ)               traces                     16      15
scalar · scalar        scalar_multiplications     1       0
scalar ± scalar        scalar_additions           0       1
sin, cos               trig                       0       0
A(q) = C0+sC s+cC c    transforms                 nnz     overlaps
selector · 4x4         shuffles                   0       0
=====================  =========================  ======  ======
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from dynamics.ops import ZERO, NumpyOps


class Shuffle:
    """A constant signed-selector matrix (counting backend only)."""

    def __init__(self, m: np.ndarray) -> None:
        self.m = m


def is_selector(m: np.ndarray, tol: float = 1e-12) -> bool:
    """Entries in {0, ±1} (to ``tol``), at most one nonzero per row and column."""
    r = np.round(m)
    if not np.allclose(m, r, rtol=0.0, atol=tol) or np.any(np.abs(r) > 1):
        return False
    nz = r != 0
    return bool(np.all(nz.sum(axis=0) <= 1) and np.all(nz.sum(axis=1) <= 1))


class Counting(NumpyOps):
    """numpy on one state, tallying every operation in ``self.tally`` (see the
    module docstring for the convention)."""

    name = "counting"

    def __init__(self, shuffle_as_product: bool = False) -> None:
        self.tally: Counter[str] = Counter()
        self.shuffle_as_product = shuffle_as_product

    def _count(self, kind: str, mults: int = 0, adds: int = 0) -> None:
        self.tally[kind] += 1
        self.tally["scalar_multiplications"] += mults
        self.tally["scalar_additions"] += adds

    def _const(self, m: np.ndarray) -> Any:
        return Shuffle(m) if m.shape == (4, 4) and is_selector(m) else m

    def _mat(self, a: Any) -> Any:
        a = super()._mat(a)
        return a.m if isinstance(a, Shuffle) else a

    def _mul(self, a: Any, b: Any) -> Any:
        if isinstance(a, Shuffle) or isinstance(b, Shuffle):
            if self.shuffle_as_product:
                self._count("matrix_products", 64, 48)
            else:
                self.tally["shuffles"] += 1
        else:
            self._count("matrix_products", 64, 48)
        return np.matmul(self._mat(a), self._mat(b))

    def _add(self, a: Any, b: Any) -> Any:
        self._count("matrix_sums", 0, 16)
        return a + b

    def _sub(self, a: Any, b: Any) -> Any:
        self._count("matrix_sums", 0, 16)
        return a - b

    def _scale(self, s: Any, a: Any) -> Any:
        self._count("matrix_scalings", 16, 0)
        return s * a

    def _trace(self, a: Any, b: Any) -> Any:
        self._count("traces", 16, 15)
        return float(np.sum(a * b))

    def _smul(self, a: Any, b: Any) -> Any:
        self._count("scalar_multiplications_only", 1, 0)
        return a * b

    def _sadd(self, a: Any, b: Any) -> Any:
        self._count("scalar_additions_only", 0, 1)
        return a + b

    def _ssub(self, a: Any, b: Any) -> Any:
        self._count("scalar_additions_only", 0, 1)
        return (-b) if a is ZERO else a - b

    def sin(self, x: Any) -> Any:
        self.tally["trig"] += 1
        return np.sin(x)

    def cos(self, x: Any) -> Any:
        self.tally["trig"] += 1
        return np.cos(x)

    def transform(self, c0: Any, cs: Any, s: Any, cc: Any, c: Any) -> Any:
        mats = [self._mat(m) for m in (c0, cs, cc) if m is not ZERO]
        nz = sum((m != 0).astype(int) for m in mats)
        mults = sum(int(np.count_nonzero(self._mat(m))) for m in (cs, cc) if m is not ZERO)
        self.tally["transforms"] += 1
        self.tally["scalar_multiplications"] += mults
        self.tally["scalar_additions"] += int(np.sum(np.maximum(nz - 1, 0)))
        out = self._mat(c0) if c0 is not ZERO else np.zeros((4, 4))
        for m, x in ((cs, s), (cc, c)):
            if m is not ZERO and x is not ZERO:
                out = out + x * self._mat(m)
        return out
