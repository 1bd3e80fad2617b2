"""Two lanes for plans solved in the request: short plans are never starved by large ones.

A switching-only request is solved in the request thread, holding a slot while it
runs. Its cost is estimated before it starts (:func:`estimate`, from the problem's
shape); an estimate above ``settings.sync_large_cost`` s takes a slot of the *large*
lane (``settings.sync_large_solves`` per process), every other request one of the
*small* lane (``settings.sync_solves``). Large requests then wait only for each
other: however many clients send 200-waypoint plans, a 5-waypoint plan finds its own
slot free (the compiled kernels release the GIL, so the two lanes share the cores
rather than one thread). Slots are granted first come, first served
(:class:`FifoSlots`: a plain semaphore wakes an arbitrary waiter, which under load
left some requests waiting several turns: a long latency tail). A request that waits
longer than ``settings.sync_wait`` s for a slot of its lane answers 503 ``busy`` with
Retry-After. Units: s.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Iterator
from contextlib import AbstractContextManager, contextmanager

import numpy as np

from planners.problem import Problem
from planners.switching.freevia import PLAN_SCHEDULE
from planners.switching.planner import SECOND_GRID_UP_TO
from service.errors import ServiceError
from service.settings import Settings

#: The cost model (s): a 6-joint kinematic plan of W waypoints (free via velocities)
#: takes about ``PER_WAYPOINT[row] * W`` in the request (build, plan, verify, compare),
#: ``row`` being the free-via search's schedule row for W (``freevia.PLAN_SCHEDULE``:
#: the full search up to 32 waypoints, the linear one beyond). Measured with
#: ``python -m benchmarks.run lanes`` (2026-12-23 23:00 UTC, PUMA 560): 5 -> 3.9 ms,
#: 20 -> 24 ms; 50 -> 19 ms, 100 -> 37 ms, 200 -> 81 ms, 1000 -> 379 ms. More with more
#: joints, free via positions (100 waypoints, a quarter of the via components free:
#: x 1.1-1.5; up to SECOND_GRID_UP_TO waypoints searched on two grids: x 2) and torque
#: limits (x 2.5-3.4).
PER_WAYPOINT = (1.2e-3, 0.4e-3)
TORQUE_FACTOR = 2.0


def estimate(problem: Problem) -> float:
    """The expected solve time (s) of a switching plan for ``problem`` on this machine
    kind: the lane's criterion, not a promise."""
    n_waypoints = len(problem.waypoints)
    row = next((i for i, r in enumerate(PLAN_SCHEDULE) if n_waypoints <= r[0]),
               len(PLAN_SCHEDULE) - 1)
    free_q = sum(int(np.isnan(w.q).sum()) for w in problem.waypoints)
    cost = PER_WAYPOINT[min(row, len(PER_WAYPOINT) - 1)] * n_waypoints * (problem.dof / 6.0)
    cost *= 1.0 + free_q / max(1, problem.dof * n_waypoints)
    if free_q and n_waypoints <= SECOND_GRID_UP_TO:
        cost *= 2.0  # the free-position search runs on two grids
    return cost * (TORQUE_FACTOR if problem.torque_limits else 1.0)


class FifoSlots:
    """``count`` slots granted in the order they were asked for (a fair semaphore)."""

    def __init__(self, count: int) -> None:
        self._free = count
        self._cond = threading.Condition()
        self._queue: deque[object] = deque()

    def acquire(self, timeout: float | None = None) -> bool:
        """Take a slot when every earlier request has had one; False after ``timeout``
        s without one (None: wait as long as it takes)."""
        me = object()
        end = None if timeout is None else time.monotonic() + timeout
        with self._cond:
            self._queue.append(me)
            try:
                while not (self._free > 0 and self._queue[0] is me):
                    left = None if end is None else end - time.monotonic()
                    if left is not None and left <= 0:
                        return False
                    self._cond.wait(left)
                self._free -= 1
                return True
            finally:
                self._queue.remove(me)
                self._cond.notify_all()  # the next in line may go now (or after us)

    def release(self) -> None:
        with self._cond:
            self._free += 1
            self._cond.notify_all()


class Lanes:
    """The small and large lanes' slots of one service process."""

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.small = FifoSlots(settings.sync_solves)
        self.large = FifoSlots(settings.sync_large_solves)

    def lane(self, problem: Problem) -> str:
        """"large" if the problem's estimated cost exceeds ``sync_large_cost``, else "small"."""
        return "large" if estimate(problem) > self.settings.sync_large_cost else "small"

    def slot(self, problem: Problem) -> AbstractContextManager[str]:
        """Hold a slot of the problem's lane while the block runs (yields the lane);
        ServiceError ``busy`` after ``sync_wait`` s without one."""
        return self.held(self.lane(problem))

    def heavy(self) -> AbstractContextManager[str]:
        """A slot of the large lane for other work of up to ~0.3 s of CPU that a cheap
        request could ask for again and again (numeric inverse kinematics, the Lagrange
        form on 12 joints, an operation count): never the short plans' slots."""
        return self.held("large")

    @contextmanager
    def held(self, name: str) -> Iterator[str]:
        """A slot of lane ``name`` ("small" or "large") while the block runs."""
        sem = self.large if name == "large" else self.small
        if not sem.acquire(timeout=self.settings.sync_wait):
            raise ServiceError("busy", f"too many {name} plans are being solved",
                               headers={"Retry-After": str(self.settings.retry_after)},
                               lane=name)
        try:
            yield name
        finally:
            sem.release()
