"""Joint forces along a plan: the recurrence evaluated at fractions of every segment.

Units: N·m (revolute) or N (prismatic); states by exact integration of each segment.
"""

from __future__ import annotations

import numpy as np

from dynamics import recurrence
from dynamics.model import Arm
from planners.motion import Plan

#: Where torques are checked on each segment by the comparison (fractions of its
#: duration): quarter points, so that a method constraining only ends and middles is
#: still tested between.
TORQUE_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)


def states_at(plan: Plan, fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, qdd), each (S * F, n), at ``fractions`` (F,) of every segment's
    duration (segment-major), each with that segment's q̈."""
    tau = plan.durations[:, None] * np.asarray(fractions, float)[None, :]  # (S, F)
    t = tau[..., None]
    q = plan.q[:, None, :] + plan.qd[:, None, :] * t + 0.5 * plan.qdd[:, None, :] * t * t
    qd = plan.qd[:, None, :] + plan.qdd[:, None, :] * t
    qdd = np.broadcast_to(plan.qdd[:, None, :], q.shape)
    n = plan.dof
    return q.reshape(-1, n), qd.reshape(-1, n), qdd.reshape(-1, n)


def sampled_torques(arm: Arm, plan: Plan,
                    fractions: tuple[float, ...] = TORQUE_FRACTIONS) -> np.ndarray:
    """Joint forces τ (S * F, n) (the paper's recurrence, one batched call) at
    ``fractions`` of every segment's duration, each with that segment's q̈."""
    return np.asarray(recurrence.torques(arm, *states_at(plan, np.asarray(fractions))))


def torque_violation(arm: Arm, plan: Plan, effort: np.ndarray) -> float:
    """Largest relative excess max(0, |τ|/effort - 1) at ``TORQUE_FRACTIONS`` of
    every segment (``effort`` (n,)); 0 within the limits."""
    tau = sampled_torques(arm, plan)
    return float(max(0.0, np.max(np.abs(tau) / effort) - 1.0))
