"""Issue 17 findings 6 and 7: absurd magnitudes are 422 at the field (nothing stored),
never an "ok" plan that misses its goal, a 200 with nulls or a 500; and "ok" implies
verified. Reproducer inputs from the issue."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

import planners
from dynamics import ranges, robots
from planners.problem import LIMIT_RANGES, MIN_SCALING
from service.app import create_app
from service.settings import Settings

Q0 = [0.0, 0.8, -1.6, 0.0, 0.6, 0.0]
Q1 = [1.0, 0.4, -1.2, 0.5, 0.2, 1.0]
PLAN = {"robot": "puma560", "waypoints": [{"q": Q0}, {"q": Q1}]}


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("ranges") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False)),
                    raise_server_exceptions=False) as c:
        yield c


def _refused(r: Any, pointer: str) -> dict[str, Any]:
    assert r.status_code == 422, r.text[:400]
    assert r.headers["content-type"].startswith("application/problem+json")
    doc = r.json()
    pointers = [e.get("pointer") for e in doc["errors"]]
    assert pointer in pointers, (pointer, pointers)
    return dict(doc)


def _plan_count(api: TestClient) -> int:
    return len(api.get("/plans", params={"limit": 1000}).json()["items"])


# ---- finding 6: plan limits --------------------------------------------------------------

@pytest.mark.parametrize(("change", "pointer"), [
    ({"limits": {"max_acceleration": [1e-200] * 6}}, "/limits/max_acceleration/0"),
    ({"limits": {"max_acceleration": [5e-324] * 6}}, "/limits/max_acceleration/0"),
    ({"limits": {"max_velocity": [1e-308] * 6}}, "/limits/max_velocity/0"),
    ({"limits": {"max_velocity": [1e308] * 6}}, "/limits/max_velocity/0"),
    ({"limits": {"min_acceleration": [-1e-300] * 6}}, "/limits/min_acceleration/0"),
    ({"limits": {"max_effort": [1e300] * 6}}, "/limits/max_effort/0"),
    ({"limits": {"max_position": [1e308] * 6}}, "/limits/max_position/0"),
    ({"options": {"acceleration_scaling": 1e-300}}, "/options/acceleration_scaling"),
    ({"options": {"velocity_scaling": 5e-324}}, "/options/velocity_scaling"),
    ({"options": {"effort_scaling": 1e-300, "torque_limits": True}}, "/options/effort_scaling"),
])
def test_absurd_limits_are_422(api: TestClient, change: dict[str, Any], pointer: str) -> None:
    before = _plan_count(api)
    doc = _refused(api.post("/plans", json={**PLAN, **change}), pointer)
    assert doc["code"] == "validation_error"
    assert _plan_count(api) == before  # nothing stored


def test_scaled_limit_below_the_least_magnitude(api: TestClient) -> None:
    """Each value in range, their product (the limit in force) not: 422 at the option,
    or at the request's limit when the request gave it, with the value and the bound."""
    least = LIMIT_RANGES["velocity"][0]
    r = api.post("/plans", json={**PLAN, "limits": {"max_velocity": [2 * least] * 6},
                                 "options": {"velocity_scaling": 0.1}})
    doc = _refused(r, "/limits/max_velocity/0")
    assert doc["code"] == "invalid_request"
    assert doc["values"]["limit"] == least
    assert doc["values"]["value"] == pytest.approx(0.2 * least)
    r = api.post("/plans", json={**PLAN, "options": {"acceleration_scaling": MIN_SCALING}})
    assert r.status_code == 201  # the Puma's 5 rad/s² x 1e-3 is plausible
    # the smallest accepted limits plan, verified, and reach the goal
    r = api.post("/plans", json={**PLAN, "limits": {"max_velocity": [least] * 6,
                                                    "max_acceleration": [least] * 6}})
    assert r.status_code == 201, r.text[:300]
    plan = r.json()["plans"]["switching"]
    assert plan["status"] == "ok" and plan["verification"]["ok"]
    assert plan["segments"][-1]["t"] + plan["segments"][-1]["duration"] == pytest.approx(
        plan["duration"])


