"""The few array operations the paper's recurrences need, on three backends.

The recurrence (``recurrence.py``) and Uicker/Kahn (``lagrange.py``) are written
once against an :class:`Ops` object, so the same code runs on

- :data:`NUMPY` — numpy arrays with leading batch axes: matrices ``(..., 4, 4)``,
  scalars ``(...)`` (one state or a batch of states);
- :data:`CASADI` — casadi ``SX`` symbols (to build a ``casadi.Function``);
- ``counting.Counting`` — numpy on one state, tallying every operation
  (see ``counting.py`` for the counting convention);
- ``fixed.FixedOps`` — integers in fixed point (see ``fixed.py``).

Known values (the paper's "zero flag")
    :data:`ZERO` is a matrix or scalar known to be zero, :data:`IDENTITY` a matrix
    known to be the identity. Every operation with them is resolved here, before
    the backend sees it: a product with ZERO is ZERO, a sum with ZERO is the other
    operand, a product with IDENTITY is the other operand. Such operations are
    skipped, hence not counted. Joint locking (zero q̇, q̈) and the first link
    (V_0 = P_0 = L_0 = 0, W_0 = I) use this.

Constants
    Model constants (the joint matrices C0, Cs, Cc, Q, the pseudo-inertias J,
    gravity) enter through :meth:`Ops.const`, which turns an all-zero array into
    ZERO and the identity into IDENTITY (the counting backend also marks signed
    selectors, see ``counting.py``).
"""

from __future__ import annotations

from typing import Any

import numpy as np


class _Known:
    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return self.name


#: A matrix or scalar known to be zero (the paper's zero flag).
ZERO: Any = _Known("ZERO")
#: A 4x4 matrix known to be the identity.
IDENTITY: Any = _Known("IDENTITY")


class Ops:
    """Backend interface. Subclasses implement the underscored primitives;
    the public methods resolve ZERO / IDENTITY first."""

    name = "abstract"

    @property
    def const_key(self) -> tuple[object, ...]:
        """Backends with equal keys represent model constants identically
        (``recurrence.constants`` caches by it)."""
        return (type(self).__name__,)

    # --- primitives (backend) -------------------------------------------
    def _mul(self, a: Any, b: Any) -> Any:
        raise NotImplementedError

    def _add(self, a: Any, b: Any) -> Any:
        return a + b

    def _sub(self, a: Any, b: Any) -> Any:
        return a - b

    def _scale(self, s: Any, a: Any) -> Any:
        raise NotImplementedError

    def _trace(self, a: Any, b: Any) -> Any:
        raise NotImplementedError

    def _smul(self, a: Any, b: Any) -> Any:
        return a * b

    def _eye(self) -> Any:
        return self.const(np.eye(4), known=False)

    def sin(self, x: Any) -> Any:
        raise NotImplementedError

    def cos(self, x: Any) -> Any:
        raise NotImplementedError

    def const(self, m: np.ndarray, known: bool = True) -> Any:
        """A model constant (4x4 array) in this backend (ZERO / IDENTITY if so)."""
        m = np.asarray(m, dtype=float)
        if known and m.shape == (4, 4):
            if not np.any(m):
                return ZERO
            if np.array_equal(m, np.eye(4)):
                return IDENTITY
        return self._const(m)

    def _const(self, m: np.ndarray) -> Any:
        return m

    def scalar(self, x: Any) -> Any:
        """A state scalar (joint value) as this backend holds it."""
        return x

    # --- public operations ------------------------------------------------
    def mul(self, a: Any, b: Any) -> Any:
        """Matrix product a · b."""
        if a is ZERO or b is ZERO:
            return ZERO
        if a is IDENTITY:
            return b
        if b is IDENTITY:
            return a
        return self._mul(a, b)

    def add(self, a: Any, b: Any) -> Any:
        """Sum of two matrices (or two scalars: use sadd for counting)."""
        if a is ZERO:
            return b
        if b is ZERO:
            return a
        return self._add(self._mat(a), self._mat(b))

    def sub(self, a: Any, b: Any) -> Any:
        if b is ZERO:
            return a
        if a is ZERO:
            return self.scale(-1.0, b)
        return self._sub(self._mat(a), self._mat(b))

    def scale(self, s: Any, a: Any) -> Any:
        """Scalar (or batch of scalars) times a matrix."""
        if s is ZERO or a is ZERO:
            return ZERO
        return self._scale(s, self._mat(a))

    def trace(self, a: Any, b: Any) -> Any:
        """tr(a · bᵀ) = Σ a∘b, a scalar (or batch of scalars)."""
        if a is ZERO or b is ZERO:
            return ZERO
        return self._trace(self._mat(a), self._mat(b))

    def smul(self, a: Any, b: Any) -> Any:
        """Scalar product."""
        if a is ZERO or b is ZERO:
            return ZERO
        return self._smul(a, b)

    def sadd(self, a: Any, b: Any) -> Any:
        """Scalar sum."""
        if a is ZERO:
            return b
        if b is ZERO:
            return a
        return self._sadd(a, b)

    def ssub(self, a: Any, b: Any) -> Any:
        if b is ZERO:
            return a
        return self._ssub(ZERO if a is ZERO else a, b)

    def _sadd(self, a: Any, b: Any) -> Any:
        return a + b

    def _ssub(self, a: Any, b: Any) -> Any:
        return (-b) if a is ZERO else a - b

    def transform(self, c0: Any, cs: Any, s: Any, cc: Any, c: Any) -> Any:
        """A = C0 + s·Cs + c·Cc (constants C*, scalars s, c; cc may be ZERO)."""
        out = c0
        for m, x in ((cs, s), (cc, c)):
            if m is not ZERO and x is not ZERO:
                out = self._add(self._mat(out), self._scale(x, self._mat(m))) \
                    if out is not ZERO else self._scale(x, self._mat(m))
        return out

    def _mat(self, a: Any) -> Any:
        if a is IDENTITY:
            return self._eye()
        return a

    def transpose(self, a: Any) -> Any:
        """aᵀ of a matrix (free: an index change)."""
        if a is ZERO or a is IDENTITY:
            return a
        return self._transpose(self._mat(a))

    def _transpose(self, a: Any) -> Any:
        return np.swapaxes(a, -1, -2)


