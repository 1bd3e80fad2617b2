"""The planner's compiled path: numba's ``njit``, or plain Python without it.

The switching planner's inner loops (one joint's phase-plane closed forms,
synchronisation, the free-via search) are written once as plain Python on
floats and small arrays and compiled with numba (``nopython``, no fastmath:
IEEE double arithmetic in the written order, so compiled and interpreted
results agree bit for bit — except ``.sum()`` of 8 or more elements, which
numpy adds pairwise and compiled code in order: the last digit of a total can
differ, and a near-tie in the free-via search can then go the other way).
``PHASEPLAN_NO_JIT=1`` (or numba missing) runs the same functions
interpreted: the reference, and a debugging aid.

Compiled code is cached on disk (numba ``cache=True``) in
``<cache>/numba-<key>``, ``<cache>`` being ``dynamics.config.CONFIG``'s cache
folder (``$PHASEPLAN_CACHE``, else ``$XDG_CACHE_HOME/phaseplan``, else
``~/.cache/phaseplan``) and ``<key>`` a hash of every planner module's
source and the numba version. numba's own check looks only at the
calling function's file, so without the key an edit to a kernel in one
module left stale inlined copies in its callers' caches. An explicit
``NUMBA_CACHE_DIR`` is respected as it is. The first use in a fresh cache
compiles (~20-30 s for all kernels), later processes load (~0.4 s);
:func:`warm_up` is called by the service at start so no request pays for it.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import importlib.util
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from dynamics.config import CONFIG

F = TypeVar("F", bound=Callable[..., Any])


def source_key(folder: Path = Path(__file__).parent) -> str:
    """A hash of the numba version and the source of every module under
    ``folder`` (``planners/`` and its subpackages; 24 hex digits). Every module,
    not only those with kernels: a kernel freezes the constants it imports from
    others when it compiles."""
    h = hashlib.sha256(importlib.metadata.version("numba").encode()
                       if importlib.util.find_spec("numba") else b"none")
    for path in sorted(folder.rglob("*.py")):
        h.update(path.relative_to(folder).as_posix().encode() + b"\0" + path.read_bytes())
    return h.hexdigest()[:24]


if "NUMBA_CACHE_DIR" not in os.environ:  # numba reads it when it first compiles
    os.environ["NUMBA_CACHE_DIR"] = str(CONFIG.cache() / f"numba-{source_key()}")

ENABLED = CONFIG.jit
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
    return _compiled(fn)


def njit_inline(fn: F) -> F:
    """:func:`njit` for a small helper compiled into its callers (numba
    ``inline="always"``): a call between separately compiled functions costs
    ~50 ns here, more than such a helper's work."""
    return _compiled(fn, inline="always")


def _compiled(fn: F, **options: Any) -> F:
    if not ENABLED:
        return fn
    return numba.njit(cache=True, nogil=True, **options)(fn)  # type: ignore[no-any-return]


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
