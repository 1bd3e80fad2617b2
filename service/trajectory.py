"""The trajectory view of a stored plan: uniform samples for a servo, shaped like
ROS's JointTrajectory (a header, joint_names, points with positions, velocities,
accelerations, effort, time_from_start).

``effort`` (N·m, N for prismatic joints) is given when the plan carries Paul's
terms (made with ``options.dynamics``): by the recurrence τ(q, q̇, q̈) at every
sample when the plan's robot (with the request's payload) is the one it was made
for (same content hash), else from the stored terms, τ = D q̈ + E with D and E
of the segment's start (exact at segment starts, an approximation between them);
``header.effort`` says which.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from planners.motion import Plan
from service.codec import plan_from_dict

MAX_POINTS = 100_000
CHUNK = 4096  # samples per batched recurrence call (bounds its memory)


def _effort(plan: Plan, arm: Arm | None, t: np.ndarray, q: np.ndarray, qd: np.ndarray,
            qdd: np.ndarray) -> tuple[str | None, np.ndarray | None]:
    """(source, τ (m, n)) at the samples, (None, None) without Paul's terms."""
    terms = plan.terms
    if terms is None:
        return None, None
    if arm is not None:
        from dynamics import recurrence

        # in chunks: the batched recurrence holds (m, n, n, 4, 4) arrays
        tau = np.concatenate([np.asarray(recurrence.torques(arm, q[i:i + CHUNK],
                                                            qd[i:i + CHUNK], qdd[i:i + CHUNK]))
                              for i in range(0, len(q), CHUNK)])
        return "recurrence", tau
    k = plan.trajectory().segment_index(t)
    return "segment_terms", np.einsum("kij,kj->ki", terms.D[k], qdd) + terms.E[k]


def sample(stored: dict[str, Any], method: str, dt: float, arm: Arm | None) -> dict[str, Any]:
    """The trajectory document of ``method``'s plan in the stored answer, every
    ``dt`` s (the end included); ``arm``: the plan's robot with the request's
    payload, if it is still the one the plan was made for (else None).
    InvalidRequest past MAX_POINTS points."""
    plan = plan_from_dict(method, stored["plans"][method])
    if plan.duration / dt > MAX_POINTS:
        raise InvalidRequest(f"dt={dt} gives more than {MAX_POINTS} points (query 'dt')",
                             dt=dt, duration=plan.duration, max_points=MAX_POINTS)
    t, q, qd, qdd = plan.trajectory().sample(dt)
    source, tau = _effort(plan, arm, t, q, qd, qdd)
    pts = [{"positions": q[k].tolist(), "velocities": qd[k].tolist(),
            "accelerations": qdd[k].tolist(),
            "effort": None if tau is None else tau[k].tolist(),
            "time_from_start": float(t[k])} for k in range(len(t))]
    header = {"plan_id": stored["id"], "robot": stored["robot"],
              "robot_hash": stored.get("robot_hash"), "method": method,
              "joint_names": stored["joint_names"],
              "time_base": "time_from_start: s since the start of the plan", "dt": dt,
              "duration": plan.duration, "effort": source}
    return {"header": header, "method": method, "joint_names": stored["joint_names"],
            "points": pts}