class NumpyOps(Ops):
    """numpy; matrices (..., 4, 4), scalars (...)."""

    name = "numpy"

    def _mul(self, a: Any, b: Any) -> Any:
        return np.matmul(a, b)

    def _scale(self, s: Any, a: Any) -> Any:
        return np.multiply(np.asarray(s)[..., None, None], a)

    def _trace(self, a: Any, b: Any) -> Any:
        return np.einsum("...ij,...ij->...", a, b)

    def sin(self, x: Any) -> Any:
        return np.sin(x)

    def cos(self, x: Any) -> Any:
        return np.cos(x)


class CasadiOps(Ops):
    """casadi SX: matrices 4x4 SX, scalars 1x1 SX."""

    name = "casadi"

    def __init__(self) -> None:
        import casadi

        self.ca = casadi

    def _mul(self, a: Any, b: Any) -> Any:
        return self.ca.mtimes(a, b)

    def _scale(self, s: Any, a: Any) -> Any:
        return s * a

    def _trace(self, a: Any, b: Any) -> Any:
        return self.ca.dot(a, b)

    def _transpose(self, a: Any) -> Any:
        return a.T

    def _const(self, m: np.ndarray) -> Any:
        dm = self.ca.DM(m)
        return self.ca.SX(self.ca.sparsify(dm))

    def sin(self, x: Any) -> Any:
        return self.ca.sin(x)

    def cos(self, x: Any) -> Any:
        return self.ca.cos(x)


#: Shared stateless backends.
NUMPY = NumpyOps()


def casadi_ops() -> CasadiOps:
    """The casadi backend (imports casadi on first use)."""
    global _CASADI
    if _CASADI is None:
        _CASADI = CasadiOps()
    return _CASADI


_CASADI: CasadiOps | None = None
