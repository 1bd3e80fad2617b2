"""Start-up of one service process, as the log and /ready tell it.

The planner's numba kernels load in a background thread (``planners.pipeline.
warm_up``): in a fresh cache they compile first (tens of seconds, once per
checkout and numba version), and the log says so at once — "compiling planner
kernels (first start only; cache in DIR)" — then "planner kernels ready in N s".
When the job workers have started too, the process logs "ready in N s" (since
the process began serving). Until then /ready answers 503 with ``reason``. The
``phaseplan`` loggers write INFO lines to stderr when nothing else configured
logging (uvicorn configures only its own loggers).

:func:`warm_up` holds a file lock in the cache folder while it loads: of the
processes starting together on a fresh cache (uvicorn workers, their job
workers, a batch pool) one compiles and the others then load its kernels,
instead of all compiling at once on the same cores.
"""

from __future__ import annotations

import gc
import logging
import os
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

log = logging.getLogger("phaseplan.service")


def ensure_log_handler() -> None:
    """INFO lines of the ``phaseplan.*`` loggers to stderr, in uvicorn's format, unless
    the root logger or ``phaseplan`` already has a handler."""
    top = logging.getLogger("phaseplan")
    if top.handlers or logging.getLogger().handlers:
        return
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(levelname)s:     [%(process)d] %(message)s"))
    top.addHandler(handler)
    top.setLevel(logging.INFO)
    top.propagate = False


def kernel_cache() -> tuple[Path, bool]:
    """The numba cache folder of this source and whether it already holds kernels."""
    from planners import jit  # sets NUMBA_CACHE_DIR

    folder = Path(os.environ.get("NUMBA_CACHE_DIR", ""))
    filled = folder.is_dir() and any(folder.rglob("*.nbi"))
    return folder, filled and jit.ENABLED


def warm_up() -> str:
    """``planners.pipeline.warm_up`` under an exclusive lock on
    ``<numba cache>/compile.lock`` (one process compiles, the others wait and
    load); returns the backend. Without a usable lock file it just warms up."""
    from planners import pipeline

    folder, _ = kernel_cache()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        lock = (folder / "compile.lock").open("a")
    except OSError:
        return pipeline.warm_up()
    with lock:
        import fcntl

        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            return pipeline.warm_up()
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def freeze_startup_objects() -> int:
    """Move every object alive now (the imported libraries, the loaded kernels: ~180 000
    here) out of the garbage collector's reach (``gc.freeze``): a full collection then
    scans only what requests allocate, instead of pausing the process for ~130 ms (a
    latency tail at the p99 of a loaded service). Returns the number frozen."""
    gc.collect()
    gc.freeze()
    return gc.get_freeze_count()


class Startup:
    """The start-up state of one process: kernels loaded, workers started."""

    def __init__(self) -> None:
        self.began = time.monotonic()
        self.kernels = threading.Event()
        self.compiling = False
        self.ready_at: float | None = None

    def load_kernels(self) -> None:
        """Load (or compile) the planner's kernels; logs what it does and how long."""
        try:
            from planners import jit

            folder, filled = kernel_cache()
            self.compiling = jit.ENABLED and not filled
            if self.compiling:
                log.info("compiling planner kernels (first start only; cache in %s)", folder)
            start = time.perf_counter()
            backend = warm_up()
            log.info("planner kernels ready (%s) in %.1f s", backend,
                     time.perf_counter() - start)
        except Exception:
            log.exception("planner warm-up failed (requests compile on first use)")
        finally:
            self.kernels.set()

    def watch(self, workers_ready: Callable[[], bool], stop: threading.Event) -> None:
        """Load the kernels, log "ready in N s" (plans are served), then wait for the
        job workers and log "job workers ready in N s"."""
        self.load_kernels()
        freeze_startup_objects()
        self.ready_at = time.monotonic()
        log.info("ready in %.1f s", self.ready_at - self.began)
        while not workers_ready():
            if stop.wait(0.1):
                return
        log.info("job workers ready in %.1f s", time.monotonic() - self.began)

    def reason(self, database: bool) -> str:
        """Why the process cannot serve plans yet ("" when it can)."""
        if not database:
            return "the database does not answer"
        if not self.kernels.is_set():
            return ("compiling the planner's kernels (first start only)" if self.compiling
                    else "loading the planner's compiled kernels")
        return ""

    @staticmethod
    def job_reason(workers: int, want: int) -> str:
        """Why jobs may wait for a worker ("" when every worker is ready)."""
        if workers < want:
            return (f"starting job workers ({workers} of {want} ready: each loads the "
                    "kernels and builds the PHASEPLAN_PREBUILD solvers)")
        return ""
