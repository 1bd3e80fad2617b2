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
