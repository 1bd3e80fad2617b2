"""Two lanes for plans solved in the request: short plans are never starved by large ones.

A switching-only request is solved in the request thread, holding a slot while it
runs. Its cost is estimated before it starts (:func:`estimate`, from the problem's
shape); an estimate above ``settings.sync_large_cost`` s takes a slot of the *large*
lane (``settings.sync_large_solves`` per process), every other request one of the
*small* lane (``settings.sync_solves``). Large requests then wait only for each
other: however many clients send 200-waypoint plans, a 5-waypoint plan finds its own
slot free (the compiled kernels release the GIL, so the two lanes share the cores
rather than one thread). A request that waits longer than ``settings.sync_wait`` s for
a slot of its lane answers 503 ``busy`` with Retry-After. Units: s.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

from planners.problem import Problem
from service.errors import ServiceError
from service.settings import Settings

#: The cost model (s): a 6-joint kinematic plan of W waypoints takes about
#: ``BASE * W ** EXPONENT`` here (measured, PUMA 560, free via velocities: 5 -> 1.4 ms,
#: 20 -> 35 ms, 40 -> 125 ms, 80 -> 441 ms), more with more joints, free via positions
#: and torque limits (x 2).
BASE = 1e-4
EXPONENT = 1.8
TORQUE_FACTOR = 2.0


def estimate(problem: Problem) -> float:
    """The expected solve time (s) of a switching plan for ``problem`` on this machine
    kind: the lane's criterion, not a promise."""
    n_waypoints = len(problem.waypoints)
    free_q = sum(int(np.isnan(w.q).sum()) for w in problem.waypoints)
    cost = BASE * n_waypoints ** EXPONENT * (problem.dof / 6.0)
    cost *= 1.0 + free_q / max(1, problem.dof * n_waypoints)
    return cost * (TORQUE_FACTOR if problem.torque_limits else 1.0)


class Lanes:
    """The small and large lanes' slots of one service process."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.small = threading.BoundedSemaphore(settings.sync_solves)
        self.large = threading.BoundedSemaphore(settings.sync_large_solves)

    def lane(self, problem: Problem) -> str:
        """"large" if the problem's estimated cost exceeds ``sync_large_cost``, else "small"."""
        return "large" if estimate(problem) > self.settings.sync_large_cost else "small"

    @contextmanager
    def slot(self, problem: Problem) -> Iterator[str]:
        """Hold a slot of the problem's lane while the block runs (yields the lane);
        ServiceError ``busy`` after ``sync_wait`` s without one."""
        name = self.lane(problem)
        sem = self.large if name == "large" else self.small
        if not sem.acquire(timeout=self.settings.sync_wait):
            raise ServiceError("busy", f"too many {name} plans are being solved",
                               headers={"Retry-After": str(self.settings.retry_after)},
                               lane=name)
        try:
            yield name
        finally:
            sem.release()
