"""Joint forces along a plan, for the checks: the paper's recurrence (compiled,
``dynamics.fast``) at evenly spaced fractions of every segment, and the largest
|tau| / effort with a bound for what lies between the samples.

On a segment of constant acceleration tau(t) is smooth; on samples h apart the
piecewise-linear interpolant misses its maximum by at most h²/8 max|tau''|, and
|tau''| h² is estimated by the largest second difference of the samples. The
checked ratio adds that bound (a margin of ~1e-6 relative at 33 samples on the
built-in arms' plans).

Units: N·m (revolute) or N (prismatic); states by exact integration.
"""

from __future__ import annotations

import numpy as np

from dynamics import fast
from dynamics.model import Arm
from planners.checks import fast as kernels
from planners.motion import Plan

#: Where the comparison's peak torques are read (fractions of each segment).
TORQUE_FRACTIONS = (0.0, 0.25, 0.5, 0.75, 1.0)
#: Samples per segment of the verifier's dense check (with torque limits), and of
#: its informational ratio (without).
DENSE = 33
SPARSE = 5
_FRACTIONS = {k: np.linspace(0.0, 1.0, k) for k in (DENSE, SPARSE)}


def states_at(plan: Plan, fractions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, qd, qdd), each (S * F, n) C-contiguous, at ``fractions`` (F,) of every
    segment's duration (segment-major), each with that segment's q̈."""
    tau = plan.durations[:, None] * np.asarray(fractions, float)[None, :]  # (S, F)
    t = tau[..., None]
    q = plan.q[:, None, :] + plan.qd[:, None, :] * t + 0.5 * plan.qdd[:, None, :] * t * t
    qd = plan.qd[:, None, :] + plan.qdd[:, None, :] * t
    qdd = np.broadcast_to(plan.qdd[:, None, :], q.shape)
    n = plan.dof
    return tuple(np.ascontiguousarray(a.reshape(-1, n), dtype=float)  # type: ignore[return-value]
                 for a in (q, qd, qdd))


def sampled_torques(arm: Arm, plan: Plan,
                    fractions: tuple[float, ...] = TORQUE_FRACTIONS) -> np.ndarray:
    """Joint forces τ (S * F, n) at ``fractions`` of every segment's duration."""
    return np.asarray(fast.compiled(arm).torques(*states_at(plan, np.asarray(fractions))))


def _fractions(samples: int) -> np.ndarray:
    """``np.linspace(0, 1, samples)`` (cached for the verifier's two counts)."""
    f = _FRACTIONS.get(samples)
    return np.linspace(0.0, 1.0, samples) if f is None else f


def peak_ratio(arm: Arm, plan: Plan, effort: np.ndarray, samples: int = DENSE) -> np.ndarray:
    """Per joint (n,): the largest (|tau| + the bound between samples) / effort
    over ``samples`` evenly spaced points of every segment (ends included): the
    states and the ratio compiled (``checks.fast``), the torques one C call."""
    c = np.ascontiguousarray
    block, address = kernels.sample_states(c(plan.durations, dtype=float),
                                           c(plan.q, dtype=float), c(plan.qd, dtype=float),
                                           c(plan.qdd, dtype=float), _fractions(samples))
    compiled = fast.compiled(arm)
    if not compiled.torques_at(block.shape[1], address):
        block[3] = compiled.torques(block[0], block[1], block[2])
    return np.asarray(kernels.peak_ratio(block[3], samples, c(effort, dtype=float)))
