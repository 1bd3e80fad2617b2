"""The simulated arm: an independent plant the controllers are measured on.

Forward dynamics come from Pinocchio through :mod:`dynamics.oracle` (built
from the arm's parameters, sharing no code with the recurrences under test),
integrated by classical RK4 (:mod:`servo.rk4`) with ``substeps`` fixed steps per control period
(2 by default: 2 kHz under a 1 kHz servo; measured on a 4.5 s Puma 560 plan
under the exact controller, RK4 at 2 kHz and at 20 kHz agree to 1e-13 rad,
and even 1 kHz to 2e-12 rad, since the held torque makes each period smooth).
The torque is held constant over the control period (zero-order hold), as a
real servo's DAC holds it.

Options (all off by default, so that the default plant is the perfect model):

- ``drive``: motor inertia and friction from each ``Joint.drive``, reflected to
  the joint side: armature G²·Jm, viscous G²·B, Coulomb |G|·Tc(±);
- ``saturate``: actuator torques clipped to ``arm.max_effort``;
- ``encoder``: position quantization (rad or m per count) and Gaussian noise on
  the measured position and velocity (seeded);
- ``payload`` from ``payload_time`` on: the true arm becomes
  ``arm.with_payload(body)`` (the controller is not told);
- ``pushes``: external joint torques over a time window (a disturbance).

Brakes: a NaN entry in the commanded torque engages that joint's brake for the
control period (the recurrence's locked joints report NaN, "held by the
brake"): the joint's velocity is set to zero and it stays still, the other
joints moving under the constrained dynamics M_ff q̈_f = τ_f − E_f.

State arrays are (n,), SI units (rad or m, /s; N·m or N; s).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from dynamics import oracle
from dynamics.errors import InvalidRequest
from dynamics.model import Arm, Body
from servo import rk4


@dataclass(frozen=True)
class Push:
    """An external joint torque ``tau`` (n,) applied on [t, t + duration)."""

    t: float
    duration: float
    tau: np.ndarray


@dataclass(frozen=True)
class Encoder:
    """Measurement model: ``resolution`` (rad or m per count, 0 = exact),
    Gaussian noise of std ``position_noise`` and ``velocity_noise``."""

    resolution: float = 0.0
    position_noise: float = 0.0
    velocity_noise: float = 0.0
    seed: int = 0


@dataclass
class PlantOptions:
    drive: bool = False
    saturate: bool = False
    encoder: Encoder | None = None
    payload: Body | None = None
    payload_time: float = 0.0
    pushes: Sequence[Push] = field(default_factory=tuple)
    substeps: int = 2


class _Model:
    """Forward dynamics of one true arm (with or without the drive terms)."""

    def __init__(self, arm: Arm, drive: bool) -> None:
        self.oracle = oracle.for_arm(arm)
        n = arm.dof
        self.drive = drive
        self.armature = np.zeros(n)
        self.viscous = np.zeros(n)
        self.coulomb_pos = np.zeros(n)
        self.coulomb_neg = np.zeros(n)
        if drive:
            for i, j in enumerate(arm.joints):
                g = j.drive.gear_ratio
                self.armature[i] = g * g * j.drive.motor_inertia
                self.viscous[i] = g * g * j.drive.viscous
                self.coulomb_pos[i] = abs(g) * j.drive.coulomb_positive
                self.coulomb_neg[i] = abs(g) * j.drive.coulomb_negative

    def friction(self, qd: np.ndarray) -> np.ndarray:
        """Joint-side friction torque (n,), opposing the motion."""
        coulomb = np.where(qd > 0, self.coulomb_pos, np.where(qd < 0, self.coulomb_neg, 0.0))
        return -self.viscous * qd - coulomb

    def accelerations(self, tau: np.ndarray, free: np.ndarray | None
                      ) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
        """q̈(q, q̇) for the held ``tau`` (contiguous float64): Pinocchio's ABA
        directly on the usual path (no drive, no brake), else :meth:`accel`."""
        if not self.drive and free is None:
            aba = self.oracle.aba_raw
            return lambda q, qd: aba(q, qd, tau)
        return lambda q, qd: self.accel(q, qd, tau, free)

    def accel(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
              free: np.ndarray | None = None) -> np.ndarray:
        """q̈ (n,); with ``free`` (bool (n,)) the other joints are braked."""
        if not self.drive and free is None:
            return self.oracle.aba(q, qd, tau)
        m = self.oracle.crba(q) + np.diag(self.armature)
        rhs = tau + self.friction(qd) - self.oracle.nle(q, qd)
        if free is None:
            return np.linalg.solve(m, rhs)
        out = np.zeros_like(q)
        out[free] = np.linalg.solve(m[np.ix_(free, free)], rhs[free])
        return out


class Plant:
    """The true arm. ``step(tau, dt)`` advances by one control period with
    ``tau`` held; ``measure()`` returns what the encoders report."""

    def __init__(self, arm: Arm, q0: np.ndarray, qd0: np.ndarray | None = None,
                 options: PlantOptions | None = None) -> None:
        self.arm = arm
        self.options = options or PlantOptions()
        if self.options.substeps < 1:
            raise InvalidRequest("substeps must be >= 1", pointer="/substeps",
                                 value=self.options.substeps)
        self.q = np.array(q0, dtype=float)
        self.qd = np.zeros(arm.dof) if qd0 is None else np.array(qd0, dtype=float)
        self.t = 0.0
        self._nominal = _Model(arm, self.options.drive)
        payload = self.options.payload
        self._loaded = (_Model(arm.with_payload(payload), self.options.drive)
                        if payload is not None else None)
        enc = self.options.encoder
        self._rng = np.random.default_rng(enc.seed if enc else 0)
        self.saturated = np.zeros(arm.dof, dtype=bool)

    def model_at(self, t: float) -> _Model:
        """The true dynamics in force at time ``t`` (payload picked up or not)."""
        if self._loaded is not None and t >= self.options.payload_time:
            return self._loaded
        return self._nominal

    def external(self, t: float) -> np.ndarray | None:
        """Sum of the pushes active at ``t`` (n,), or None."""
        total = None
        for p in self.options.pushes:
            if p.t <= t < p.t + p.duration:
                total = np.asarray(p.tau, float) if total is None else total + p.tau
        return total

    def applied(self, tau: np.ndarray) -> np.ndarray:
        """The torque the actuators deliver (saturated if so configured)."""
        tau = np.asarray(tau, dtype=float)
        if not self.options.saturate:
            self.saturated[:] = False
            return tau
        limit = self.arm.max_effort
        self.saturated = np.abs(tau) > limit
        return np.clip(tau, -limit, limit)

    def step(self, tau: np.ndarray, dt: float) -> None:
        """Advance ``dt`` seconds with the command ``tau`` held (RK4 substeps)."""
        tau = self.applied(tau)
        model = self.model_at(self.t)
        ext = self.external(self.t)
        if ext is not None:
            tau = tau + ext
        h = dt / self.options.substeps
        q, qd = self.q, self.qd
        braked = np.isnan(tau)
        free = None
        if braked.any():
            free = ~braked
            tau = np.where(braked, 0.0, tau)
            qd = np.where(braked, 0.0, qd)
        acc = model.accelerations(np.ascontiguousarray(tau, dtype=float), free)
        q, qd = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(qd, dtype=float)
        for _ in range(self.options.substeps):
            q, qd = rk4.step(acc, q, qd, h)
        self.q, self.qd = q, qd
        self.t += dt

    def measure(self) -> tuple[np.ndarray, np.ndarray]:
        """Measured (q, qd), each (n,): quantized and noisy if so configured."""
        enc = self.options.encoder
        if enc is None:
            return self.q.copy(), self.qd.copy()
        q, qd = self.q.copy(), self.qd.copy()
        if enc.position_noise > 0:
            q += self._rng.normal(0.0, enc.position_noise, q.shape)
        if enc.velocity_noise > 0:
            qd += self._rng.normal(0.0, enc.velocity_noise, qd.shape)
        if enc.resolution > 0:
            q = np.round(q / enc.resolution) * enc.resolution
        return q, qd
