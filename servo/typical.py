"""The ``typical`` controller: torques from a stored typical trajectory.

The typical trajectory's terms (:mod:`dynamics.typical`: D, E and their
partials at knots ``SPACING`` s apart) are computed once, for one plan, and
stored (the service: ``options.typical`` on POST /plans or POST
/plans/{id}/typical). This controller follows a *different, nearby* plan: at
each tick it finds the knot nearest in state (the distance of
:meth:`~dynamics.typical.TypicalTerms.distance`, searched in a window of
``WINDOW`` knots around the last one, the whole table when that window has no
nearby knot) and applies the first-order correction for its actual state.
When no knot is nearby (distance > 1) it makes a full evaluation instead
(counted in ``evaluations``; ``fallbacks`` counts those ticks). The search and
the correction are compiled loops (:mod:`servo.jit`; references:
``TypicalTerms.distance`` and ``TypicalTerms.torque``, compared in the tests).

Without ``typical=`` terms it builds them from its own reference plan (the
degenerate case: the typical is the motion followed; counted in
``precomputed``, one per knot). ``order=0`` uses the nearest knot's D and E
without the correction (Paul's precomputation taken from the typical), the
measure of what the correction buys.
"""

from __future__ import annotations

import numpy as np

from dynamics import typical
from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from planners.motion import Plan
from servo import jit
from servo.controllers import Controller, Gains
from servo.dyn import Backend
from servo.reference import Reference

#: Knots searched on each side of the last nearest knot.
WINDOW = 8


def terms_for_plan(arm: Arm, plan: Plan, spacing: float = typical.SPACING,
                   ) -> typical.TypicalTerms:
    """The typical terms of ``plan`` at knots ``spacing`` s apart (the end at rest)."""
    traj = plan.trajectory()
    return typical.along(arm, plan.duration, lambda t: traj.at_time(t)[:2], spacing)


class TypicalController(Controller):
    """First-order correction from the nearest knot of a stored typical
    trajectory; a full evaluation where no knot is nearby (``typical=``: the
    stored terms; ``order``: 1 or 0)."""

    name = "typical"
    needs_typical = True

    def __init__(self, arm: Arm, ref: Reference, *, gains: Gains | None = None,
                 backend: Backend = "fast", typical: typical.TypicalTerms | None = None,
                 order: int = 1) -> None:
        if order not in (0, 1):
            raise InvalidRequest(f"order must be 0 or 1, got {order}", pointer="/order",
                                 value=order)
        if typical is not None and typical.arm_hash != arm.content_hash:
            raise InvalidRequest("the typical trajectory was computed for another arm "
                                 f"(content hash {typical.arm_hash}, this arm "
                                 f"{arm.content_hash})", pointer="/typical",
                                 typical=typical.arm_hash, arm=arm.content_hash)
        self.terms = typical
        self.order = order
        super().__init__(arm, ref, gains=gains, backend=backend)

    def prepare(self) -> None:
        if self.terms is None:
            self.terms = terms_for_plan(self.arm, self.ref.plan)
            self.precomputed = self.terms.knots
        self.knot = -1
        self.fallbacks = 0
        self.distances: list[float] = []

    def nearest(self, q: np.ndarray, qd: np.ndarray) -> tuple[int, float]:
        """(knot index, its distance) of the nearest knot to (q, q̇): in the
        window around the last one, else in the whole table (compiled,
        :func:`_nearest`; the reference is ``TypicalTerms.distance``)."""
        t = self.terms
        assert t is not None
        find = jit.compiled(_nearest)
        if self.knot >= 0:
            i, dist = find(t.q, t.qd, t.radius_q, t.radius_qd, max(self.knot - WINDOW, 0),
                           min(self.knot + WINDOW + 1, t.knots), q, qd)
            if dist <= 1.0:
                return int(i), float(dist)
        i, dist = find(t.q, t.qd, t.radius_q, t.radius_qd, 0, t.knots, q, qd)
        return int(i), float(dist)

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        t = self.terms
        assert t is not None
        knot, dist = self.nearest(q, qd)
        self.knot = knot
        self.distances.append(dist)
        if dist > 1.0:
            self.fallbacks += 1
            return self.dyn.torques(q, qd, qdd)
        if self.order == 0:
            return t.torque(knot, q, qd, qdd, 0)
        out = np.empty(len(q))
        jit.compiled(_correct)(t.q, t.qd, t.D, t.E, t.dD_dq, t.dE_dq, t.dE_dqd, knot, q, qd,
                               qdd, out)
        return out


def _nearest(q_knots: np.ndarray, qd_knots: np.ndarray, radius_q: float, radius_qd: float,
             lo: int, hi: int, q: np.ndarray, qd: np.ndarray) -> tuple[int, float]:
    """The knot in [lo, hi) nearest to (q, q̇) in the state distance, and that distance."""
    best, best_d = lo, np.inf
    for k in range(lo, hi):
        d = 0.0
        for i in range(q.shape[0]):
            d = max(d, abs(q_knots[k, i] - q[i]) / radius_q,
                    abs(qd_knots[k, i] - qd[i]) / radius_qd)
        if d < best_d:
            best, best_d = k, d
    return best, best_d


def _correct(q_knots: np.ndarray, qd_knots: np.ndarray, d: np.ndarray, e: np.ndarray,
             dd: np.ndarray, de_q: np.ndarray, de_qd: np.ndarray, k: int, q: np.ndarray,
             qd: np.ndarray, qdd: np.ndarray, out: np.ndarray) -> None:
    """out = the first-order correction of knot k (``TypicalTerms.torque``, order 1)."""
    n = q.shape[0]
    dq = np.empty(n)
    dv = np.empty(n)
    for m in range(n):
        dq[m] = q[m] - q_knots[k, m]
        dv[m] = qd[m] - qd_knots[k, m]
    for i in range(n):
        acc = e[k, i]
        for m in range(n):
            acc += de_q[k, i, m] * dq[m] + de_qd[k, i, m] * dv[m]
        for j in range(n):
            dij = d[k, i, j]
            for m in range(n):
                dij += dd[k, i, j, m] * dq[m]
            acc += dij * qdd[j]
        out[i] = acc
