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
from collections.abc import Callable
from typing import Any

from service.errors import ServiceError, problem_body, server_error
from service.settings import Settings
from service.slots import Slot, alive
from service.store import Store, StoredRobot

log = logging.getLogger("phaseplan.jobs")
INTERRUPTED = "the service stopped while this job was running"
OnSolves = Callable[[list[tuple[str, str, float]]], None]


class JobRunner:
    """Queue + slots + the job records in ``store``."""

    def __init__(self, settings: Settings, store: Store, on_solves: OnSolves | None = None,
                 robot_defs: Callable[[str], StoredRobot | None] | None = None) -> None:
        self.settings, self.store = settings, store
        self.on_solves = on_solves or (lambda _: None)
        self.robot_defs = robot_defs or (lambda _: None)
        self.queue: queue.Queue[str | None] = queue.Queue(maxsize=settings.job_queue_size)
        ctx = mp.get_context("spawn")
        self.slots = [Slot(ctx, settings.prebuild_shapes(), settings.job_nice)
                      for _ in range(settings.job_workers)]
        self.threads: list[threading.Thread] = []
        self.cancel_events: dict[str, threading.Event] = {}
        self.done_events: dict[str, threading.Event] = {}
        self.running: dict[str, bool] = {}
        self._lock = threading.Lock()
        self.stopping = False

    # lifecycle -----------------------------------------------------------------------------
    def start(self) -> None:
        for job_id, owner in self.store.running_owners().items():
            if owner is not None and owner != os.getpid() and alive(owner):
                continue  # another service process (uvicorn --workers N) is running it
            self.store.update_job(job_id, "failed", error=self._error(job_id, problem_body(
                "internal_error", INTERRUPTED, reason="interrupted")), only_if=("running",))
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

    @property
    def workers_ready(self) -> int:
        """Worker processes done starting (they take a job at once)."""
        return sum(s.ready for s in self.slots)

    # API -----------------------------------------------------------------------------------
    def _enqueue(self, job_id: str, block: bool = False) -> None:
        self.cancel_events.setdefault(job_id, threading.Event())
        self.done_events.setdefault(job_id, threading.Event())
        if block:
            self.queue.put(job_id)
        else:
            self.queue.put_nowait(job_id)

    def submit(self, request: dict[str, Any],
               robot: StoredRobot | None = None) -> dict[str, Any]:
        """Queue a plan request; raises ServiceError("busy") when the queue is full.
        ``robot``: the user robot's row the request was validated with; the job plans
        with it, whatever happens to the robot afterwards (``request["robot_hash"]`` is
        its content hash, checked again in the worker)."""
        if self.queue.full():
            raise self._busy()
        job = self.store.create_job(request, robot)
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
    def _loop(self, slot: Slot) -> None:
        while True:
            job_id = self.queue.get()
            if job_id is None or self.stopping:
                return
            try:
                self._run(slot, job_id)
            except Exception:
                log.exception("job %s failed in the runner", job_id)
                self.store.update_job(job_id, "failed", error=self._error(job_id, problem_body(
                    "internal_error", "the job runner failed")), only_if=("running",))
            finally:
                with self._lock:
                    self.running.pop(job_id, None)
                if not self.stopping:
                    # wake the waiters and forget the job's events (one pair per job
                    # would otherwise stay for the life of the process); a later wait()
                    # finds no event and reads the finished job from the store
                    self.cancel_events.pop(job_id, None)
                    done = self.done_events.pop(job_id, None)
                    if done is not None:
                        done.set()

    def _run(self, slot: Slot, job_id: str) -> None:
        if not self.store.claim_job(job_id, os.getpid()):
            return  # cancelled while waiting, or taken by another service process
        with self._lock:
            self.running[job_id] = True
        request = self.store.job_request(job_id)
        # the definition as submitted; a job stored before robots were kept with jobs
        # reads the current one (its robot_hash, if any, is still checked in the worker)
        robot_def = self.store.job_robot(job_id) or self.robot_defs(str(request.get("robot")))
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
            self.store.save_plan(job_id, str(request["robot"]), request, response,
                                 response.get("robot_hash"))
            if outcome.get("typical") is not None:  # options.typical
                self.store.save_typical(job_id, outcome["typical"])
            self.on_solves(outcome.get("solves", []))
            self.store.update_job(job_id, "succeeded", plan_id=job_id, only_if=("running",))
        elif kind == "done":
            self.store.update_job(job_id, "failed", error=self._error(job_id, outcome["error"]),
                                  only_if=("running",))
        elif kind == "timeout":
            self.store.update_job(job_id, "failed", error=self._error(job_id, problem_body(
                "solver_timeout", f"the job ran past the hard limit of "
                f"{self.settings.solve_time_limit} s and was killed")), only_if=("running",))
        elif kind == "crashed":
            self.store.update_job(job_id, "failed", error=self._error(job_id, problem_body(
                "internal_error", "the worker process died")), only_if=("running",))

    @staticmethod
    def _error(job_id: str, body: dict[str, Any]) -> dict[str, Any]:
        """A failed job's 5xx problem, logged with the job id as its request id."""
        return server_error(body, body.get("request_id") or job_id, f"job {job_id}")
