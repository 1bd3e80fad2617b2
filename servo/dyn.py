"""The dynamics the controllers evaluate, with an evaluation counter.

Each call of :meth:`Dynamics.torques` or :meth:`Dynamics.terms` is one *full
dynamics evaluation* (the paper's unit of servo-loop cost). The backends are
the code under test: ``"recurrence"`` (:mod:`dynamics.recurrence`, numpy),
``"fixed"`` (:mod:`dynamics.fixed`, fixed-point recurrence) and ``"fast"``
(:mod:`dynamics.fast`, compiled C). The controllers never use the plant's
Pinocchio model.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from dynamics.model import Arm

Backend = Literal["recurrence", "fixed", "fast"]


class _OracleStandIn:  # TEMPORARY until dynamics.recurrence lands: remove.
    @staticmethod
    def torques(arm: Arm, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                locked: Sequence[int] = ()) -> np.ndarray:
        from dynamics import oracle

        qd, qdd = np.array(qd, float), np.array(qdd, float)
        qd[list(locked)] = 0.0
        qdd[list(locked)] = 0.0
        return oracle.for_arm(arm).rnea(q, qd, qdd)

    @staticmethod
    def terms(arm: Arm, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        from dynamics import oracle

        o = oracle.for_arm(arm)
        if np.ndim(q) == 2:
            ds, es = zip(*(( o.crba(a), o.nle(a, b)) for a, b in zip(q, qd, strict=True)),
                         strict=True)
            return np.stack(ds), np.stack(es)
        return o.crba(q), o.nle(q, qd)


def _rec():  # type: ignore[no-untyped-def]
    try:
        from dynamics import recurrence

        return recurrence
    except ImportError:
        return _OracleStandIn


class Dynamics:
    """Counting front end to one backend for one (believed) arm."""

    def __init__(self, arm: Arm, backend: Backend = "recurrence", frac_bits: int = 16) -> None:
        self.arm = arm
        self.backend = backend
        self.frac_bits = frac_bits
        self.evaluations = 0
        self._fast = None
        if backend == "fast":
            from dynamics import fast

            self._fast = fast.Compiled(arm)

    def torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                locked: Sequence[int] = ()) -> np.ndarray:
        """Joint forces (n,) for one state (N·m or N); ``locked`` joints are
        treated as still (their velocity and acceleration terms skipped)."""
        self.evaluations += 1
        if self._fast is not None and not locked:
            return np.asarray(self._fast.torques(q, qd, qdd))
        if self.backend == "fixed":
            try:
                from dynamics import fixed
            except ImportError:  # TEMPORARY until dynamics.fixed lands: remove.
                return np.asarray(_rec().torques(self.arm, q, qd, qdd))

            return np.asarray(fixed.torques(self.arm, q, qd, qdd, frac_bits=self.frac_bits))
        return np.asarray(_rec().torques(self.arm, q, qd, qdd, locked=tuple(locked)))

    def torques_batch(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Joint forces (B, n) at B states (offline precomputation; counts B)."""
        q = np.atleast_2d(q)
        self.evaluations += q.shape[0]
        rec = _rec()
        if rec is _OracleStandIn:
            return np.stack([rec.torques(self.arm, a, b, c) for a, b, c in zip(q, qd, qdd,
                                                                               strict=True)])
        return np.asarray(rec.torques(self.arm, q, qd, qdd))

    def terms(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Paul's split F = D q̈ + E at one state: D (n, n), E (n,)."""
        self.evaluations += 1
        d, e = _rec().terms(self.arm, q, qd)
        return np.asarray(d), np.asarray(e)

    def terms_batch(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """D (B, n, n) and E (B, n) at B states (offline precomputation; counts B)."""
        q = np.atleast_2d(q)
        self.evaluations += q.shape[0]
        d, e = _rec().terms(self.arm, q, np.atleast_2d(qd))
        return np.asarray(d).reshape(q.shape[0], self.arm.dof, self.arm.dof), \
            np.asarray(e).reshape(q.shape[0], self.arm.dof)

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Gravity torques (n,): the recurrence at rest (one evaluation)."""
        zero = np.zeros(self.arm.dof)
        return self.torques(q, zero, zero)
