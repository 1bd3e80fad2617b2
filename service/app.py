"""The ASGI application: ``create_app(settings)`` and the default ``app``.

Middleware (outermost first): request id (``X-Request-ID``), metrics (counts and latency per route
template), API key (every route but /health when ``PHASEPLAN_API_KEY`` is
set), body size limit (``PHASEPLAN_MAX_BODY_BYTES``, 413). /docs serves
Swagger UI from the installed ``swagger-ui-bundle`` package, offline.
"""

from __future__ import annotations

import logging
import secrets
import threading
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any, Literal

from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, PlainTextResponse, Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service import docs, errors, examples, spec_extras, userarms
from service.jobs import JobRunner
from service.lanes import Lanes
from service.metrics import CONTENT_TYPE, Metrics
from service.metrics import folder as metrics_folder
from service.requestid import RequestIdMiddleware
from service.retention import Sweeper
from service.routes import (
    dynamics,
    jobs,
    kernel,
    kinematics,
    plan_store,
    plans,
    robots,
    typical,
)
from service.schemas import Health, Ready
from service.settings import Settings
from service.startup import Startup, ensure_log_handler
from service.store import Store, StoredRobot

log = logging.getLogger("phaseplan.service")
DRAIN_LIMIT = 64 * 1024 * 1024  # read (and drop) at most this much of an oversized body


async def _send_problem(send: Send, body: dict[str, Any], headers: dict[str, str]) -> None:
    resp = JSONResponse(body, status_code=body["status"], media_type=errors.MEDIA_TYPE,
                        headers=headers)
    await send({"type": "http.response.start", "status": resp.status_code,
                "headers": resp.raw_headers})
    await send({"type": "http.response.body", "body": resp.body})


class GuardMiddleware:
    """API key check and body size limit, before any routing or parsing."""

    def __init__(self, app: ASGIApp, settings: Settings) -> None:
        self.app, self.settings = app, settings
        key = settings.api_key
        self.key = None if key is None else key.get_secret_value().encode()

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        if self.key is not None and scope["path"] != "/health":
            auth = headers.get(b"authorization", b"")
            if not (auth.startswith(b"Bearer ") and secrets.compare_digest(auth[7:], self.key)):
                await _send_problem(send, errors.problem_body(
                    "unauthorized", "send 'Authorization: Bearer <key>'"),
                    {"WWW-Authenticate": "Bearer"})
                return
        limit = self.settings.max_body_bytes
        length = headers.get(b"content-length")
        if length is not None and length.isdigit() and int(length) > limit:
            await self._reject(receive, send, int(length))
            return
        chunks, total, more = [], 0, True
        while more:
            msg = await receive()
            if msg["type"] != "http.request":
                break
            chunk = msg.get("body", b"")
            total += len(chunk)
            if total > limit:
                await self._reject(receive, send, total, drain=msg.get("more_body", False))
                return
            chunks.append(chunk)
            more = msg.get("more_body", False)
        body = b"".join(chunks)
        done = False

        async def replay() -> Message:
            nonlocal done
            if not done:
                done = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        await self.app(scope, replay, send)

    async def _reject(self, receive: Receive, send: Send, size: int, drain: bool = True) -> None:
        read = 0
        while drain and read < DRAIN_LIMIT:
            msg = await receive()
            read += len(msg.get("body", b""))
            if msg["type"] != "http.request" or not msg.get("more_body", False):
                break
        await _send_problem(send, errors.problem_body(
            "body_too_large", f"the body has at least {size} bytes; the limit is "
            f"{self.settings.max_body_bytes}", limit=self.settings.max_body_bytes), {})


class MetricsMiddleware:
    def __init__(self, app: ASGIApp, metrics: Metrics) -> None:
        self.app, self.metrics = app, metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start, status = time.perf_counter(), [500]

        async def send_wrapper(msg: Message) -> None:
            if msg["type"] == "http.response.start":
                status[0] = msg["status"]
            await send(msg)

        try:
            await self.app(scope, receive, send_wrapper)
        finally:
            route = scope.get("route")
            path = getattr(route, "path", None) or "unmatched"
            self.metrics.observe_request(scope["method"], path, status[0],
                                         time.perf_counter() - start)


