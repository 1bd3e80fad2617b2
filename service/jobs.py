"""Background planning jobs: a pool of worker processes with hard time limits.

``settings.job_workers`` slots; each slot owns one long-lived worker process
(spawned once, so solver caches survive between jobs) and one thread that
feeds it. A job past ``settings.solve_time_limit`` s, or cancelled, has its
worker process killed and replaced. At most ``settings.job_queue_size`` jobs
wait; beyond that :meth:`JobRunner.submit` raises ``busy`` (HTTP 503 with
Retry-After).

Restart semantics: on a graceful stop, running jobs go back to ``queued``; on
start, queued jobs are resumed and jobs still marked ``running`` (the service
died under them) are marked ``failed`` with the reason.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import queue
import threading
import time
from collections.abc import Callable
from multiprocessing.connection import Connection
from typing import Any

from service.errors import ServiceError, problem_body
from service.settings import Settings
from service.store import Store

log = logging.getLogger("phaseplan.jobs")
INTERRUPTED = "the service stopped while this job was running"
Payload = tuple[dict[str, Any], dict[str, Any] | None, str]
OnSolves = Callable[[list[tuple[str, str, float]]], None]


def _orphan_watch(parent: int) -> None:
    """Exit when the service process dies (e.g. SIGKILL), not after the solve."""
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(0)


def _worker_main(conn: Connection, parent: int) -> None:
    """Worker process: receive (request, robot_def, plan_id), send the outcome."""
    from service.worker import run_request

    threading.Thread(target=_orphan_watch, args=(parent,), daemon=True).start()
    conn.send("ready")
    while True:
        try:
            msg = conn.recv()
        except EOFError:
            return
        if msg is None:
            return
        conn.send(run_request(*msg))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class _Slot:
    """One worker process and the pipe to it."""

    def __init__(self, ctx: Any) -> None:
        self.ctx = ctx
        self.proc: Any = None
        self.conn: Connection | None = None
        self._ready = False
        self.stopping = False

    def start(self) -> None:
        if self.proc is not None and self.proc.is_alive():
            return
        parent, child = self.ctx.Pipe()
        self.proc = self.ctx.Process(target=_worker_main, args=(child, os.getpid()),
                                     daemon=True)
        self.proc.start()
        child.close()
        self.conn = parent
        self._ready = False

    @property
    def alive(self) -> bool:
        return self.proc is not None and self.proc.is_alive()

    def kill(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.join(5)
        if self.conn is not None:
            self.conn.close()
        self.proc, self.conn = None, None

    def _wait_ready(self, cancelled: threading.Event, timeout: float = 300.0) -> bool:
        """Wait for the worker's "ready" (imports done): start-up is not solve time."""
        end = time.monotonic() + timeout
        while not self._ready:
            assert self.conn is not None
            if self.conn.poll(0.02):
                try:
                    self._ready = self.conn.recv() == "ready"
                except EOFError:  # the worker died while importing
                    return False
            elif cancelled.is_set() or time.monotonic() > end or not self.alive:
                return False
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


