"""Issue 17: the service under hostile input. Each numbered finding of the issue is a
regression test here with its reproducer input (in-process app, no job workers;
the job-worker findings are in tests/test_hostile_jobs.py)."""

from __future__ import annotations

import logging
import warnings
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import payload, robots
from dynamics.errors import InvalidModel
from service.app import create_app
from service.routes import kinematics
from service.settings import Settings
from tests import service_cases as cases

PROBLEM = "application/problem+json"
Q = [0.0, 0.8, -1.6, 0.0, 0.6, 0.0]
QD = [0.5, -0.3, 0.2, 1.0, -0.7, 0.9]
QDD = [1.0, 2.0, -1.0, 3.0, -2.0, 4.0]


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("hostile") / "db.sqlite3"
    app = create_app(Settings(db_path=db, start_workers=False))
    with TestClient(app, raise_server_exceptions=False) as c:
        yield c


def _dyn(inertia: list[float], **extra: Any) -> dict[str, Any]:
    return {"robot": "puma560", "q": Q, "qd": QD, "qdd": QDD,
            "payload": {"mass": 1.5, "com": [0.0, 0.0, 0.05], "inertia": inertia, **extra}}


# ---- finding 3: payload inertia forms -------------------------------------------------------

def test_six_value_inertia_is_the_symmetric_tensor(api: TestClient) -> None:
    """(xx, yy, zz, xy, yz, xz) means the tensor with those entries: the torques equal
    those of the same payload given as the 3x3 matrix through the library (was 500,
    'cannot reshape array of size 6 into shape (3,3)')."""
    six = [0.02, 0.03, 0.04, 0.001, -0.002, 0.003]
    r = api.post("/dynamics/inverse", json=_dyn(six))
    assert r.status_code == 200, r.text
    tensor = np.array([[0.02, 0.001, 0.003], [0.001, 0.03, -0.002], [0.003, -0.002, 0.04]])
    body = payload.from_inertia(1.5, [0.0, 0.0, 0.05], tensor)
    arm = robots.get("puma560").with_payload(body)
    from dynamics import recurrence
    want = recurrence.torques(arm, np.array(Q), np.array(QD), np.array(QDD))
    assert np.allclose(r.json()["tau"], want, rtol=1e-12, atol=1e-12)
    # and it is not the principal-moments reading of the first three values
    diag = robots.get("puma560").with_payload(payload.from_inertia(
        1.5, [0.0, 0.0, 0.05], [0.02, 0.03, 0.04]))
    other = recurrence.torques(diag, np.array(Q), np.array(QD), np.array(QDD))
    assert not np.allclose(want, other, rtol=1e-9, atol=1e-9)


def test_six_value_inertia_in_a_plan(api: TestClient) -> None:
    req = cases.switching(payload={"mass": 1.0, "inertia": [0.02, 0.03, 0.04, 0, 0, 0]},
                          dynamics=True)
    r = api.post("/plans", json=req)
    assert r.status_code == 201, r.text
    assert r.json()["plans"]["switching"]["status"] == "ok"
    pid = r.json()["id"]
    assert api.get(f"/plans/{pid}/trajectory").status_code == 200  # τ with the payload


@pytest.mark.parametrize("n", [1, 2, 4, 5, 7, 9])
def test_other_inertia_lengths_are_422_at_the_field(api: TestClient, n: int) -> None:
    r = api.post("/dynamics/inverse", json=_dyn([0.01] * n))
    assert r.status_code == 422 and r.headers["content-type"].startswith(PROBLEM)
    doc = r.json()
    assert doc["code"] == "validation_error"
    assert {e["pointer"] for e in doc["errors"]} == {"/payload/inertia"}
    r = api.post("/plans", json=cases.switching(payload={"mass": 1.0, "inertia": [0.01] * n}))
    assert r.status_code == 422
    assert {e["pointer"] for e in r.json()["errors"]} == {"/options/payload/inertia"}


