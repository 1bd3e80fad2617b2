"""Prometheus metrics with ``prometheus-client`` in multiprocess mode: every
uvicorn process of one service writes its values to files in one folder
(``PROMETHEUS_MULTIPROC_DIR``), and /metrics — whichever process answers —
sums them, so totals do not depend on the worker.

Metrics: ``phaseplan_http_requests_total{method,route,status}``,
``phaseplan_http_request_duration_seconds{method,route}`` (histogram, 1 ms …
600 s so waited-on IPOPT solves land in a finite bucket),
``phaseplan_solves_total{method,status}``, ``phaseplan_solve_seconds_total{method}``,
``phaseplan_solve_duration_seconds{method}`` (histogram per planning method),
and gauges summed over the live processes: ``phaseplan_jobs_queued``,
``phaseplan_job_workers{state}`` (ready, busy, starting, dead),
``phaseplan_job_workers_alive``, ``phaseplan_processes``.

The folder: ``PROMETHEUS_MULTIPROC_DIR`` if set (``phaseplan serve`` sets it
and empties it before starting its processes), else ``PHASEPLAN_METRICS_DIR``,
else ``<db_path>.metrics``. It must be chosen before prometheus-client is first
imported in the process, and a process has one: prometheus-client keeps its
files open, so a second app created in the same process (tests) writes to the
first one's folder and reads it. If prometheus-client was imported earlier
without the variable (a library did), this process's own values are exported.
"""

from __future__ import annotations

import os
import re
import tempfile
import threading
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

BUCKETS = (0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0,
           30.0, 60.0, 120.0, 300.0, 600.0)
CONTENT_TYPE = "text/plain; version=0.0.4; charset=utf-8"
ENV = "PROMETHEUS_MULTIPROC_DIR"
WORKER_STATES = ("ready", "busy", "starting", "dead")
_LIVE_FILE = re.compile(r"^gauge_live\w*_(\d+)\.db$")


def folder(db_path: Path, configured: Path | None) -> Path:
    """The multiprocess folder for a service on ``db_path`` (see the module doc)."""
    if os.environ.get(ENV):
        return Path(os.environ[ENV])
    if configured is not None:
        return configured
    if str(db_path) == ":memory:":
        return Path(tempfile.gettempdir()) / f"phaseplan-metrics-{os.getpid()}"
    return Path(f"{db_path}.metrics")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Metrics:
    """This process's metrics; :meth:`render` gives every process's totals."""

    def __init__(self, directory: Path) -> None:
        if not os.environ.get(ENV):  # before prometheus_client's import; kept for the process
            directory.mkdir(parents=True, exist_ok=True)
            os.environ[ENV] = str(directory)
        from prometheus_client import CollectorRegistry, Counter, Gauge, Histogram, values

        self.directory = Path(os.environ[ENV])
        self.directory.mkdir(parents=True, exist_ok=True)
        self.multiprocess = hasattr(values.ValueClass, "_multiprocess")
        self._forget_dead()
        self.registry = CollectorRegistry()
        reg: dict[str, Any] = {"registry": self.registry}
        self.requests = Counter("phaseplan_http_requests", "HTTP requests answered.",
                                ["method", "route", "status"], **reg)
        self.latency = Histogram("phaseplan_http_request_duration_seconds",
                                 "Request latency (s).", ["method", "route"],
                                 buckets=BUCKETS, **reg)
        self.solves = Counter("phaseplan_solves", "Plans computed, by method and status.",
                              ["method", "status"], **reg)
        self.solve_seconds = Counter("phaseplan_solve_seconds", "Planner compute time (s).",
                                     ["method"], **reg)
        self.solve_latency = Histogram("phaseplan_solve_duration_seconds",
                                       "One method's compute time per plan (s).", ["method"],
                                       buckets=BUCKETS, **reg)
        live: dict[str, Any] = {**reg, "multiprocess_mode": "livesum"}
        self.queued = Gauge("phaseplan_jobs_queued", "Jobs waiting for a worker.", **live)
        self.workers = Gauge("phaseplan_job_workers", "Job worker processes by state.",
                             ["state"], **live)
        self.alive = Gauge("phaseplan_job_workers_alive", "Job worker processes alive.", **live)
        self.processes = Gauge("phaseplan_processes", "Service processes serving.", **live)
        self.processes.set(1)
        self._stop = threading.Event()

    def _forget_dead(self) -> None:
        """Drop the live gauges of service processes that have died (their counters
        stay: totals survive a worker's restart)."""
        if not self.multiprocess:
            return
        from prometheus_client import multiprocess

        for path in self.directory.glob("gauge_live*_*.db"):
            m = _LIVE_FILE.match(path.name)
            if m and not _alive(int(m.group(1))):
                multiprocess.mark_process_dead(int(m.group(1)), str(self.directory))

    def observe_request(self, method: str, route: str, status: int, seconds: float) -> None:
        self.requests.labels(method, route, str(status)).inc()
        self.latency.labels(method, route).observe(seconds)

    def observe_solve(self, method: str, status: str, seconds: float) -> None:
        self.solves.labels(method, status).inc()
        self.solve_seconds.labels(method).inc(seconds)
        self.solve_latency.labels(method).observe(seconds)

    def set_state(self, state: Mapping[str, float]) -> None:
        """This process's gauges: ``queued``, ``alive`` and every WORKER_STATES count."""
        self.queued.set(state.get("queued", 0))
        self.alive.set(state.get("alive", 0))
        for s in WORKER_STATES:
            self.workers.labels(s).set(state.get(s, 0))

    def keep_updated(self, state: Callable[[], Mapping[str, float]],
                     every: float = 1.0) -> None:
        """Refresh this process's gauges every ``every`` s (a daemon thread), so a
        scrape answered by another process sees them."""
        def loop() -> None:
            while not self._stop.wait(every):
                self.set_state(state())

        threading.Thread(target=loop, daemon=True, name="phaseplan-metrics").start()

    def stop(self) -> None:
        """This process stops serving: its live gauges leave the sums."""
        self._stop.set()
        if self.multiprocess:
            from prometheus_client import multiprocess

            multiprocess.mark_process_dead(os.getpid(), str(self.directory))

    def render(self, state: Mapping[str, float] | None = None) -> bytes:
        """The exposition text of every process (this one's gauges from ``state``)."""
        from prometheus_client import CollectorRegistry, generate_latest, multiprocess

        if state is not None:
            self.set_state(state)
        if not self.multiprocess:
            return generate_latest(self.registry)
        registry = CollectorRegistry()
        multiprocess.MultiProcessCollector(registry, path=str(self.directory))
        return generate_latest(registry)


def clear(directory: Path) -> None:
    """Empty the folder before the service's processes start (``phaseplan serve``)."""
    directory.mkdir(parents=True, exist_ok=True)
    for path in directory.glob("*.db"):
        path.unlink(missing_ok=True)
