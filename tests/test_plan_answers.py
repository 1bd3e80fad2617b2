"""Plan answers that explain themselves (issue 13): the top-level ``waypoints``
(q, qd as planned, the chosen components, the IK branch), a hand waypoint's
``branch`` and ``near``, null durations of methods without a plan, and start or
goal with free components refused. Checked against Pinocchio's forward
kinematics and an exact constant-acceleration integration written here."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from typing import Any

import httpx
import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import ik, ik_branch, oracle, robots
from dynamics.kinematics import hand_state
from planners.motion import Plan
from planners.pipeline import MethodResult
from service import codec
from service.app import create_app
from service.schemas import MethodPlan
from service.settings import Settings
from tests.service_fixtures import Server

START = [0.0, 0.8, -1.6, 0.0, 0.6, 0.0]
GOAL = [1.0, 0.4, -1.2, 0.5, 0.2, 1.0]
Q_HAND = np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.3])


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("answers") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as c:
        yield c


def _state_at(method_plan: dict[str, Any], t: float) -> tuple[np.ndarray, np.ndarray]:
    """(q, qd) at time t by integrating the answer's segments exactly."""
    segs = method_plan["segments"]
    seg = segs[-1]
    for s in segs:
        if s["t"] <= t < s["t"] + s["duration"]:
            seg = s
            break
    tau = t - seg["t"]
    q, qd, a = (np.array(seg[k]) for k in ("q", "qd", "qdd"))
    return q + qd * tau + 0.5 * a * tau * tau, qd + a * tau


def _pose(q: np.ndarray) -> dict[str, list[float]]:
    s = hand_state(robots.get("puma560"), q)
    return {"position": s.position.tolist(), "angles": s.angles.tolist()}


def test_waypoints_echo_what_was_planned(api: TestClient) -> None:
    via = [0.5, None, -0.3, 0.2, None, 0.1]
    req = {"robot": "puma560", "waypoints": [{"q": START}, {"q": via},
                                            {"hand": _pose(Q_HAND)}, {"q": GOAL}]}
    r = api.post("/plans", json=req)
    assert r.status_code == 201, r.text
    body = r.json()
    wps, plan = body["waypoints"], body["plans"]["switching"]
    assert [w["t"] for w in wps] == plan["waypoint_times"]
    assert [w["method"] for w in wps] == ["switching"] * 4
    assert [w["hand"] for w in wps] == [False, False, True, False]
    assert wps[1]["free_q"] == [1, 4] and wps[1]["free_qd"] == list(range(6))
    assert wps[0]["free_qd"] == [] and wps[3]["free_qd"] == []
    for w in wps:
        q, qd = _state_at(plan, w["t"])
        np.testing.assert_allclose(w["q"], q, atol=1e-9)
        np.testing.assert_allclose(w["qd"], qd, atol=1e-9)
    for j, v in enumerate(via):  # given components as asked; chosen ones within limits
        lim = body["limits"]
        if v is None:
            assert lim["min_position"][j] <= wps[1]["q"][j] <= lim["max_position"][j]
        else:
            assert wps[1]["q"][j] == pytest.approx(v, abs=1e-9)
    np.testing.assert_allclose(wps[0]["q"], START, atol=1e-12)
    np.testing.assert_allclose(wps[0]["qd"], 0.0, atol=1e-12)
    np.testing.assert_allclose(wps[3]["qd"], 0.0, atol=1e-9)
    arm = robots.get("puma560")  # the hand waypoint's q reaches the pose (Pinocchio)
    t = oracle.for_arm(arm).hand_transform(np.array(wps[2]["q"]))
    np.testing.assert_allclose(t[:3, 3], _pose(Q_HAND)["position"], atol=1e-8)
    assert wps[2]["branch"] is not None and wps[0]["branch"] is None


def test_hand_waypoint_branch_and_near(api: TestClient) -> None:
    arm = robots.get("puma560")
    pose = _pose(Q_HAND)
    sols = ik.solve(arm, np.array(pose["position"]), np.array(pose["angles"]))
    assert len(sols) >= 2
    for sol in sols:
        b = ik_branch.classify(arm, sol)
        assert b is not None
        for wp in ({"hand": pose, "branch": b.as_dict()}, {"hand": pose, "near": sol.tolist()}):
            r = api.post("/plans", json={"robot": "puma560",
                                         "waypoints": [{"q": START}, wp, {"q": GOAL}]})
            assert r.status_code == 201, r.text
            got = r.json()["waypoints"][1]
            assert got["branch"] == b.as_dict(), wp
            np.testing.assert_allclose(ik.joint_difference(arm, np.array(got["q"]), sol), 0.0,
                                       atol=1e-7, err_msg=str(wp))


