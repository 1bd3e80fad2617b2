"""The numpy statement of the verifier's torque check (``planners.checks.torque``
before its sampling and peak ratio were compiled, ``planners.checks.fast``), kept
as the test oracle: the largest (|tau| + the h²/8 bound) / effort per joint. The
torques are the compiled C recurrence's (``dynamics.fast``, ``Compiled.torques``)
at the sample states of ``torque.states_at`` (numpy). The kinematic checks' numpy
statement is the verifier's own (``verify._verify_numpy``, which words failures)."""

from __future__ import annotations

import numpy as np

from dynamics import fast
from dynamics.model import Arm
from planners.checks.torque import DENSE, states_at
from planners.motion import Plan


def peak_ratio(arm: Arm, plan: Plan, effort: np.ndarray, samples: int = DENSE) -> np.ndarray:
    """Per joint (n,): the largest (|tau| + the h²/8 bound) / effort."""
    f = np.linspace(0.0, 1.0, samples)
    tau = np.asarray(fast.compiled(arm).torques(*states_at(plan, f)))
    tau = tau.reshape(plan.segment_count, samples, plan.dof)
    bend = (np.abs(tau[:, 2:] - 2.0 * tau[:, 1:-1] + tau[:, :-2]).max(axis=1) / 8.0
            if samples >= 3 else 0.0)
    return np.asarray((np.abs(tau).max(axis=1) + bend).max(axis=0) / effort)