def _meta_routes(app: FastAPI) -> None:
    @app.get("/health", response_model=Health, tags=["service"])
    async def health() -> Health:
        """Liveness: answers while the process runs (no auth)."""
        # async: answered on the event loop, never queued behind the request thread
        # pool (sync plans and ?wait= job waits hold its threads)
        return Health(status="ok")

    @app.head("/health", tags=["service"], response_class=Response,
              responses={200: {"description": "alive (no body)"}})
    async def health_head() -> Response:
        """Liveness without a body (load balancers' HEAD probes)."""
        return Response(status_code=200)

    @app.get("/ready", response_model=Ready, tags=["service"],
             responses={503: {"model": Ready, "description": "not ready"}})
    def ready(request: Request) -> Any:
        """Readiness: this process can serve plans (the database answers, the planner's
        compiled kernels are loaded here). The job workers' state is reported beside it
        (``job_workers``): a worker restarting after a cancelled or timed-out job does
        not make the instance unready; jobs wait in the queue meanwhile."""
        st = request.app.state
        db = st.store.ping()
        workers = st.jobs.workers_ready
        want = st.settings.job_workers if st.settings.start_workers else 0
        reason = st.startup.reason(db)
        ok = not reason
        jobs: Literal["ready", "starting", "none"] = "none" if want == 0 and workers == 0 \
            else ("ready" if workers >= want else "starting")
        body = Ready(status="ok" if ok else "starting", database=db, workers=workers,
                     queued=st.jobs.queue.qsize(), reason=reason, job_workers=jobs,
                     workers_wanted=want, job_reason=st.startup.job_reason(workers, want))
        return body if ok else JSONResponse(body.model_dump(), status_code=503,
                                            headers={"Retry-After": "1"})

    @app.get("/metrics", response_class=PlainTextResponse, tags=["service"],
             responses={200: {"content": {"text/plain": {}}}})
    def metrics(request: Request) -> PlainTextResponse:
        """Prometheus text exposition: the totals of every process of this service
        (prometheus-client, multiprocess mode)."""
        st = request.app.state
        text = st.metrics.render(_job_state(st.jobs, st.settings))
        return PlainTextResponse(text, media_type=CONTENT_TYPE)


def _job_state(runner: JobRunner, settings: Settings) -> dict[str, float]:
    """This process's job queue depth and job workers by state (for the gauges)."""
    alive, ready, busy = runner.workers_alive, runner.workers_ready, len(runner.running)
    want = settings.job_workers if settings.start_workers else alive
    return {"queued": runner.queue.qsize(), "alive": alive, "busy": busy,
            "ready": max(ready - busy, 0), "starting": max(alive - ready, 0),
            "dead": max(want - alive, 0)}


def _own_error_body(resp: dict[str, Any]) -> bool:
    """An error response declared with its own JSON model (/ready's 503 answers its
    Ready document), which the spec keeps as it is."""
    ref = resp.get("content", {}).get("application/json", {}).get("schema", {}).get("$ref", "")
    return bool(ref) and not ref.endswith(("/ProblemDetails", "/HTTPValidationError"))


def _openapi(app: FastAPI) -> Any:
    """The spec with every error response as application/problem+json (ProblemDetails),
    except those declared with their own model."""
    from fastapi.openapi.utils import get_openapi

    def build() -> dict[str, Any]:
        if app.openapi_schema:
            return app.openapi_schema
        spec = get_openapi(title=app.title, version=app.version, description=app.description,
                           routes=app.routes)
        ref = {"$ref": "#/components/schemas/ProblemDetails"}
        for item in spec.get("paths", {}).values():
            for op in item.values():
                responses = op.setdefault("responses", {})
                for status, resp in responses.items():
                    if status[0] in "45" and not _own_error_body(resp):
                        resp["content"] = {errors.MEDIA_TYPE: {"schema": ref}}
                        if status == "422" and resp.get("description") == "Validation Error":
                            resp["description"] = "validation_error, ..."
        spec_extras.install(spec)  # framework errors, links
        schemas = spec.get("components", {}).get("schemas", {})
        for name in ("HTTPValidationError", "ValidationError"):
            schemas.pop(name, None)
        examples.install(spec)  # every request body's examples (service/examples.py)
        app.openapi_schema = spec
        return spec

    return build


