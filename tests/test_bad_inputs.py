"""Named bad inputs: each gets its documented 4xx status and stable code as
application/problem+json naming the field, and the service stays healthy."""

from __future__ import annotations

import json
import warnings
from collections.abc import Iterator
from typing import Any

import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service.app import create_app
from service.errors import CODES
from service.settings import Settings
from tests import service_cases as cases

Q = cases.Q0
GOOD = cases.switching()
URDF_BAD = "<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
BOMB = ("<?xml version='1.0'?><!DOCTYPE lolz [<!ENTITY lol 'lol'>"
        "<!ENTITY lol2 '&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;'>"
        "<!ENTITY lol3 '&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;'>]>"
        "<robot name='bomb'><link name='&lol3;'/></robot>")


def _with(**changes: Any) -> dict[str, Any]:
    return {**GOOD, **changes}


def _raw(text: str) -> tuple[str, str, Any]:
    return "POST", "/plans", text.encode()


# name -> (method, path, body (dict = JSON, bytes = raw)), status, code, pointer prefix
CASES: dict[str, tuple[tuple[str, str, Any], int, str, str | None]] = {
    "nan_token": (_raw('{"robot": "puma560", "waypoints": [{"q": [NaN, 0, 0, 0, 0, 0]}, '
                       '{"q": [0, 0, 0, 0, 0, 0]}]}'), 422, "validation_error", "/waypoints/0/q"),
    "infinity_token": (_raw('{"robot": "puma560", "waypoints": [{"q": [0, 0, 0, 0, 0, 0]}, '
                            '{"q": [Infinity, 0, 0, 0, 0, 0]}]}'), 422, "validation_error",
                       "/waypoints/1/q"),
    "bool_as_number": (("POST", "/plans", _with(waypoints=[{"q": [False] * 6}, {"q": Q}])),
                       422, "validation_error", "/waypoints/0/q"),
    "string_as_number": (("POST", "/plans", _with(waypoints=[{"q": ["0.1"] * 6}, {"q": Q}])),
                         422, "validation_error", "/waypoints/0/q"),
    "wrong_dof": (("POST", "/plans", _with(waypoints=[{"q": [0.0] * 5}, {"q": Q}])),
                  422, "invalid_request", "/waypoints/0"),
    "empty_waypoints": (("POST", "/plans", _with(waypoints=[])), 422, "validation_error",
                        "/waypoints"),
    "one_waypoint": (("POST", "/plans", _with(waypoints=[{"q": Q}])), 422, "validation_error",
                     "/waypoints"),
    "too_many_waypoints": (("POST", "/plans", _with(waypoints=[{"q": Q}] * 10_001)), 422,
                           "validation_error", "/waypoints"),
    "million_waypoints": (("POST", "/plans", _with(waypoints=[{"q": Q}] * 10**6)), 413,
                          "body_too_large", None),
    "fifty_megabytes": (("POST", "/plans", b"[" + b" " * (50 * 2**20) + b"]"), 413,
                        "body_too_large", None),
    "malformed_json": (_raw('{"robot": "puma560", "waypoints": ['), 400, "malformed_json", None),
    "negative_velocity_limit": (("POST", "/plans", _with(limits={"max_velocity": [-1.0] * 6})),
                                422, "invalid_request", "/limits/max_velocity"),
    "position_outside_limits": (("POST", "/plans", _with(
        waypoints=[{"q": Q}, {"q": [9.0, 0, 0, 0, 0, 0]}])), 422, "invalid_request",
        "/waypoints/1"),
    "unreachable_hand_pose": (("POST", "/plans", _with(waypoints=[
        {"q": Q}, {"hand": {"position": [10.0, 10.0, 10.0], "angles": [0.0, 0.0, 0.0]}}])),
        422, "unreachable_pose", ""),
    "q_and_hand_together": (("POST", "/plans", _with(waypoints=[
        {"q": Q, "hand": {"position": [0.5, 0, 0.5], "angles": [0, 0, 0]}}, {"q": Q}])),
        422, "validation_error", "/waypoints/0"),
    "unknown_robot": (("POST", "/plans", _with(robot="r2d2")), 404, "unknown_robot", "/robot"),
    "bad_robot_name": (("POST", "/plans", _with(robot="../etc/passwd")), 422,
                       "validation_error", "/robot"),
    "unknown_method": (("POST", "/plans", _with(methods=["teleport"])), 422,
                       "validation_error", "/methods/0"),
    "repeated_method": (("POST", "/plans", _with(methods=["switching", "switching"])), 422,
                        "validation_error", ""),
    "negative_time_limit": (("POST", "/plans", _with(options={"allowed_planning_time": -1.0})),
                            422, "validation_error", "/options/allowed_planning_time"),
    "zero_velocity_scaling": (("POST", "/plans", _with(options={"velocity_scaling": 0.0})),
                              422, "validation_error", "/options/velocity_scaling"),
    "unknown_field": (("POST", "/plans", _with(turbo=True)), 422, "validation_error", "/turbo"),
    "velocity_above_robot": (("POST", "/plans", _with(limits={"max_velocity": [100.0] * 6})),
                             422, "limits_exceed_robot", "/limits/max_velocity/0"),
    "effort_above_robot": (("POST", "/plans", _with(limits={"max_effort": [1000.0] * 6})),
                           422, "limits_exceed_robot", "/limits/max_effort/0"),
    "zero_effort_limit": (("POST", "/plans", _with(limits={"max_effort": [0.0] * 6},
                                                   options={"torque_limits": True})),
                          422, "invalid_request", "/limits/max_effort/0"),
    "zero_effort_scaling": (("POST", "/plans", _with(options={"torque_limits": True,
                                                              "effort_scaling": 0.0})),
                            422, "validation_error", "/options/effort_scaling"),
    "effort_scaling_above_one": (("POST", "/plans", _with(options={"effort_scaling": 1.5})),
                                 422, "validation_error", "/options/effort_scaling"),
    "gravity_beyond_effort": (("POST", "/plans", _with(
        limits={"max_effort": [97.6, 1.0, 89.4, 24.2, 20.1, 21.3]},
        options={"torque_limits": True})), 422, "infeasible_problem", "/waypoints/0"),
    "malformed_urdf": (("POST", "/robots", {"name": "broken", "urdf": URDF_BAD}), 422,
                       "invalid_model", ""),
    "xml_entity_bomb": (("POST", "/robots", {"name": "bomb", "urdf": BOMB}), 422,
                        "invalid_model", ""),
    "negative_link_mass": (("POST", "/robots", {"name": "neg", "dh": {"rows": [
        {"a": 1.0, "mass": -1.0}]}}), 422, "invalid_model", "/dh/rows/0/mass"),
    "replace_builtin_robot": (("POST", "/robots", {"name": "puma560", "dh": {"rows": [
        {"a": 1.0}]}}), 409, "robot_exists", "/name"),
    "builtin_robot_other_case": (("POST", "/robots", {"name": "PUMA560", "dh": {"rows": [
        {"a": 1.0}]}}), 409, "robot_exists", "/name"),
    "put_builtin_robot": (("PUT", "/robots/ur5", {"dh": {"rows": [{"a": 1.0}]}}), 409,
                          "builtin_robot", None),
    "delete_builtin_robot": (("DELETE", "/robots/panda", None), 409, "builtin_robot", None),
    "dot_robot_name": (("POST", "/robots", {"name": "..", "dh": {"rows": [{"a": 1.0}]}}), 422,
                       "validation_error", "/name"),
    "robot_with_two_sources": (("POST", "/robots", {"name": "two", "urdf": "<robot/>",
                                                    "dh": {"rows": [{"a": 1.0}]}}),
                               422, "validation_error", ""),
    "forward_wrong_dof": (("POST", "/kinematics/forward", {"robot": "puma560", "q": [0.0] * 3}),
                          422, "invalid_request", "/q"),
    "dynamics_unknown_method": (("POST", "/dynamics/inverse", {
        "robot": "puma560", "q": Q, "qd": Q, "qdd": Q, "method": "magic"}), 422,
        "validation_error", "/method"),
    "unknown_plan": (("GET", "/plans/doesnotexist", None), 404, "not_found", None),
    "unknown_job": (("DELETE", "/jobs/doesnotexist", None), 404, "not_found", None),
    "zero_dt": (("GET", "/plans/doesnotexist/trajectory?dt=0", None), 422, "validation_error",
                None),
    "wrong_http_method": (("PUT", "/plans", None), 405, "method_not_allowed", None),
}


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("bad") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as c:
        yield c


