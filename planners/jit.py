"""The planner's compiled path: numba's ``njit``, or plain Python without it.

The switching planner's inner loops (one joint's phase-plane closed forms,
synchronisation, the free-via search) are written once as plain Python on
floats and small arrays and compiled with numba (``nopython``, no fastmath:
IEEE double arithmetic in the written order, so compiled and interpreted
results agree bit for bit). ``PHASEPLAN_NO_JIT=1`` (or numba missing) runs
the same functions interpreted: the reference, and a debugging aid.

Compiled code is cached on disk (numba ``cache=True``) under
``$PHASEPLAN_CACHE/numba`` when that is set (else numba's default: the
package's ``__pycache__``, or a user-wide cache when that is read-only); the
first import in a fresh checkout compiles (seconds), later processes load.
:func:`warm_up` is called by the service at start so no request pays for it.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

if os.environ.get("PHASEPLAN_CACHE") and "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = os.path.join(os.environ["PHASEPLAN_CACHE"], "numba")

ENABLED = os.environ.get("PHASEPLAN_NO_JIT", "") in ("", "0")
try:
    if not ENABLED:
        raise ImportError("PHASEPLAN_NO_JIT is set")
    import numba

    BACKEND = f"numba {numba.__version__}"
except ImportError as exc:  # interpreted: the same code, slower
    ENABLED = False
    BACKEND = f"python ({exc})"


def njit(fn: F) -> F:
    """Compile ``fn`` with numba (nopython, cached), or return it unchanged."""
    if not ENABLED:
        return fn
    return numba.njit(cache=True, nogil=True)(fn)  # type: ignore[return-value]


_WARM: list[Callable[[], object]] = []


def on_warm_up(fn: Callable[[], object]) -> Callable[[], object]:
    """Register a small call that makes numba compile (or load) a kernel."""
    _WARM.append(fn)
    return fn


def warm_up() -> str:
    """Run every registered warm-up call (compiles or loads the kernels);
    returns :data:`BACKEND`."""
    for fn in _WARM:
        fn()
    return BACKEND