def _lifespan(settings: Settings, store: Store, runner: JobRunner, metrics: Metrics,
              startup: Startup) -> Any:
    """The ASGI lifespan: stored robots built, the planner's kernels loaded in the
    background (the service answers at once; /ready says why it is not ready), the
    job workers, the retention sweep and the metrics gauges started; all stopped."""
    sweeper = Sweeper(store, settings)
    stopped = threading.Event()
    want = settings.job_workers if settings.start_workers else 0

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        for stored in store.robots():  # built once here, so a broken one is logged at start
            try:
                userarms.cached(stored)
            except Exception:
                log.exception("stored robot %s no longer loads", stored["name"])
        ensure_log_handler()
        threading.Thread(target=startup.watch, daemon=True, name="phaseplan-warm-up",
                         args=(lambda: runner.workers_ready >= want, stopped)).start()
        runner.start()
        sweeper.start()
        metrics.keep_updated(lambda: _job_state(runner, settings))
        yield
        stopped.set()
        metrics.stop()
        sweeper.stop()
        runner.stop()

    return lifespan


def create_app(settings: Settings | None = None) -> FastAPI:
    """A service instance; nothing starts until the ASGI lifespan runs."""
    settings = settings or Settings()
    store = Store(settings.db_path)
    metrics = Metrics(metrics_folder(settings.db_path, settings.metrics_dir))
    def robot_def(name: str) -> StoredRobot | None:
        """A user robot as stored now (a primary-key query, never a cached copy: another
        service process may have replaced it); handed to the job worker with the job."""
        return store.robot(name)

    def on_solves(solves: list[tuple[str, str, float]]) -> None:
        for m, s, sec in solves:
            metrics.observe_solve(m, s, sec)

    runner = JobRunner(settings, store, on_solves, robot_def)

    startup = Startup()
    lifespan = _lifespan(settings, store, runner, metrics, startup)

    app = FastAPI(title="phaseplan", version="0.1.0", lifespan=lifespan, docs_url=None,
                  redoc_url=None, generate_unique_id_function=lambda route: route.name,
                  description=(
                      "Time-optimal phase-plane trajectory planning for robot arms "
                      "(after R. C. Waters, Mechanical Arm Control, 1973). SI units. "
                      "Errors are RFC 9457 application/problem+json with a stable `code`."))
    app.state.settings, app.state.store, app.state.metrics = settings, store, metrics
    app.state.jobs, app.state.robot_defs, app.state.warm = runner, robot_def, startup.kernels
    app.state.startup = startup
    app.state.lanes = Lanes(settings)  # service/lanes.py: small and large switching plans
    app.state.sync_slots = app.state.lanes.small
    errors.install(app)
    app.openapi = _openapi(app)  # type: ignore[method-assign]
    for r in (robots, kernel, kinematics, dynamics, plans, plan_store, typical, jobs):
        app.include_router(r.router)
    _meta_routes(app)
    docs.install(app)
    app.add_middleware(GuardMiddleware, settings=settings)
    app.add_middleware(MetricsMiddleware, metrics=metrics)
    app.add_middleware(RequestIdMiddleware)  # outermost: every answer has X-Request-ID
    return app


def __getattr__(name: str) -> Any:
    """``service.app:app`` is built on first access (settings from the environment)."""
    if name == "app":
        globals()["app"] = create_app()
        return globals()["app"]
    raise AttributeError(name)
