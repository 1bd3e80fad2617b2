"""The dynamics the controllers evaluate, with an evaluation counter.

Each call of :meth:`Dynamics.torques` or :meth:`Dynamics.terms` is one *full
dynamics evaluation* (the paper's unit of servo-loop cost); a batch of B
states counts B. The backends are the code under test: ``"recurrence"``
(:mod:`dynamics.recurrence`, numpy), ``"fixed"`` (:mod:`dynamics.fixed`, the
fixed-point recurrence) and ``"fast"`` (:mod:`dynamics.fast`, the recurrence
compiled to C), and ``"kernel-float32"`` / ``"kernel-fixed"`` (the exported
servo kernel of :mod:`dynamics.kernel`, through ctypes; where the fixed-point
kernel reports an overflow the compiled float64 recurrence answers instead, and
``overflows`` counts those calls). The controllers never use the plant's
Pinocchio model.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

import numpy as np

from dynamics import fast, fixed, kernel, recurrence
from dynamics.model import Arm

Backend = Literal["recurrence", "fixed", "fast", "kernel-float32", "kernel-fixed"]


class Dynamics:
    """Counting front end to one backend for one (believed) arm."""

    def __init__(self, arm: Arm, backend: Backend = "recurrence", frac_bits: int = 16) -> None:
        self.arm = arm
        self.backend = backend
        self.frac_bits = frac_bits
        self.evaluations = 0
        self.overflows = 0
        self._fast: Any = fast.compiled(arm) if backend.startswith(("fast", "kernel")) else None
        self._kernel: Any = (kernel.Kernel(arm, backend.removeprefix("kernel-"))
                             if backend.startswith("kernel") else None)

    def torques(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                locked: Sequence[int] = ()) -> np.ndarray:
        """Joint forces (n,) for one state (N·m or N). ``locked`` joints are
        still (q̇ = q̈ = 0) and held by their brakes: NaN in the result."""
        self.evaluations += 1
        if self._kernel is not None and not locked:
            rc, tau = self._kernel.torques(q, qd, qdd)
            if rc == 0:
                return tau
            self.overflows += 1
        if self._fast is not None and not locked:
            return self._fast.torques(q, qd, qdd)
        if self.backend == "fixed":
            return np.asarray(fixed.torques(self.arm, q, qd, qdd, frac_bits=self.frac_bits))
        return np.asarray(recurrence.torques(self.arm, q, qd, qdd, locked=tuple(locked)))

    def torques_batch(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Joint forces (B, n) at B states (offline precomputation)."""
        q = np.atleast_2d(q)
        self.evaluations += q.shape[0]
        if self._fast is not None:
            return self._fast.torques(q, qd, qdd)
        return np.asarray(recurrence.torques(self.arm, q, qd, qdd))

    def terms(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Paul's split F = D q̈ + E at one state: D (n, n), E (n,)."""
        self.evaluations += 1
        if self._fast is not None:
            return self._fast.terms(q, qd)
        d, e = recurrence.terms(self.arm, q, qd)
        return np.asarray(d), np.asarray(e)

    def terms_batch(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """D (B, n, n) and E (B, n) at B states (offline precomputation)."""
        q = np.atleast_2d(q)
        self.evaluations += q.shape[0]
        if self._fast is not None:
            return self._fast.terms(q, np.atleast_2d(qd))
        d, e = recurrence.terms(self.arm, q, np.atleast_2d(qd))
        return np.asarray(d), np.asarray(e)

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Gravity torques (n,): the recurrence at rest (one evaluation)."""
        zero = np.zeros(self.arm.dof)
        return self.torques(q, zero, zero)

