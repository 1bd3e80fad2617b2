"""GET /plans/{id}/trajectory as a servo meets it: a header (plan, method, time
base), and effort when the plan was made with options.dynamics — equal to
Pinocchio's inverse dynamics at every sample (the robot with the request's
payload), or Paul's D q̈ + E of the segment start once the robot has changed."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import oracle, payload, robots
from dynamics.model import Arm
from service import trajectory, userarms
from service.app import create_app
from service.settings import Settings
from tests import service_cases as cases
from tests.test_robots_resource import PLAN, two_link

PAYLOAD = {"mass": 1.5, "com": [0.0, 0.0, 0.04], "inertia": [2e-3, 2e-3, 1e-3]}


@pytest.fixture()
def api(tmp_path: Path) -> Iterator[TestClient]:
    with TestClient(create_app(Settings(db_path=tmp_path / "db.sqlite3",
                                        start_workers=False))) as c:
        yield c


def _rnea(arm: Arm, pts: list[dict[str, Any]]) -> np.ndarray:
    o = oracle.for_arm(arm)
    return np.array([o.rnea(np.array(p["positions"]), np.array(p["velocities"]),
                            np.array(p["accelerations"])) for p in pts])


@pytest.mark.parametrize("with_payload", [False, True])
def test_effort_is_inverse_dynamics_at_every_sample(api: TestClient, with_payload: bool,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(trajectory, "CHUNK", 7)  # several batched calls, joined
    opts = {"dynamics": True, **({"payload": PAYLOAD} if with_payload else {})}
    pid = api.post("/plans", json=cases.switching(**opts)).json()["id"]
    r = api.get(f"/plans/{pid}/trajectory", params={"dt": 0.05})
    assert r.status_code == 200, r.text
    doc = r.json()
    head = doc["header"]
    assert (head["plan_id"], head["method"], head["dt"], head["effort"]) == \
        (pid, "switching", 0.05, "recurrence")
    assert head["duration"] == doc["points"][-1]["time_from_start"]
    assert head["joint_names"] == doc["joint_names"] == robots.get("puma560").joint_names
    arm = robots.get("puma560")
    if with_payload:
        arm = arm.with_payload(payload.from_inertia(PAYLOAD["mass"], PAYLOAD["com"],
                                                    PAYLOAD["inertia"]))
    tau = np.array([p["effort"] for p in doc["points"]])
    np.testing.assert_allclose(tau, _rnea(arm, doc["points"]), rtol=1e-8, atol=1e-8)


def test_no_effort_without_dynamics(api: TestClient) -> None:
    pid = api.post("/plans", json=cases.switching()).json()["id"]
    doc = api.get(f"/plans/{pid}/trajectory").json()
    assert doc["header"]["effort"] is None
    assert all(p["effort"] is None for p in doc["points"])
    assert doc["joint_names"] == robots.get("puma560").joint_names


def test_effort_from_the_stored_terms_after_the_robot_changed(api: TestClient) -> None:
    assert api.post("/robots", json={"name": "arm", **two_link()}).status_code == 201
    pid = api.post("/plans", json={"robot": "arm", **PLAN,
                                   "options": {"dynamics": True}}).json()["id"]
    arm_before = userarms.build({"name": "arm", **two_link()}).arm  # as uploaded
    assert api.put("/robots/arm", json=two_link(0.7, 0.3)).status_code == 200
    stored = api.get(f"/plans/{pid}").json()["plans"]["switching"]
    doc = api.get(f"/plans/{pid}/trajectory", params={"dt": 0.01}).json()
    assert doc["header"]["effort"] == "segment_terms"
    starts = {round(s["t"], 12) for s in stored["segments"]}
    at_starts = [p for p in doc["points"] if round(p["time_from_start"], 12) in starts]
    assert at_starts  # t = 0 at least
    got = np.array([p["effort"] for p in at_starts])
    np.testing.assert_allclose(got, _rnea(arm_before, at_starts), rtol=1e-8, atol=1e-8)
