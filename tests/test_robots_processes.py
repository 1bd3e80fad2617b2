"""Two REAL service processes on one database (as ``uvicorn --workers 2`` runs):
a robot stored, replaced (PUT) or deleted through one is seen at once by the
other, by its synchronous plans and by its job worker process, which planned
with the old definition just before (its cache is keyed by content hash)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from typing import Any

import httpx
import numpy as np
import pytest

from tests.service_fixtures import Server

pytestmark = pytest.mark.integration


def two_link(a1: float, vmax: float) -> dict[str, Any]:
    return {"dh": {"rows": [
        {"a": a1, "mass": 1.0, "com": [-a1 / 2, 0, 0], "inertia": [0.01, 0.02, 0.02],
         "max_velocity": vmax},
        {"a": 0.4, "mass": 0.5, "com": [-0.2, 0, 0], "inertia": [0.01, 0.01, 0.01],
         "max_velocity": vmax}]}}


REQUEST = {"robot": "shared", "waypoints": [{"q": [0.0, 0.0]}, {"q": [0.8, -0.6]}]}


@pytest.fixture(scope="module")
def pair(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Server, Server]]:
    db = tmp_path_factory.mktemp("pair") / "phaseplan.sqlite3"
    a = Server(db, PHASEPLAN_START_WORKERS="false")
    b = Server(db, PHASEPLAN_JOB_WORKERS="1")
    a.start()
    try:
        b.start()
        try:
            b.wait_ready(120)
            yield a, b
        finally:
            b.stop()
    finally:
        a.stop()


def _job_plan(server: Server) -> dict[str, Any]:
    """A plan made in the job worker process (topp makes the request a job)."""
    r = httpx.post(server.url + "/plans", params={"wait": 60},
                   json={**REQUEST, "methods": ["switching", "topp"]}, timeout=90)
    assert r.status_code in (201, 202), r.text
    if r.status_code == 202:
        job_id, deadline = r.json()["id"], time.monotonic() + 120
        while (job := httpx.get(f"{server.url}/jobs/{job_id}").json())["status"] in (
                "queued", "running"):
            assert time.monotonic() < deadline, job
            time.sleep(0.2)
        assert job["status"] == "succeeded", job
        r = httpx.get(f"{server.url}/plans/{job['plan_id']}")
    body = r.json()
    assert body["plans"]["topp"]["status"] == "ok", body["plans"]["topp"]
    return body


def test_put_and_delete_in_one_process_are_seen_by_the_other(pair: tuple[Server, Server]
                                                             ) -> None:
    a, b = pair
    r = httpx.post(a.url + "/robots", json={"name": "shared", **two_link(0.5, 2.0)})
    assert r.status_code == 201, r.text
    old = r.json()["content_hash"]
    assert httpx.get(b.url + "/robots/shared").json()["content_hash"] == old
    before = _job_plan(b)  # the job worker builds and caches the old arm
    assert before["robot_hash"] == old and before["limits"]["max_velocity"] == [2.0, 2.0]
    r = httpx.put(a.url + "/robots/shared", json=two_link(0.9, 1.0))
    assert r.status_code == 200, r.text
    new = r.json()["content_hash"]
    assert new != old and httpx.get(b.url + "/robots/shared").json()["content_hash"] == new
    fk = httpx.post(b.url + "/kinematics/forward", json={"robot": "shared", "q": [0.0, 0.0]})
    np.testing.assert_allclose(fk.json()["hand"]["position"], [1.3, 0.0, 0.0], atol=1e-12)
    sync = httpx.post(b.url + "/plans", json=REQUEST).json()
    assert sync["robot_hash"] == new and sync["limits"]["max_velocity"] == [1.0, 1.0]
    after = _job_plan(b)
    assert after["robot_hash"] == new and after["limits"]["max_velocity"] == [1.0, 1.0]
    topp = after["plans"]["topp"]["segments"]
    assert max(abs(v) for s in topp for v in s["qd"]) <= 1.0 + 1e-6  # the new limit holds
    assert httpx.delete(a.url + "/robots/shared").status_code == 204
    r = httpx.post(b.url + "/plans", json=REQUEST)
    assert r.status_code == 404 and r.json()["code"] == "unknown_robot", r.text
    assert httpx.get(f"{b.url}/plans/{after['id']}").json()["robot_hash"] == new
