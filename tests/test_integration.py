"""End to end against the real server (uvicorn subprocess on a loopback port)
through the generated client: plan, fetch, trajectory, plot, jobs (submit,
poll, cancel), restart and find the stored plan and the jobs' final states."""

from __future__ import annotations

import os
import signal
import time
from typing import Any

import httpx
import numpy as np
import pytest

from tests import service_cases as cases
from tests.service_fixtures import Server, client, server

__all__ = ["client", "server"]
pytestmark = pytest.mark.integration


def _poll(client: Any, job_id: str, until: tuple[str, ...], timeout: float = 60.0) -> Any:
    from phaseplan_client.api.jobs import get_job

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = get_job.sync(job_id, client=client)
        if job.status in until:
            return job
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} still {job.status} after {timeout} s")


def test_plan_fetch_trajectory_plot(client: Any) -> None:
    from phaseplan_client.api.plans import create_plan, get_plan, plot_png, trajectory
    from phaseplan_client.models import PlanRequest, PlanResponse

    resp = create_plan.sync_detailed(client=client, body=PlanRequest.from_dict(
        cases.switching(dynamics=True)))
    assert resp.status_code == 201, resp.content
    plan = resp.parsed
    assert isinstance(plan, PlanResponse)
    again = get_plan.sync(plan.id, client=client)
    assert again.to_dict() == plan.to_dict()
    sw = plan.plans["switching"]
    assert sw.status == "ok"
    traj = trajectory.sync(plan.id, client=client, dt=0.02)
    assert traj.points[-1].time_from_start == pytest.approx(sw.duration)
    np.testing.assert_allclose(traj.points[-1].positions, cases.Q2, atol=1e-9)
    png = plot_png.sync(plan.id, client=client)
    assert png.payload.read()[:4] == b"\x89PNG"


def test_job_submit_poll_and_restart(server: Server, client: Any) -> None:
    from phaseplan_client.api.jobs import cancel_job, get_job
    from phaseplan_client.api.plans import create_plan, get_plan
    from phaseplan_client.models import JobOut, PlanRequest

    resp = create_plan.sync_detailed(client=client, body=PlanRequest.from_dict(cases.optimal()))
    assert resp.status_code == 202, resp.content
    assert resp.headers["location"].startswith("/jobs/") and "retry-after" in resp.headers
    job = resp.parsed
    assert isinstance(job, JobOut)
    done = _poll(client, job.id, ("succeeded", "failed"))
    assert done.status == "succeeded", done.to_dict()
    plan = get_plan.sync(done.plan_id, client=client)
    opt, sw = plan.plans["optimal"], plan.plans["switching"]
    assert opt.status == "ok" and sw.status == "ok"
    # the two methods solve the same minimum-time problem: durations agree closely
    assert opt.duration == pytest.approx(sw.duration, rel=0.05), (opt.duration, sw.duration)

    slow = create_plan.sync_detailed(client=client,
                                     body=PlanRequest.from_dict(cases.slow_optimal()))
    assert slow.status_code == 202
    slow_id = slow.parsed.id
    _poll(client, slow_id, ("running",), 30)
    t0 = time.perf_counter()
    assert httpx.get(server.url + "/health", timeout=5).json() == {"status": "ok"}
    health_latency = time.perf_counter() - t0
    cancelled = cancel_job.sync(slow_id, client=client)
    assert cancelled.status == "cancelled"

    server.restart()
    assert get_plan.sync(done.plan_id, client=client).to_dict() == plan.to_dict()
    assert get_job.sync(job.id, client=client).status == "succeeded"
    assert get_job.sync(slow_id, client=client).status == "cancelled"
    print(f"/health latency while an IPOPT job ran: {health_latency * 1e3:.1f} ms")


def test_running_job_survives_graceful_restart_and_crash_marks_failed(server: Server,
                                                                      client: Any) -> None:
    from phaseplan_client.api.jobs import cancel_job, get_job
    from phaseplan_client.api.plans import create_plan
    from phaseplan_client.models import PlanRequest

    body = PlanRequest.from_dict(cases.slow_optimal())
    job_id = create_plan.sync_detailed(client=client, body=body).parsed.id
    _poll(client, job_id, ("running",), 30)
    server.restart()  # graceful: the running job goes back to the queue and resumes
    assert get_job.sync(job_id, client=client).status in ("queued", "running")
    _poll(client, job_id, ("running",), 30)
    assert server.proc is not None
    os.kill(server.proc.pid, signal.SIGKILL)  # a crash: nobody puts the job back
    server.proc.wait(10)
    server.start()
    failed = get_job.sync(job_id, client=client)
    assert failed.status == "failed", failed.to_dict()
    assert "stopped" in failed.error["detail"]
    assert cancel_job.sync_detailed(job_id, client=client).status_code == 409


def test_oversized_and_nan_bodies_on_the_wire(server: Server) -> None:
    big = b'{"robot": "' + b"x" * (50 * 2**20) + b'"}'
    r = httpx.post(server.url + "/plans", content=big,
                   headers={"content-type": "application/json"}, timeout=60)
    assert r.status_code == 413 and r.json()["code"] == "body_too_large"
    nan = b'{"robot": "puma560", "waypoints": [{"q": [NaN,0,0,0,0,0]}, {"q": [0,0,0,0,0,0]}]}'
    r = httpx.post(server.url + "/plans", content=nan,
                   headers={"content-type": "application/json"}, timeout=10)
    assert r.status_code == 422 and r.json()["code"] == "validation_error"
    assert httpx.get(server.url + "/health", timeout=5).json() == {"status": "ok"}