class JobRunner:
    """Queue + slots + the job records in ``store``."""

    def __init__(self, settings: Settings, store: Store, on_solves: OnSolves | None = None,
                 robot_defs: Callable[[str], dict[str, Any] | None] | None = None) -> None:
        self.settings, self.store = settings, store
        self.on_solves = on_solves or (lambda _: None)
        self.robot_defs = robot_defs or (lambda _: None)
        self.queue: queue.Queue[str | None] = queue.Queue(maxsize=settings.job_queue_size)
        ctx = mp.get_context("spawn")
        self.slots = [_Slot(ctx) for _ in range(settings.job_workers)]
        self.threads: list[threading.Thread] = []
        self.cancel_events: dict[str, threading.Event] = {}
        self.done_events: dict[str, threading.Event] = {}
        self.running: dict[str, bool] = {}
        self._lock = threading.Lock()
        self.stopping = False

    # lifecycle -----------------------------------------------------------------------------
    def start(self) -> None:
        for job_id, owner in self.store.running_owners().items():
            if owner is not None and owner != os.getpid() and _alive(owner):
                continue  # another service process (uvicorn --workers N) is running it
            self.store.update_job(job_id, "failed", error=problem_body(
                "internal_error", INTERRUPTED, reason="interrupted"), only_if=("running",))
        for slot in self.slots:
            if self.settings.start_workers:
                slot.start()
            t = threading.Thread(target=self._loop, args=(slot,), daemon=True)
            t.start()
            self.threads.append(t)
        for job_id in self.store.jobs_in(("queued",)):
            self._enqueue(job_id, block=True)

    def stop(self) -> None:
        self.stopping = True
        with self._lock:
            running = [j for j, r in self.running.items() if r]
        for job_id in running:
            self.store.update_job(job_id, "queued", only_if=("running",))
            self.cancel_events.setdefault(job_id, threading.Event()).set()
        for _ in self.threads:
            try:
                self.queue.put_nowait(None)
            except queue.Full:
                break
        for slot in self.slots:
            slot.stopping = True
            slot.kill()
        for t in self.threads:
            t.join(2)

    @property
    def workers_alive(self) -> int:
        return sum(s.alive for s in self.slots)

    # API -----------------------------------------------------------------------------------
    def _enqueue(self, job_id: str, block: bool = False) -> None:
        self.cancel_events.setdefault(job_id, threading.Event())
        self.done_events.setdefault(job_id, threading.Event())
        if block:
            self.queue.put(job_id)
        else:
            self.queue.put_nowait(job_id)

    def submit(self, request: dict[str, Any]) -> dict[str, Any]:
        """Queue a plan request; raises ServiceError("busy") when the queue is full."""
        if self.queue.full():
            raise self._busy()
        job = self.store.create_job(request)
        try:
            self._enqueue(job["id"])
        except queue.Full:
            self.store.update_job(job["id"], "failed", error=problem_body(
                "busy", "the job queue was full"))
            raise self._busy() from None
        return job

    def _busy(self) -> ServiceError:
        return ServiceError("busy", f"{self.settings.job_queue_size} jobs are already waiting",
                            headers={"Retry-After": str(self.settings.retry_after)},
                            queued=self.queue.qsize())

    def cancel(self, job_id: str) -> dict[str, Any] | None:
        """Cancel a queued or running job; returns the job record (None if unknown)."""
        if self.store.update_job(job_id, "cancelled", only_if=("queued", "running")):
            self.cancel_events.setdefault(job_id, threading.Event()).set()
            self.done_events.setdefault(job_id, threading.Event()).set()
        return self.store.get_job(job_id)

    def wait(self, job_id: str, timeout: float) -> dict[str, Any] | None:
        ev = self.done_events.get(job_id)
        if ev is not None:
            ev.wait(timeout)
        return self.store.get_job(job_id)

    def _watch_cancel(self, job_id: str, cancelled: threading.Event) -> None:
        """A DELETE answered by another service process only changes the database."""
        while not cancelled.wait(0.25):
            with self._lock:
                if job_id not in self.running:
                    return
            if self.store.job_status(job_id) == "cancelled":
                cancelled.set()

    # worker threads ------------------------------------------------------------------------
    def _loop(self, slot: _Slot) -> None:
        while True:
            job_id = self.queue.get()
            if job_id is None or self.stopping:
                return
            try:
                self._run(slot, job_id)
            except Exception:
                log.exception("job %s failed in the runner", job_id)
                self.store.update_job(job_id, "failed", error=problem_body(
                    "internal_error", "the job runner failed"), only_if=("running",))
            finally:
                with self._lock:
                    self.running.pop(job_id, None)
                if not self.stopping:
                    self.done_events.setdefault(job_id, threading.Event()).set()

    def _run(self, slot: _Slot, job_id: str) -> None:
        if not self.store.claim_job(job_id, os.getpid()):
            return  # cancelled while waiting, or taken by another service process
        with self._lock:
            self.running[job_id] = True
        request = self.store.job_request(job_id)
        robot_def = self.robot_defs(str(request.get("robot")))
        cancelled = self.cancel_events.setdefault(job_id, threading.Event())
        watch = threading.Thread(target=self._watch_cancel, args=(job_id, cancelled),
                                 daemon=True)
        watch.start()
        kind, outcome = slot.run((request, robot_def, job_id), self.settings.solve_time_limit,
                                 cancelled)
        if self.stopping:
            return
        if kind == "done" and outcome["status"] == "ok":
            response = outcome["response"]
            self.store.save_plan(job_id, str(request["robot"]), request, response)
            self.on_solves(outcome.get("solves", []))
            self.store.update_job(job_id, "succeeded", plan_id=job_id, only_if=("running",))
        elif kind == "done":
            self.store.update_job(job_id, "failed", error=outcome["error"], only_if=("running",))
        elif kind == "timeout":
            self.store.update_job(job_id, "failed", error=problem_body(
                "solver_timeout", f"the job ran past the hard limit of "
                f"{self.settings.solve_time_limit} s and was killed"), only_if=("running",))
        elif kind == "crashed":
            self.store.update_job(job_id, "failed", error=problem_body(
                "internal_error", "the worker process died"), only_if=("running",))
