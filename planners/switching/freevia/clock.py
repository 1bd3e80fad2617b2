"""The wall clock inside compiled code: :func:`now` is ``time.perf_counter()``
(s), callable from numba-compiled loops (an object-mode block, ~1 µs: call it
every few dozen iterations, not in the innermost loop) and from Python.
The free-via search checks it against its deadline (``Search.deadline``)."""

from __future__ import annotations

import time
from collections.abc import Callable

from planners import jit


def _interpreted() -> float:
    """time.perf_counter() (s)."""
    return time.perf_counter()


now: Callable[[], float] = _interpreted
if jit.ENABLED:
    import numba

    @numba.njit(cache=True)
    def _compiled() -> float:
        """time.perf_counter() (s), from compiled code."""
        with numba.objmode(t="float64"):
            t = time.perf_counter()
        return t

    now = _compiled