def test_plan_ranges_agree_with_the_robot_ranges() -> None:
    """A robot's own limits are plausible plan limits (its default plans are never 422
    for its own limits): the two tables hold the same numbers."""
    assert LIMIT_RANGES["position"][1] == ranges.POSITION
    for kind in ("velocity", "acceleration", "effort"):
        assert LIMIT_RANGES[kind] == ranges.LIMITS[kind]
    for name in robots.builtin_names():
        arm = robots.get(name)
        for j in arm.joints:
            j.limits.validate(f"joints/{j.name}")  # built-ins are within the ranges


# ---- finding 7: kinematic inputs and robot numbers at the edge of float -------------------------

@pytest.mark.parametrize(("path", "body", "pointer"), [
    ("/kinematics/forward", {"robot": "puma560", "q": [1e308] * 6}, "/q/0"),
    ("/kinematics/forward", {"robot": "puma560", "q": Q0, "qd": [1e308] * 6}, "/qd/0"),
    ("/kinematics/inverse", {"robot": "puma560", "hand": {"position": [1e308, 0, 0],
                                                          "angles": [0, 0, 0]}},
     "/hand/position/0"),
    ("/kinematics/inverse", {"robot": "puma560", "hand": {"position": [0.5, 0, 0.5],
                                                          "angles": [1e300, 0, 0]}},
     "/hand/angles/0"),
    ("/dynamics/inverse", {"robot": "puma560", "q": Q0, "qd": [0.0] * 6, "qdd": [1e308] * 6},
     "/qdd/0"),
    ("/dynamics/inverse", {"robot": "puma560", "q": Q0, "qd": [0.0] * 6, "qdd": [0.0] * 6,
                           "payload": {"mass": 1.0, "com": [1e308, 0, 0]}}, "/payload/com/0"),
    ("/plans", {"robot": "puma560", "waypoints": [{"q": Q0, "qd": [1e308] * 6}, {"q": Q1}]},
     "/waypoints/0/qd/0"),
])
def test_kinematic_inputs_at_the_edge_of_float(api: TestClient, path: str,
                                               body: dict[str, Any], pointer: str) -> None:
    doc = _refused(api.post(path, json=body), pointer)
    assert "null" not in str(doc)


def _dh(row: dict[str, Any]) -> dict[str, Any]:
    return {"name": "edge", "dh": {"rows": [{"a": 0.4, **row}, {"a": 0.3}]}}


@pytest.mark.parametrize(("row", "pointer"), [
    ({"a": 1e308}, "/dh/rows/0/a"),
    ({"d": -1e308}, "/dh/rows/0/d"),
    ({"mass": 1e308}, "/dh/rows/0/mass"),
    ({"com": [0.0, 1e308, 0.0]}, "/dh/rows/0/com"),
    ({"inertia": [1e308, 1e308, 1e308]}, "/dh/rows/0/inertia"),
    ({"max_position": 1e308}, "/dh/rows/0/max_position"),
    ({"max_velocity": 1e308}, "/dh/rows/0/max_velocity"),
    ({"max_acceleration": 1e-200}, "/dh/rows/0/max_acceleration"),
    ({"max_effort": 1e308}, "/dh/rows/0/max_effort"),
])
def test_dh_numbers_at_the_edge_of_float(api: TestClient, row: dict[str, Any],
                                         pointer: str) -> None:
    doc = _refused(api.post("/robots", json=_dh(row)), pointer)
    assert doc["code"] == "invalid_model"
    assert "limit" in doc["values"] and "value" in doc["values"]
    assert api.get("/robots/edge").status_code == 404  # nothing stored


def test_plausible_dh_robot_counts_and_plans(api: TestClient) -> None:
    """At the largest plausible numbers a DH robot is stored, counted (was 500,
    OverflowError, at 1e308) and planned with finite durations."""
    row = {"a": ranges.LENGTH, "mass": ranges.MASS, "max_effort": ranges.EFFORT[1],
           "max_velocity": 2.0}
    r = api.post("/robots", json={"name": "huge", "dh": {"rows": [row, {"a": 0.3}]}})
    assert r.status_code == 201, r.text[:300]
    counts = api.get("/dynamics/opcount", params={"robot": "huge"})
    assert counts.status_code == 200 and counts.json()["recurrence"]["matrix_products"] > 0
    plan = api.post("/plans", json={"robot": "huge", "waypoints": [{"q": [0, 0]},
                                                                  {"q": [1, -1]}]})
    assert plan.status_code == 201
    assert plan.json()["plans"]["switching"]["status"] == "ok"
    assert np.isfinite(plan.json()["plans"]["switching"]["duration"])
    assert api.delete("/robots/huge").status_code == 204


