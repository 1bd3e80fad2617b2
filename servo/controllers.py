"""The paper's ways of computing the servo torques: one small class each.

Every controller has the interface ``torque(t, q, qd) -> tau`` ((n,) arrays,
SI units) and tracks a :class:`~servo.reference.Reference` with the same
error feedback: the commanded acceleration is

    q̈_cmd = q̈_plan + Kv (q̇_plan − q̇) + Kp (q_plan − q)

(critically damped, natural frequency ``omega`` rad/s by default). They differ
only in how the joint forces for q̈_cmd are obtained.

Zero-order-hold compensation: the torque is held for a whole control period,
so the state-dependent forces are evaluated at the predicted *mid-period*
state (q + q̇·dt/2 + q̈_cmd·dt²/8, q̇ + q̈_cmd·dt/2) rather than at the sampled
one. Evaluating at the sample leaves an acceleration bias of about
½·dt·dF/dt / D (gravity and velocity terms change during the period) — on the
Puma 560 ~4e-5 rad of tracking error at 1 kHz with these gains; at mid-period
the bias is second order in dt. The classes that
precompute along the plan (Paul, open loop, predictor–corrector, path-length
extrapolation) are in :mod:`servo.approximate`.

``evaluations`` counts full dynamics evaluations made inside the servo loop;
``precomputed`` counts those made beforehand from the plan.

Backend: every controller evaluates the recurrence compiled to C
(:mod:`dynamics.fast`, ``backend="fast"``; it falls back to the numpy recurrence,
with a warning, where no C compiler is found) except the named references
:class:`ExactInterpreted` (the numpy recurrence) and :class:`FixedPoint`.
The joint-locking controller's locked evaluations use the numpy recurrence
(the compiled code has no zero flags).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from dynamics.model import Arm
from servo import jit
from servo.dyn import Backend, Dynamics
from servo.reference import Reference

#: The wrist ("hand") joints the joint-locking controller may lock: the last three.
HAND_JOINTS = 3
STILL = 1e-12


@dataclass(frozen=True)
class Gains:
    """Acceleration-feedback gains (n,): Kp in 1/s², Kv in 1/s."""

    kp: np.ndarray
    kv: np.ndarray

    @staticmethod
    def critical(n: int, omega: float = 25.0) -> Gains:
        return Gains(np.full(n, omega * omega), np.full(n, 2.0 * omega))


class Controller:
    """Base: error feedback and bookkeeping. Subclasses define :meth:`forces`."""

    name: ClassVar[str] = ""
    #: Whether the plan should carry Paul's D/E (request ``options.dynamics``).
    needs_dynamics: ClassVar[bool] = False
    #: Whether it takes a stored typical trajectory (``typical=``, servo.typical).
    needs_typical: ClassVar[bool] = False

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fast") -> None:
        self.arm = arm
        self.ref = ref
        self.gains = gains or Gains.critical(arm.dof)
        self.dyn = Dynamics(arm, backend)
        self.precomputed = 0
        self.prepare()
        self._offline = self.dyn.evaluations

    def prepare(self) -> None:
        """Offline work from the plan (counted in ``precomputed``)."""

    @property
    def evaluations(self) -> int:
        """Full dynamics evaluations made inside the loop so far."""
        return self.dyn.evaluations - self._offline

    def command(self, k: int, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """q̈_cmd (n,) at tick k for the measured state."""
        r = self.ref
        return r.qdd[k] + self.gains.kv * (r.qd[k] - qd) + self.gains.kp * (r.q[k] - q)

    def torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Joint forces (n,) to apply from time ``t`` for the measured (q, qd):
        :meth:`forces` at the predicted mid-period state for q̈_cmd (one compiled
        kernel, :func:`_mid_period`, equal to :meth:`mid_period` bit for bit)."""
        k = self.ref.tick(t)
        r, g = self.ref, self.gains
        out = np.empty((3, len(q)))
        jit.compiled(_mid_period)(r.q, r.qd, r.qdd, k, g.kp, g.kv, q, qd,
                                  0.5 * self.ref.dt, out)
        return self.forces(k, out[0], out[1], out[2])

    def mid_period(self, k: int, q: np.ndarray, qd: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, q̇) predicted at mid-period for q̈_cmd, and q̈_cmd (numpy reference)."""
        qdd = self.command(k, q, qd)
        h = 0.5 * self.ref.dt
        return q + h * qd + 0.5 * h * h * qdd, qd + h * qdd, qdd

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class Exact(Controller):
    """Computed torque with the full recurrence at every control step, compiled
    to C (:mod:`dynamics.fast`): the default controller."""

    name = "exact"
    locked_default: Sequence[int] = ()

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        return self.dyn.torques(q, qd, qdd)


class ExactInterpreted(Exact):
    """The reference: the exact controller on the interpreted numpy recurrence
    (:mod:`dynamics.recurrence`), ~25x slower than :class:`Exact`, same torques
    to rounding."""

    name = "exact-interpreted"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "recurrence") -> None:
        super().__init__(arm, ref, gains=gains, backend=backend)


class FixedPoint(Exact):
    """The exact controller on the fixed-point recurrence (:mod:`dynamics.fixed`)
    with ``frac_bits`` fraction bits (16: the wrist's J, ~1e-4 kg·m², is then
    resolved to only ~15 %, which shows in the wrist's tracking)."""

    name = "fixed-point"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fixed", frac_bits: int = 16) -> None:
        self.frac_bits = frac_bits
        super().__init__(arm, ref, gains=gains, backend=backend)

    def prepare(self) -> None:
        self.dyn.frac_bits = self.frac_bits


class KernelFixed(Exact):
    """The exact controller on the exported fixed-point C kernel
    (:mod:`dynamics.kernel`: int32 values, per-quantity Q formats); a call that
    overflows is answered by the float64 recurrence (``overflows`` counts them)."""

    name = "kernel-fixed"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "kernel-fixed") -> None:
        super().__init__(arm, ref, gains=gains, backend=backend)

    @property
    def overflows(self) -> int:
        return self.dyn.overflows


