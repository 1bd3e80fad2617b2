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
(counted in ``evaluations``; ``fallbacks`` counts those ticks).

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
        """(knot index, its distance) of the nearest knot to (q, q̇)."""
        assert self.terms is not None
        if self.knot >= 0:
            lo = max(self.knot - WINDOW, 0)
            dist = self.terms.distance(q, qd, slice(lo, self.knot + WINDOW + 1))
            i = int(np.argmin(dist))
            if dist[i] <= 1.0:
                return lo + i, float(dist[i])
        dist = self.terms.distance(q, qd)
        i = int(np.argmin(dist))
        return i, float(dist[i])

    def forces(self, k: int, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        assert self.terms is not None
        knot, dist = self.nearest(q, qd)
        self.knot = knot
        self.distances.append(dist)
        if dist > 1.0:
            self.fallbacks += 1
            return self.dyn.torques(q, qd, qdd)
        return self.terms.torque(knot, q, qd, qdd, self.order)
