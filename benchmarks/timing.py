"""The one timing helper of the benchmarks: medians, never a single run."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def median_us(fn: Callable[[], object], number: int = 5, repeat: int = 7) -> float:
    """Median over ``repeat`` runs of the time per call of ``fn`` over ``number``
    calls (µs), after one warm-up call."""
    fn()
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        runs.append((time.perf_counter() - t0) / number * 1e6)
    return statistics.median(runs)