URDF = ('<robot name="edge"><link name="base"/><link name="l1"><inertial><mass value="{mass}"/>'
        '<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'
        '</link><joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>'
        '<origin xyz="{x} 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="{upper}" velocity="{velocity}" effort="{effort}"/></joint>'
        '</robot>')
GOOD = {"mass": 1.0, "x": 0.1, "upper": 1.0, "velocity": 2.0, "effort": 10.0}


@pytest.mark.parametrize(("change", "pointer"), [
    ({"mass": "1e308"}, "/urdf/links/l1/mass"),
    ({"x": "1e308"}, "/urdf/joints/j1/origin/xyz"),
    ({"upper": "1e308"}, "/urdf/joints/j1/limit/upper"),
    ({"velocity": "1e308"}, "/urdf/joints/j1/limit/velocity"),
    ({"velocity": "1e-200"}, "/urdf/joints/j1/limit/velocity"),
    ({"effort": "1e308"}, "/urdf/joints/j1/limit/effort"),
])
def test_urdf_numbers_at_the_edge_of_float(api: TestClient, change: dict[str, Any],
                                           pointer: str) -> None:
    assert api.post("/robots", json={"name": "edge_ok", "urdf": URDF.format(**GOOD)}
                    ).status_code == 201
    assert api.delete("/robots/edge_ok").status_code == 204
    doc = _refused(api.post("/robots", json={"name": "edge", "urdf": URDF.format(
        **{**GOOD, **change})}), pointer)
    assert doc["code"] == "invalid_model"
    assert api.get("/robots/edge").status_code == 404


# ---- "ok" implies verified -------------------------------------------------------------------

@pytest.mark.parametrize(("limits", "options", "pointer"), [
    ({"max_velocity": [1e-6] * 6, "max_acceleration": [1e-6] * 6}, {},
     "/limits/max_velocity/0"),
    ({"max_acceleration": [1e-200] * 6}, {}, "/limits/max_acceleration/0"),
    ({"max_velocity": [1e300] * 6}, {}, "/limits/max_velocity/0"),
    ({"max_effort": [1e-5] * 6}, {"torque_limits": True}, "/limits/max_effort/0"),
])
def test_the_library_refuses_implausible_limits_as_http_does(
        limits: dict[str, Any], options: dict[str, Any], pointer: str) -> None:
    """``planners.plan`` (no HTTP schema) applies the same magnitude ranges: the
    issue's 1e-200 case and its kin are InvalidRequest at the field, with the bound
    (they were 'ok' plans of duration 0 or 1e308 that missed their goal)."""
    from dynamics.errors import InvalidRequest, LimitsExceedRobot

    wps = [{"q": Q0}, {"q": [None] * 6}, {"q": Q1}]
    with pytest.raises((InvalidRequest, LimitsExceedRobot)) as exc:
        planners.plan("puma560", wps, limits=limits, **options)
    assert exc.value.pointer == pointer, (exc.value.pointer, str(exc.value))


def test_fuzzed_plans_ok_means_verified(api: TestClient) -> None:
    """Seeded random ur5 requests (free components, boundary velocities, limits and
    scalings across their ranges): every "ok" plan is verified; the others say why."""
    rng = np.random.default_rng(17)
    arm = robots.get("ur5")
    lo, hi = arm.min_position, arm.max_position
    seen_ok = 0
    for _ in range(25):
        n = int(rng.integers(2, 6))
        qs = rng.uniform(lo, hi, size=(n, 6)).tolist()
        wps: list[dict[str, Any]] = [{"q": q} for q in qs]
        if n > 2:
            wps[1]["q"][int(rng.integers(0, 6))] = None
        body = {"robot": "ur5", "waypoints": wps, "options": {
            "velocity_scaling": float(10 ** rng.uniform(-3, 0)),
            "acceleration_scaling": float(10 ** rng.uniform(-3, 0))}}
        r = api.post("/plans", json=body)
        assert r.status_code in (201, 422), r.text[:300]
        if r.status_code == 422:
            continue
        p = r.json()["plans"]["switching"]
        assert (p["status"] == "ok") == bool(p["verification"] and p["verification"]["ok"]), p
        seen_ok += p["status"] == "ok"
    assert seen_ok >= 10
