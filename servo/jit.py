"""numba for the servo's small per-tick kernels, compiled in memory on first use.

The servo loop's vector arithmetic runs on (n,) arrays of 6 or 7 elements,
where each numpy operation costs ~1 µs of dispatch: a dozen of them cost as
much as Pinocchio's ABA. The kernels are plain Python loops over the elements
(the same IEEE operations in the same order as the numpy expressions they
replace, which stay as the references), compiled with numba when it is
installed and ``PHASEPLAN_NO_JIT`` is unset; otherwise they run interpreted.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

_CACHE: dict[Callable[..., Any], Callable[..., Any]] = {}


def enabled() -> bool:
    """Whether the kernels are compiled (numba present, PHASEPLAN_NO_JIT unset)."""
    if os.environ.get("PHASEPLAN_NO_JIT", "") not in ("", "0"):
        return False
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def compiled(fn: Callable[..., Any]) -> Callable[..., Any]:
    """``fn`` compiled by numba (once per process), or ``fn`` itself."""
    hit = _CACHE.get(fn)
    if hit is None:
        if enabled():
            import numba

            hit = numba.njit(fn)
        else:
            hit = fn
        _CACHE[fn] = hit
    return hit
