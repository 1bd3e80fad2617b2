"""Torque error against the exact recurrence, for the benchmark and the report.

:func:`audited` records, at every tick, the state a controller's
:meth:`~servo.controllers.Controller.forces` saw and the forces it returned;
:func:`torque_error` evaluates the exact recurrence (compiled,
:mod:`dynamics.fast`, not counted as the controller's evaluations) at those
same states: the error of the controller's *method*, separate from its
tracking. Controllers that bypass ``forces`` (PD + gravity, open loop) record
nothing: their torque is not an approximation of the computed torque.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics import fast
from servo.controllers import Controller


class Recorder:
    """The (q, q̇, q̈, τ) of each ``forces`` call, (m, n) arrays once stacked."""

    def __init__(self) -> None:
        self.rows: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        q, qd, qdd, tau = (np.array(x) for x in zip(*self.rows, strict=True))
        return q, qd, qdd, tau


def audited(controller: Controller) -> Recorder:
    """Wrap ``controller.forces`` (this instance only) to record its calls."""
    rec = Recorder()
    inner = controller.forces

    def forces(k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        tau = inner(k, q, qd, qdd)
        rec.rows.append((q.copy(), qd.copy(), qdd.copy(), np.asarray(tau, float).copy()))
        return tau

    controller.forces = forces  # type: ignore[method-assign]
    return rec


def torque_error(controller: Controller, rec: Recorder) -> dict[str, Any]:
    """Max and rms |τ − τ_exact| per joint (N·m or N) over the recorded ticks,
    and the max relative to each joint's effort limit; empty when nothing was
    recorded. Locked joints (NaN, held by the brake) are left out."""
    if not rec.rows:
        return {}
    q, qd, qdd, tau = rec.arrays()
    exact = fast.compiled(controller.arm).torques(q, qd, qdd)
    err = np.abs(np.where(np.isnan(tau), 0.0, tau - exact))
    return {"torque_error_max": err.max(axis=0).tolist(),
            "torque_error_rms": np.sqrt(np.mean(err * err, axis=0)).tolist(),
            "torque_error_rel_effort": float(np.max(err / controller.arm.max_effort))}