def test_library_inertia_shapes() -> None:
    """The library takes the same three forms; any other is InvalidModel at the field."""
    t = payload.inertia_tensor([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    assert t.tolist() == [[1.0, 0.1, 0.3], [0.1, 2.0, 0.2], [0.3, 0.2, 3.0]]
    assert payload.inertia_tensor([1.0, 2.0, 3.0]).tolist() == np.diag([1.0, 2.0, 3.0]).tolist()
    with pytest.raises(InvalidModel) as exc:
        payload.from_inertia(1.0, [0, 0, 0], [0.1] * 5, pointer="/options/payload")
    assert exc.value.pointer == "/options/payload/inertia"
    assert exc.value.values["shape"] == [5]


# ---- 5xx: no internal message, a request id in the body and the log ---------------------------

def test_unexpected_error_shows_only_a_request_id(api: TestClient, monkeypatch: Any,
                                                  caplog: pytest.LogCaptureFixture) -> None:
    def broken(*_: Any, **__: Any) -> Any:
        raise ValueError("cannot reshape array of size 6 into shape (3,3)")

    monkeypatch.setattr(kinematics, "hand_state", broken)
    with caplog.at_level(logging.ERROR, logger="phaseplan.service"):
        r = api.post("/kinematics/forward", json={"robot": "puma560", "q": Q})
    assert r.status_code == 500 and r.headers["content-type"].startswith(PROBLEM)
    doc = r.json()
    assert doc["code"] == "internal_error"
    rid = doc["request_id"]
    assert r.headers["x-request-id"] == rid and rid in doc["detail"]
    assert "reshape" not in r.text and "ValueError" not in r.text
    logged = [rec for rec in caplog.records if rid in rec.getMessage()]
    assert logged and logged[0].exc_info is not None  # the traceback is in the log


def test_client_request_id_is_kept(api: TestClient, monkeypatch: Any) -> None:
    r = api.get("/health", headers={"X-Request-ID": "abc-123"})
    assert r.headers["x-request-id"] == "abc-123"
    r = api.get("/health", headers={"X-Request-ID": "bad id\twith spaces"})
    assert len(r.headers["x-request-id"]) == 32


def test_planning_failure_is_500_with_request_id(api: TestClient, monkeypatch: Any) -> None:
    """An unexpected exception inside planning (sync path) answers no internal text."""
    from planners import pipeline

    def broken(*_: Any, **__: Any) -> Any:
        raise ZeroDivisionError("float division by zero in secret_module")

    monkeypatch.setattr(pipeline, "run", broken)
    r = api.post("/plans", json=cases.switching())
    assert r.status_code == 500
    doc = r.json()
    assert "secret_module" not in r.text and "ZeroDivisionError" not in r.text
    assert doc["request_id"] == r.headers["x-request-id"]


def test_busy_503_carries_request_id(api: TestClient) -> None:
    slots = api.app.state.sync_slots  # type: ignore[attr-defined]
    settings = api.app.state.settings  # type: ignore[attr-defined]
    old = settings.sync_wait
    taken = [slots.acquire(timeout=1) for _ in range(settings.sync_solves)]
    settings.sync_wait = 0.0
    try:
        r = api.post("/plans", json=cases.switching())
    finally:
        settings.sync_wait = old
        for t in taken:
            if t:
                slots.release()
    assert r.status_code == 503 and r.json()["code"] == "busy"
    assert r.json()["request_id"] == r.headers["x-request-id"]


# ---- finding 2: no unbounded robot from any source --------------------------------------------

def _serial_urdf(n: int) -> str:
    parts = ['<link name="l0"/>']
    for k in range(1, n + 1):
        parts.append(f'<link name="l{k}"><inertial><mass value="1"/><inertia ixx="0.01" '
                     'ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>'
                     f'<joint name="j{k}" type="revolute"><parent link="l{k - 1}"/>'
                     f'<child link="l{k}"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>'
                     '<limit lower="-1" upper="1" velocity="2" effort="10"/></joint>')
    return '<robot name="long">' + "".join(parts) + "</robot>"


def test_six_hundred_joint_urdf_is_refused_and_not_stored(api: TestClient) -> None:
    urdf = _serial_urdf(600)
    assert 150_000 < len(urdf) < 200_000  # under the size limit, as in the issue
    r = api.post("/robots", json={"name": "long", "urdf": urdf})
    assert r.status_code == 422 and r.json()["code"] == "invalid_model"
    assert r.json()["values"] == {"dof": 600, "limit": 12}
    assert api.get("/robots/long").status_code == 404
    dh = {"name": "long", "dh": {"rows": [{"a": 0.1}] * 13}}
    assert api.post("/robots", json=dh).status_code == 422
    assert api.get("/robots/long").status_code == 404


def test_largest_robots_count_quickly(api: TestClient) -> None:
    """At the cap (12 moving joints, URDF and DH) opcount answers (bounded work: the
    counting backend runs the two formulations once, O(n^4) products at most)."""
    assert api.post("/robots", json={"name": "twelve_u", "urdf": _serial_urdf(12)}
                    ).status_code == 201
    rows = [{"a": 0.3, "alpha": 0.3 * i, "mass": 1.0} for i in range(12)]
    assert api.post("/robots", json={"name": "twelve_d", "dh": {"rows": rows}}
                    ).status_code == 201
    for name in ("twelve_u", "twelve_d"):
        r = api.get("/dynamics/opcount", params={"robot": name})
        assert r.status_code == 200 and r.json()["lagrange"]["matrix_products"] > 0


def test_stored_oversized_robot_from_an_older_version(tmp_path: Any) -> None:
    """A 600-joint robot stored before the cap: the service starts, logs it, lists the
    other robots, and every use of it is a 422 at once (never minutes of opcount)."""
    from service.store import Store

    db = tmp_path / "old.sqlite3"
    Store(db).add_robot("long", {"name": "long", "urdf": _serial_urdf(600)}, "00")
    with TestClient(create_app(Settings(db_path=db, start_workers=False)),
                    raise_server_exceptions=False) as c:
        assert c.get("/health").status_code == 200
        r = c.get("/dynamics/opcount", params={"robot": "long"})
        assert r.status_code == 422 and r.json()["code"] == "invalid_model", r.text[:300]
        r = c.post("/plans", json={"robot": "long", "waypoints": [{"q": [0.0] * 600},
                                                                  {"q": [0.1] * 600}]})
        assert r.status_code == 422
        assert c.get("/robots/puma560").status_code == 200
        listed = c.get("/robots")
        assert listed.status_code == 200, listed.text[:300]
        assert c.get("/robots/long").status_code in (404, 422)
        assert c.post("/plans", json=cases.switching()).status_code == 201


# ---- findings 8 and 9: names, HEAD /health, the spec tells the truth ----------------------------

def test_head_health(api: TestClient) -> None:
    r = api.head("/health")
    assert r.status_code == 200 and r.content == b""
    r = api.put("/health")
    assert r.status_code == 405 and r.json()["code"] == "method_not_allowed"
    assert set(r.headers["allow"].replace(" ", "").split(",")) == {"GET", "HEAD"}


def test_head_health_needs_no_key(tmp_path: Any) -> None:
    app = create_app(Settings(db_path=tmp_path / "k.sqlite3", start_workers=False,
                              api_key="sekret"))
    with TestClient(app) as c:
        assert c.head("/health").status_code == 200
        assert c.get("/robots").status_code == 401


@pytest.mark.parametrize(("first", "second", "status"), [
    ("My_Arm", "my_arm", 409), ("arm.v2", "ARM.V2", 409), ("x", "..", 422), ("y", ".", 422),
    ("z", "puma560", 409), ("w", "Panda", 409)])
def test_robot_names_unique_ignoring_case(api: TestClient, first: str, second: str,
                                          status: int) -> None:
    dh = {"dh": {"rows": [{"a": 0.5}]}}
    assert api.post("/robots", json={"name": first, **dh}).status_code == 201
    r = api.post("/robots", json={"name": second, **dh})
    assert r.status_code == status, r.text[:300]
    assert r.json()["errors"][0]["pointer"] == "/name"
    names = [x["name"] for x in api.get("/robots").json()]
    assert second not in names or second.lower() in ("puma560", "panda")
    assert api.delete(f"/robots/{first}").status_code == 204


@pytest.mark.parametrize("path", ["/kinematics/forward", "/kinematics/inverse",
                                  "/dynamics/inverse", "/robots", "/plans"])
def test_malformed_json_is_400_and_in_the_spec(api: TestClient, path: str) -> None:
    r = api.post(path, content=b'{"robot": "puma560", "q": [0,',
                 headers={"content-type": "application/json"})
    assert r.status_code == 400 and r.json()["code"] == "malformed_json", r.text[:200]
    spec = api.get("/openapi.json").json()
    responses = spec["paths"][path]["post"]["responses"]
    assert "400" in responses and "malformed_json" in responses["400"]["description"]


def test_spec_declares_405_with_allow_and_the_one_of_rules(api: TestClient) -> None:
    spec = api.get("/openapi.json").json()
    for path, item in spec["paths"].items():
        for method, op in item.items():
            r405 = op["responses"]["405"]
            assert "Allow" in r405["headers"], (method, path)
    assert "head" in spec["paths"]["/health"]
    schemas = spec["components"]["schemas"]
    for name, fields in (("WaypointIn", ("q", "hand")), ("RobotCreate", ("dh", "urdf")),
                         ("RobotSpec", ("dh", "urdf"))):
        branches = schemas[name]["oneOf"]
        assert sorted(b["required"][0] for b in branches) == sorted(fields), name
    # the rule is enforced as the spec says: both or neither is 422
    both = {"robot": "puma560", "waypoints": [
        {"q": Q, "hand": {"position": [0.5, 0, 0.5], "angles": [0, 0, 0]}}, {"q": Q}]}
    assert api.post("/plans", json=both).status_code == 422
    neither = {"robot": "puma560", "waypoints": [{}, {"q": Q}]}
    assert api.post("/plans", json=neither).status_code == 422
    assert api.post("/robots", json={"name": "n"}).status_code == 422


def test_opcount_is_counted_once_per_robot_content(api: TestClient, monkeypatch: Any) -> None:
    """Repeating GET /dynamics/opcount on the largest robot costs no recount (a cheap
    request must not be a way to burn 0.15 s of CPU each time)."""
    from dynamics import opcount

    rows = [{"a": 0.2, "alpha": 0.2 * i, "mass": 1.0} for i in range(12)]
    assert api.post("/robots", json={"name": "twelve_c", "dh": {"rows": rows}}
                    ).status_code == 201
    first = api.get("/dynamics/opcount", params={"robot": "twelve_c"})
    assert first.status_code == 200

    def recount(*_: Any) -> Any:
        raise AssertionError("counted again")

    monkeypatch.setattr(opcount, "counts", recount)
    again = api.get("/dynamics/opcount", params={"robot": "twelve_c"})
    assert again.status_code == 200 and again.json() == first.json()