def _send(api: TestClient, method: str, path: str, body: Any) -> Any:
    if isinstance(body, bytes):
        return api.request(method, path, content=body,
                           headers={"content-type": "application/json"})
    if body is None:
        return api.request(method, path)
    return api.request(method, path, content=json.dumps(body).encode(),
                       headers={"content-type": "application/json"})


def test_at_least_twenty_cases() -> None:
    assert len(CASES) >= 20


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_input(api: TestClient, name: str) -> None:
    (method, path, body), status, code, pointer = CASES[name]
    r = _send(api, method, path, body)
    assert r.status_code == status, f"{name}: {r.status_code} {r.text[:500]}"
    assert r.headers["content-type"].startswith("application/problem+json"), name
    doc = r.json()
    assert doc["code"] == code, f"{name}: {doc}"
    assert code in CODES and CODES[code][0] == status
    assert {"type", "title", "status", "detail", "code", "errors"} <= set(doc)
    assert doc["status"] == status
    if pointer is not None:
        pointers = [e.get("pointer", "") for e in doc["errors"]]
        assert any(p.startswith(pointer) for p in pointers), f"{name}: {pointers}"
        if pointer == "" and name == "unreachable_hand_pose":
            assert any(p.endswith("/hand") for p in pointers), pointers
    assert api.get("/health").json() == {"status": "ok"}
    ok = api.post("/plans", json=GOOD)
    assert ok.status_code == 201, f"unhealthy after {name}: {ok.text[:300]}"


@pytest.mark.parametrize(("query", "code"), [
    ({"dt": 1e-7}, "invalid_request"),          # more than 100 000 points
    ({"method": "topp"}, "invalid_request"),    # the plan has no topp result
    ({"dt": "NaN"}, "validation_error"),
    ({"dt": -0.1}, "validation_error"),
    ({"method": "teleport"}, "validation_error"),
])
def test_bad_trajectory_queries(api: TestClient, query: dict[str, Any], code: str) -> None:
    pid = api.post("/plans", json=GOOD).json()["id"]
    r = api.get(f"/plans/{pid}/trajectory", params=query)
    assert r.status_code == 422 and r.json()["code"] == code, r.text
    assert api.get("/health").status_code == 200
