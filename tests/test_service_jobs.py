"""The job runner: hard time limit (the worker process is killed), 503 +
Retry-After when the queue is full, cancel of a queued job."""

from __future__ import annotations

import time
import warnings
from collections.abc import Iterator
from pathlib import Path

import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings
from tests import service_cases as cases


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = Path(tmp_path_factory.mktemp("jobs")) / "db.sqlite3"
    settings = Settings(db_path=db, job_workers=1, job_queue_size=1, solve_time_limit=1.0)
    with TestClient(create_app(settings)) as c:
        yield c


def _wait(api: TestClient, job_id: str, states: tuple[str, ...], timeout: float = 30) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = api.get(f"/jobs/{job_id}").json()
        if job["status"] in states:
            return job
        time.sleep(0.02)
    raise AssertionError(f"{job_id}: {job}")


def test_hard_limit_queue_full_and_cancel(api: TestClient) -> None:
    slow = cases.slow_optimal()
    first = api.post("/plans", json=slow)
    assert first.status_code == 202, first.text
    _wait(api, first.json()["id"], ("running",))
    second = api.post("/plans", json=slow)
    assert second.status_code == 202
    assert api.get(f"/jobs/{second.json()['id']}").json()["status"] == "queued"
    third = api.post("/plans", json=slow)
    assert third.status_code == 503, third.text
    assert third.json()["code"] == "busy" and third.headers["retry-after"] == "1"
    cancelled = api.delete(f"/jobs/{second.json()['id']}")
    assert cancelled.status_code == 200 and cancelled.json()["status"] == "cancelled"
    failed = _wait(api, first.json()["id"], ("failed", "succeeded"))
    # an IPOPT build with torque limits takes seconds; the 1 s hard limit kills it
    assert failed["status"] == "failed", failed
    assert failed["error"]["code"] == "solver_timeout"
    assert api.get("/health").json() == {"status": "ok"}
    # the slot gets a fresh worker process: a quick job still runs afterwards
    ok = api.post("/plans", params={"wait": 30}, json=cases.optimal())
    if ok.status_code == 202:  # a loaded machine: the fresh worker outlasts the wait
        done = _wait(api, ok.json()["id"], ("succeeded", "failed"), timeout=120)
        assert done["status"] == "succeeded", done
        ok = api.get(f"/plans/{done['plan_id']}")
    assert ok.status_code in (200, 201), ok.text
    assert ok.json()["plans"]["optimal"]["status"] == "ok"
    ready = api.get("/ready").json()
    assert ready["database"] and ready["workers"] == 1
    # every job above has finished: the runner keeps no per-job events for them
    runner = api.app.state.jobs  # type: ignore[attr-defined]
    deadline = time.monotonic() + 10
    while (runner.done_events or runner.cancel_events) and time.monotonic() < deadline:
        time.sleep(0.02)  # the runner thread forgets a job just after recording it
    assert not runner.done_events and not runner.cancel_events, (
        list(runner.done_events), list(runner.cancel_events))


def test_prebuild_setting_and_worker_initializer() -> None:
    """PHASEPLAN_PREBUILD parses to (robot, waypoints) pairs (bad items are a settings
    error); the job worker initializer builds exactly that torque-limited solver, so the
    first job of that shape finds it cached, and loads the planner kernels."""
    import numpy as np
    from pydantic import ValidationError

    from dynamics import robots
    from planners import jit
    from planners.optimal import solver as optimal_solver
    from planners.optimal.nlp import TORQUE_SEGMENTS
    from planners.problem import Limits, Problem, Waypoint
    from service import slots

    assert Settings(prebuild=" puma560:2, ur5:5 ").prebuild_shapes() == (
        ("puma560", 2), ("ur5", 5))
    assert Settings().prebuild_shapes() == ()
    for bad in ("puma560", "puma560:1", ":3", "puma560:x"):
        with pytest.raises(ValidationError):
            Settings(prebuild=bad)
    slots._warm((("puma560", 2),))
    arm = robots.get("puma560")
    wp = Waypoint(np.full(6, 0.1), np.zeros(6))
    prob = Problem(arm, (wp, wp), Limits.from_arm(arm), torque_limits=True)
    _, fresh = optimal_solver.solver(prob, TORQUE_SEGMENTS, 10.0)
    assert not fresh  # built by the initializer, not by this call
    assert jit.warm_up() == jit.BACKEND


def test_ready_waits_for_the_planner_warm_up(tmp_path: Path) -> None:
    """/ready is 503 "starting" until the lifespan's warm-up thread has loaded the
    planner kernels, then 200 (no job workers asked for here)."""
    app = create_app(Settings(db_path=tmp_path / "db.sqlite3", start_workers=False))
    with TestClient(app) as c:
        assert app.state.warm.wait(120)
        r = c.get("/ready")
        assert r.status_code == 200 and r.json()["status"] == "ok", r.text
        app.state.warm.clear()
        r = c.get("/ready")
        assert r.status_code == 503 and r.json()["status"] == "starting"
        assert r.headers["retry-after"] == "1"


def test_job_workers_run_at_lower_priority(tmp_path: Path) -> None:
    """PHASEPLAN_JOB_NICE (10 by default) is added to each job worker's niceness, so on
    busy cores the service's own requests run before IPOPT jobs."""
    import os

    app = create_app(Settings(db_path=tmp_path / "db.sqlite3", job_workers=1))
    with TestClient(app):
        proc = app.state.jobs.slots[0].proc
        want = min(19, os.getpriority(os.PRIO_PROCESS, 0) + 10)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if os.getpriority(os.PRIO_PROCESS, proc.pid) == want:
                break
            time.sleep(0.05)
        assert os.getpriority(os.PRIO_PROCESS, proc.pid) == want
