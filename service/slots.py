"""One job worker process and the pipe to it (used by ``service.jobs``).

The worker imports the planning stack once, loads the compiled planner kernels
(and builds the solvers of ``settings.prebuild``), says "ready", then solves one
``(request, robot_def, plan_id)`` after another. It exits by itself when the
service process dies. Killing it is how a job is cancelled or timed out.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from multiprocessing.connection import Connection
from typing import Any

from service.store import StoredRobot

log = logging.getLogger("phaseplan.worker")
Payload = tuple[dict[str, Any], StoredRobot | None, str]  # (request, stored robot, plan id)


def _orphan_watch(parent: int) -> None:
    """Exit when the service process dies (e.g. SIGKILL), not after the solve."""
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(0)


def _warm(prebuild: tuple[tuple[str, int], ...]) -> None:
    """Load the planner's compiled kernels, then build the torque-limited IPOPT
    solvers named in ``settings.prebuild`` ((robot, waypoints) pairs): before "ready",
    so that no job's time limit pays for them. Failures are logged, never fatal."""
    from dynamics import robots
    from planners import optimal
    from service import startup

    startup.ensure_log_handler()  # the prebuild lines below reach stderr
    try:
        startup.warm_up()  # one process compiles a fresh cache, the others load it
    except Exception:
        log.exception("planner warm-up failed in a job worker")
    for name, n_waypoints in prebuild:
        try:
            seconds = optimal.prebuild(robots.get(name), n_waypoints)
            log.info("prebuilt the torque-limited solver for %s, %d waypoints (%.1f s)",
                     name, n_waypoints, seconds)
        except Exception:
            log.exception("prebuild of %s:%d failed", name, n_waypoints)


def _worker_main(conn: Connection, parent: int,
                 prebuild: tuple[tuple[str, int], ...] = (), nice: int = 0) -> None:
    """Worker process: receive (request, robot_def, plan_id), send the outcome.
    ``nice``: added to the process's niceness first (``settings.job_nice``)."""
    if nice:
        try:
            os.nice(nice)
        except OSError:
            log.warning("could not renice the job worker by %d", nice)
    from service.worker import run_request

    threading.Thread(target=_orphan_watch, args=(parent,), daemon=True).start()
    _warm(prebuild)
    conn.send("ready")
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        conn.send(run_request(*msg))


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Slot:
    """One worker process and the pipe to it."""

    def __init__(self, ctx: Any, prebuild: tuple[tuple[str, int], ...] = (),
                 nice: int = 0) -> None:
        self.ctx, self.prebuild, self.nice = ctx, prebuild, nice
        self.proc: Any = None
        self.conn: Connection | None = None
        self._ready = False
        self._lock = threading.Lock()  # the pipe's "ready" is read by two threads
        self.stopping = False

    def start(self) -> None:
        if self.proc is not None and self.proc.is_alive():
            return
        parent, child = self.ctx.Pipe()
        proc = self.ctx.Process(target=_worker_main,
                                args=(child, os.getpid(), self.prebuild, self.nice),
                                daemon=True)
        proc.start()
        child.close()
        with self._lock:
            self.proc, self.conn, self._ready = proc, parent, False

    @property
    def alive(self) -> bool:
        return self.proc is not None and self.proc.is_alive()

    @property
    def ready(self) -> bool:
        """Alive and done starting (kernels loaded, solvers prebuilt): takes a job now."""
        return self.alive and self._check_ready()

    def kill(self) -> None:
        with self._lock:
            proc, conn = self.proc, self.conn
            self.proc, self.conn, self._ready = None, None, False
        if proc is not None:
            proc.kill()
            proc.join(5)
        if conn is not None:
            conn.close()

    def _check_ready(self) -> bool:
        """Read the worker's "ready" if it has arrived; never blocks."""
        with self._lock:
            if not self._ready and self.conn is not None:
                try:
                    if self.conn.poll(0):
                        self._ready = self.conn.recv() == "ready"
                except (EOFError, OSError):  # the worker died while starting
                    pass
            return self._ready

    def _wait_ready(self, cancelled: threading.Event, timeout: float = 300.0) -> bool:
        """Wait for the worker's "ready" (imports, warm-up, prebuilds done): start-up is
        not solve time."""
        end = time.monotonic() + timeout
        while not self._check_ready():
            if cancelled.is_set() or time.monotonic() > end or not self.alive:
                return False
            time.sleep(0.02)
        return True

    def run(self, payload: Payload, limit: float,
            cancelled: threading.Event) -> tuple[str, Any]:
        """-> ("done", outcome) | ("timeout"|"cancelled"|"crashed", None).
        ``limit`` s of wall time from when the worker receives the job."""
        self.start()
        if not self._wait_ready(cancelled):
            kind = "cancelled" if cancelled.is_set() else "crashed"
            self.restart()
            return kind, None
        assert self.conn is not None
        self.conn.send(payload)
        deadline = time.monotonic() + limit
        while True:
            if self.conn.poll(0.02):
                try:
                    return "done", self.conn.recv()
                except EOFError:
                    self.restart()
                    return "crashed", None
            if cancelled.is_set():
                self.restart()
                return "cancelled", None
            if time.monotonic() > deadline:
                self.restart()
                return "timeout", None
            if not self.alive:
                self.restart()
                return "crashed", None

    def restart(self) -> None:
        """Kill the worker and start a fresh one at once (it imports while idle)."""
        self.kill()
        if not self.stopping:
            self.start()
