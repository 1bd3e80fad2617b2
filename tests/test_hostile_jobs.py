"""Issue 17 finding 1: no stale robots in job workers. A job plans with the robot
definition its request was validated against (stored with the job, identified by its
content hash), whatever PUT, DELETE or re-POST happens before it runs; a request naming
another hash than the robot's is 409 robot_changed. In-process app with one real job
worker process; the job runner is held at a gate so the robot changes between the
submission and the run (the issue's race, made deterministic)."""

from __future__ import annotations

import threading
import time
import warnings
from collections.abc import Iterator
from typing import Any

import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings
from service.worker import run_request


def _dh(velocity: float, dof: int = 2) -> dict[str, Any]:
    return {"dh": {"rows": [{"a": 0.4, "mass": 1.0, "max_velocity": velocity}] +
                   [{"a": 0.3, "mass": 0.5, "max_velocity": velocity}] * (dof - 1)}}


def _job_request(dof: int = 2) -> dict[str, Any]:
    return {"robot": "stale", "waypoints": [{"q": [0.0] * dof}, {"q": [1.0, -0.5] + [0.0] * (
        dof - 2)}], "methods": ["switching", "topp"], "options": {"allowed_planning_time": 20}}


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("jobs") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, job_nice=0))) as c:
        yield c


@pytest.fixture
def gate(api: TestClient, monkeypatch: pytest.MonkeyPatch) -> Iterator[threading.Event]:
    """Jobs wait at this gate before the runner reads them."""
    runner = api.app.state.jobs  # type: ignore[attr-defined]
    opened = threading.Event()
    original = runner._run

    def gated(slot: Any, job_id: str) -> None:
        opened.wait(120)
        original(slot, job_id)

    monkeypatch.setattr(runner, "_run", gated)
    yield opened
    opened.set()


def _finished(api: TestClient, job_id: str, timeout: float = 240.0) -> dict[str, Any]:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        job = api.get(f"/jobs/{job_id}").json()
        if job["status"] not in ("queued", "running"):
            return dict(job)
        time.sleep(0.2)
    raise AssertionError(f"job {job_id} still running")


@pytest.mark.parametrize("change", ["lower_velocity", "other_dof", "delete_and_repost"])
def test_job_plans_with_the_definition_it_was_submitted_with(
        api: TestClient, gate: threading.Event, change: str) -> None:
    api.delete("/robots/stale")
    created = api.post("/robots", json={"name": "stale", **_dh(2.0)})
    assert created.status_code == 201, created.text
    submitted_hash = created.json()["content_hash"]
    r = api.post("/plans", json=_job_request())
    assert r.status_code == 202, r.text
    job_id = r.json()["id"]
    if change == "lower_velocity":  # the issue: 4x lower, the job planned 4x over it
        assert api.put("/robots/stale", json=_dh(0.5)).status_code == 200
    elif change == "other_dof":  # the issue: accepted, then failed
        assert api.put("/robots/stale", json=_dh(0.5, dof=3)).status_code == 200
    else:
        assert api.delete("/robots/stale").status_code == 204
        assert api.post("/robots", json={"name": "stale", **_dh(0.5)}).status_code == 201
    now = api.get("/robots/stale").json()
    assert now["content_hash"] != submitted_hash
    gate.set()
    job = _finished(api, job_id)
    assert job["status"] == "succeeded", job
    plan = api.get(f"/plans/{job['plan_id']}").json()
    assert plan["robot_hash"] == submitted_hash
    assert plan["limits"]["max_velocity"] == [2.0, 2.0]  # the submitted robot's, not 0.5
    for method in ("switching", "topp"):
        p = plan["plans"][method]
        assert p["status"] == "ok", (method, p["reason"])
        assert all(len(s["q"]) == 2 for s in p["segments"])
    # a request written for the submitted robot is refused now, sync and job alike
    for methods in (["switching"], ["switching", "topp"]):
        stale = {**_job_request(now["dof"]), "methods": methods, "robot_hash": submitted_hash}
        r = api.post("/plans", json=stale)
        assert r.status_code == 409 and r.json()["code"] == "robot_changed", r.text
        assert r.json()["values"]["current"] == now["content_hash"]
    current = {**_job_request(now["dof"]), "methods": ["switching"],
               "robot_hash": now["content_hash"]}
    assert api.post("/plans", json=current).status_code == 201


def test_worker_refuses_a_definition_that_builds_another_hash() -> None:
    """A job whose stored definition no longer builds to the hash it was submitted
    with (a library upgrade changed the model) fails cleanly, planning nothing."""
    row = {"name": "stale", "definition": {"name": "stale", **_dh(2.0)},
           "content_hash": "0123456789abcdef01234567", "created": 0.0, "updated": 0.0}
    out = run_request({**_job_request(), "methods": ["switching"],
                       "robot_hash": "0123456789abcdef01234567"}, row, "job1")  # type: ignore[arg-type]
    assert out["status"] == "error"
    assert out["error"]["code"] == "robot_changed" and out["error"]["status"] == 409


def test_job_with_a_long_solver_build_answers_within_its_time(api: TestClient) -> None:
    """Finding 5: 40 waypoints, torque limits, 2 s allowed per method. The job used to
    be killed at its hard limit (the IPOPT build, ~2 min, was not counted); now it
    succeeds with the switching plan and an optimal "timeout" that says why."""
    from tests.test_optimal_deadline import _waypoints

    req = {"robot": "puma560", "waypoints": _waypoints("puma560", 40),
           "methods": ["switching", "optimal"],
           "options": {"torque_limits": True, "allowed_planning_time": 2.0}}
    r = api.post("/plans", json=req)
    assert r.status_code == 202, r.text[:300]
    job = _finished(api, r.json()["id"], timeout=110.0)  # below the 120 s hard limit
    assert job["status"] == "succeeded", job
    plan = api.get(f"/plans/{job['plan_id']}").json()
    assert plan["plans"]["switching"]["status"] == "ok"
    opt = plan["plans"]["optimal"]
    assert opt["status"] == "timeout" and opt["duration"] is None
    assert "allowed_planning_time" in opt["reason"]


def test_ready_stays_ready_while_a_job_worker_restarts(api: TestClient) -> None:
    """Finding 8: cancelling (or timing out) a job restarts its worker process; /ready
    used to answer 503 for the 7-10 s of the restart although plans were served. Now it
    stays 200 and reports the worker as "starting" beside it; switching plans work."""
    from tests import service_cases as cases

    end = time.monotonic() + 120
    while api.get("/ready").json()["job_workers"] != "ready":  # the first start
        assert time.monotonic() < end
        time.sleep(0.1)
    job = api.post("/plans", json=cases.slow_optimal()).json()
    end = time.monotonic() + 60
    while api.get(f"/jobs/{job['id']}").json()["status"] != "running":
        assert time.monotonic() < end
        time.sleep(0.05)
    assert api.delete(f"/jobs/{job['id']}").json()["status"] == "cancelled"
    states = []
    end = time.monotonic() + 120
    while time.monotonic() < end:
        r = api.get("/ready")
        assert r.status_code == 200, r.text
        states.append(r.json()["job_workers"])
        if states[-1] == "ready" and "starting" in states:
            break
        assert api.post("/plans", json=cases.switching()).status_code == 201
        time.sleep(0.05)
    assert "starting" in states and states[-1] == "ready", states[-5:]
    doc = api.get("/ready").json()
    assert doc["workers"] == doc["workers_wanted"] == 1 and doc["job_reason"] == ""