class KernelFloat32(KernelFixed):
    """The exact controller on the exported float32 C kernel."""

    name = "kernel-float32"

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "kernel-float32") -> None:
        super().__init__(arm, ref, gains=gains, backend=backend)


class Linearised(Controller):
    """The linearised equations: the recurrence with q̇ = 0, which drops the
    interaction of angular momenta (Coriolis and centrifugal terms)."""

    name = "linearised"

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        return self.dyn.torques(q, np.zeros_like(qd), qdd)


def _mid_period(q_ref: np.ndarray, qd_ref: np.ndarray, qdd_ref: np.ndarray, k: int,
                kp: np.ndarray, kv: np.ndarray, q: np.ndarray, qd: np.ndarray, h: float,
                out: np.ndarray) -> None:
    """out = (q, q̇ at mid-period, q̈_cmd) (3, n): :meth:`Controller.mid_period`
    elementwise, the same operations in the same order."""
    c = 0.5 * h * h
    for i in range(q.shape[0]):
        qdd = qdd_ref[k, i] + kv[i] * (qd_ref[k, i] - qd[i]) + kp[i] * (q_ref[k, i] - q[i])
        out[0, i] = q[i] + h * qd[i] + c * qdd
        out[1, i] = qd[i] + h * qdd
        out[2, i] = qdd


class PDGravity(Controller):
    """Ignore the equations: independent-joint PD with gravity compensation.
    Each joint gets the torque gains ``diag(D(q_start))·(Kp, Kv)`` (D from one
    offline evaluation) and no acceleration feed-forward; gravity g(q) is the
    recurrence at rest (one evaluation per step)."""

    name = "pd-gravity"

    def prepare(self) -> None:
        d, _ = self.dyn.terms(self.ref.q[0], np.zeros(self.arm.dof))
        self.precomputed = 1
        self.inertia = np.diag(d).copy()

    def torque(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        k = self.ref.tick(t)
        r, g = self.ref, self.gains
        fb = self.inertia * (g.kp * (r.q[k] - q) + g.kv * (r.qd[k] - qd))
        return self.dyn.gravity(q + 0.5 * r.dt * qd) + fb


class JointLocking(Controller):
    """The exact controller with the hand joints locked (the recurrence's zero
    flags) on the segments where the plan keeps them still."""

    name = "joint-locking"

    def prepare(self) -> None:
        n = self.arm.dof
        hand = range(max(n - HAND_JOINTS, 0), n)
        locks: list[tuple[int, ...]] = []
        for s in self.ref.plan.segments:
            locks.append(tuple(j for j in hand
                               if abs(s.qd[j]) <= STILL and abs(s.qdd[j]) <= STILL))
        locks.append(tuple(hand))  # the final hold: everything still
        self.locks = locks
        self.locked_ticks = 0

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        locked = self.locks[int(self.ref.segment[k])]
        if locked:
            self.locked_ticks += 1
        return self.dyn.torques(q, qd, qdd, locked=locked)