@pytest.mark.parametrize(("waypoint", "pointer"), [
    ({"q": START, "branch": {"elbow": "up"}}, "/waypoints/1/branch"),
    ({"q": START, "near": START}, "/waypoints/1/near"),
    ({"hand": _pose(Q_HAND), "near": [0.0, 0.0]}, "/waypoints/1/near"),
])
def test_branch_and_near_errors(api: TestClient, waypoint: dict[str, Any], pointer: str) -> None:
    r = api.post("/plans", json={"robot": "puma560",
                                 "waypoints": [{"q": START}, waypoint, {"q": GOAL}]})
    assert r.status_code == 422, r.text
    assert r.json()["errors"][0]["pointer"] == pointer, r.json()


def test_no_elbow_choice_on_the_stanford_arm(api: TestClient) -> None:
    stan = robots.get("stanford")
    q = np.array([0.3, -0.2, 0.6, 0.2, 0.1, 0.0])
    s = hand_state(stan, q)
    r = api.post("/plans", json={"robot": "stanford", "waypoints": [
        {"q": [0.0, 0.0, 0.5, 0.0, 0.0, 0.0]},
        {"hand": {"position": s.position.tolist(), "angles": s.angles.tolist()},
         "branch": {"elbow": "up"}}, {"q": q.tolist()}]})
    assert r.status_code == 422, r.text
    assert r.json()["errors"][0]["pointer"] == "/waypoints/1/branch/elbow"


def test_unreachable_branch_names_the_reachable_ones(api: TestClient) -> None:
    arm = robots.get("puma560")
    pose = _pose(Q_HAND)
    sols = ik.solve(arm, np.array(pose["position"]), np.array(pose["angles"]))
    have = {tuple(ik_branch.classify(arm, s).as_dict().values()) for s in sols}  # type: ignore[union-attr]
    missing = next(c for c in [(a, e, w) for a in ("right", "left") for e in ("up", "down")
                               for w in ("noflip", "flip")] if c not in have)
    r = api.post("/plans", json={"robot": "puma560", "waypoints": [
        {"q": START}, {"hand": pose, "branch": dict(zip(("arm", "elbow", "wrist"), missing,
                                                        strict=True))}, {"q": GOAL}]})
    assert r.status_code == 422 and r.json()["code"] == "unreachable_pose", r.text
    assert r.json()["errors"][0]["pointer"] == "/waypoints/1/branch"
    assert "reachable:" in r.json()["detail"]


@pytest.mark.parametrize("where", [0, 2])
def test_free_start_or_goal_is_refused(api: TestClient, where: int) -> None:
    wps: list[dict[str, Any]] = [{"q": START}, {"q": [0.5] * 6}, {"q": GOAL}]
    wps[where] = {"q": [0.1, None, 0.0, 0.0, 0.0, 0.0]}
    r = api.post("/plans", json={"robot": "puma560", "waypoints": wps})
    assert r.status_code == 422, r.text
    assert "must be fully specified" in r.json()["detail"]
    assert r.json()["errors"][0]["pointer"] == f"/waypoints/{where}/q/1"


@pytest.mark.parametrize("status", ["timeout", "infeasible", "failed", "not_run"])
def test_a_method_without_a_plan_has_no_duration(status: str) -> None:
    plan = Plan.failed("optimal", status, "why", 0.25)  # type: ignore[arg-type]
    assert plan.duration == 0.0  # the library's
    entry = codec.method_plan(MethodResult(plan))
    assert entry["duration"] is None and entry["status"] == status
    assert MethodPlan.model_validate(entry).duration is None


@pytest.mark.integration
def test_a_timed_out_method_has_no_duration_over_http(tmp_path_factory: pytest.TempPathFactory
                                                      ) -> None:
    srv = Server(tmp_path_factory.mktemp("timeout") / "db.sqlite3", PHASEPLAN_JOB_WORKERS="1")
    srv.start()
    try:
        srv.wait_ready(120)
        req = {"robot": "puma560", "waypoints": [{"q": START}, {"q": GOAL}],
               "methods": ["switching", "optimal"],
               "options": {"allowed_planning_time": 0.001}}
        r = httpx.post(srv.url + "/plans", params={"wait": 60}, json=req, timeout=90)
        assert r.status_code == 201, r.text
        plans = r.json()["plans"]
        assert plans["optimal"]["status"] == "timeout" and plans["optimal"]["duration"] is None
        assert plans["switching"]["duration"] == pytest.approx(0.9)
        again = httpx.get(srv.url + f"/plans/{r.json()['id']}", timeout=10).json()
        assert again["plans"]["optimal"]["duration"] is None
        listed = httpx.get(srv.url + "/plans", timeout=10).json()["items"][0]["methods"]
        assert listed["optimal"] == {"status": "timeout", "duration": None}
    finally:
        srv.stop()


def test_the_view_shows_a_method_without_a_plan() -> None:
    from service import view

    entry = codec.method_plan(MethodResult(Plan.failed("optimal", "timeout", "why", 0.25)))
    page = view.page({"id": "x", "robot": "puma560", "joint_names": ["j"] * 6,
                      "plans": {"optimal": entry}, "comparison": {}})
    assert "<td class='bad'>timeout</td><td>—</td>" in page
