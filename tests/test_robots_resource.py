"""Robots as a resource over HTTP (TestClient): GET/POST/PUT/DELETE, names unique
ignoring case, plans recording the robot's content hash, plans of replaced or
deleted robots staying readable, an old database file migrated."""

from __future__ import annotations

import sqlite3
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics.model import HARD_LIMITS, SOFT_LIMITS
from service.app import create_app
from service.settings import Settings


def two_link(a1: float = 0.5, a2: float = 0.4, vmax: float = 2.0) -> dict[str, Any]:
    """A planar two-link DH arm (link lengths a1, a2 m)."""
    return {"dh": {"rows": [
        {"a": a1, "mass": 1.0, "com": [-a1 / 2, 0, 0], "inertia": [0.01, 0.02, 0.02],
         "max_velocity": vmax},
        {"a": a2, "mass": 0.5, "com": [-a2 / 2, 0, 0], "inertia": [0.01, 0.01, 0.01],
         "max_velocity": vmax}]}}


PLAN = {"waypoints": [{"q": [0.0, 0.0]}, {"q": [0.5, -0.5]}, {"q": [1.0, 0.2]}]}


@pytest.fixture
def api(tmp_path: Path) -> Iterator[TestClient]:
    with TestClient(create_app(Settings(db_path=tmp_path / "db.sqlite3",
                                        start_workers=False))) as c:
        yield c


def _hand(api: TestClient, robot: str, q: list[float]) -> np.ndarray:
    r = api.post("/kinematics/forward", json={"robot": robot, "q": q})
    assert r.status_code == 200, r.text
    return np.array(r.json()["hand"]["position"])


def test_builtins_are_read_only_and_describe_their_hard_limits(api: TestClient) -> None:
    listed = {r["name"]: r for r in api.get("/robots").json()}
    assert {"puma560", "stanford", "ur5", "panda"} <= set(listed)
    assert all(listed[n]["origin"] == "builtin" for n in ("puma560", "stanford", "ur5", "panda"))
    ur5 = api.get("/robots/ur5").json()
    assert ur5 == listed["ur5"] and ur5["hand"]["link"] == "tool0"
    assert api.get("/robots/puma560").json()["hand"]["link"] is None
    assert api.get("/robots/panda").json()["locked_joints"] == {
        "panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    for j in ur5["joints"]:
        assert j["hard"] == {"position": True, "velocity": True, "acceleration": False,
                             "effort": True}
    assert set(HARD_LIMITS) == {"min_position", "max_position", "max_velocity", "max_effort"}
    assert SOFT_LIMITS == ("max_acceleration",)
    for method, path in (("PUT", "/robots/ur5"), ("DELETE", "/robots/puma560")):
        r = api.request(method, path, json=two_link() if method == "PUT" else None)
        assert r.status_code == 409 and r.json()["code"] == "builtin_robot", r.text
    assert api.get("/robots/ur5/definition").json()["code"] == "not_found"
    assert api.get("/robots/ur5").json()["content_hash"] == ur5["content_hash"]


def test_post_get_and_names_unique_ignoring_case(api: TestClient) -> None:
    r = api.post("/robots", json={"name": "Arm-1", **two_link()})
    assert r.status_code == 201 and r.headers["location"] == "/robots/Arm-1", r.text
    info = r.json()
    assert info["origin"] == "dh" and info["dof"] == 2 and info["created"] is not None
    assert api.get("/robots/Arm-1").json() == info
    definition = api.get("/robots/Arm-1/definition").json()  # the body, defaults filled in
    assert definition["name"] == "Arm-1" and definition["dh"]["rows"][1]["a"] == 0.4
    copy = api.post("/robots", json={**definition, "name": "copy"}).json()
    assert copy["content_hash"] == info["content_hash"]  # the hash ignores the name
    for name in ("Arm-1", "arm-1", "ARM-1"):
        r = api.post("/robots", json={"name": name, **two_link(0.9)})
        assert r.status_code == 409, r.text
        assert r.json()["code"] == "robot_exists" and r.json()["values"]["existing"] == "Arm-1"
    assert api.get("/robots/arm-1").json()["code"] == "unknown_robot"
    assert "did you mean 'Arm-1'" in api.get("/robots/arm-1").json()["detail"]
    np.testing.assert_allclose(_hand(api, "Arm-1", [0.0, 0.0]), [0.9, 0, 0], atol=1e-12)
    for bad in ("..", ".", "-x", "a b", "x" * 65):
        r = api.post("/robots", json={"name": bad, **two_link()})
        assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/name", bad
    names = [r["name"] for r in api.get("/robots").json()]
    assert names.count("Arm-1") == 1 and not {"arm-1", "ARM-1", ".."} & set(names)


def test_put_replaces_and_plans_keep_the_hash_they_were_made_with(api: TestClient) -> None:
    assert api.post("/robots", json={"name": "arm", **two_link()}).status_code == 201
    old = api.get("/robots/arm").json()["content_hash"]
    first = api.post("/plans", json={"robot": "arm", **PLAN}).json()
    assert first["robot_hash"] == old
    r = api.put("/robots/arm", json=two_link(0.7, 0.3, vmax=1.0))
    assert r.status_code == 200, r.text
    new = r.json()["content_hash"]
    assert new != old and api.get("/robots/arm").json()["content_hash"] == new
    assert r.json()["updated"] >= r.json()["created"]
    np.testing.assert_allclose(_hand(api, "arm", [0.0, 0.0]), [1.0, 0, 0], atol=1e-12)
    np.testing.assert_allclose(_hand(api, "arm", [np.pi / 2, 0.0]), [0, 1.0, 0], atol=1e-12)
    second = api.post("/plans", json={"robot": "arm", **PLAN}).json()
    assert second["robot_hash"] == new and second["limits"]["max_velocity"] == [1.0, 1.0]
    assert second["plans"]["switching"]["duration"] > first["plans"]["switching"]["duration"]
    again = api.get(f"/plans/{first['id']}").json()
    assert again["robot_hash"] == old and again["limits"]["max_velocity"] == [2.0, 2.0]
    db = Path(api.app.state.settings.db_path)  # type: ignore[attr-defined]
    with sqlite3.connect(db) as conn:
        rows = dict(conn.execute("SELECT id, robot_hash FROM plans").fetchall())
    assert rows == {first["id"]: old, second["id"]: new}
    r = api.put("/robots/nobody", json=two_link())
    assert r.status_code == 404 and r.json()["code"] == "unknown_robot"
    r = api.put("/robots/arm", json={"name": "arm", **two_link()})  # the name is the path's
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/name"
    r = api.put("/robots/arm", json={"dh": {"rows": [{"a": 1.0, "mass": -1.0}]}})
    assert r.status_code == 422 and r.json()["errors"][0]["pointer"] == "/dh/rows/0/mass"
    assert api.get("/robots/arm").json()["content_hash"] == new  # a bad PUT changes nothing


def test_delete_keeps_plans_readable(api: TestClient) -> None:
    assert api.post("/robots", json={"name": "gone", **two_link()}).status_code == 201
    plan = api.post("/plans", json={"robot": "gone", **PLAN,
                                    "options": {"dynamics": True}}).json()
    r = api.delete("/robots/gone")
    assert r.status_code == 204 and r.content == b""
    assert api.get("/robots/gone").json()["code"] == "unknown_robot"
    assert "gone" not in [r["name"] for r in api.get("/robots").json()]
    stored = api.get(f"/plans/{plan['id']}")
    assert stored.status_code == 200 and stored.json() == plan
    for path in ("trajectory?dt=0.05", "plot.png", "plot.svg?kind=phase", "view"):
        assert api.get(f"/plans/{plan['id']}/{path}").status_code == 200, path
    r = api.post("/plans", json={"robot": "gone", **PLAN})
    assert r.status_code == 404 and r.json()["code"] == "unknown_robot"
    assert api.delete("/robots/gone").json()["code"] == "unknown_robot"
    # the name is free again, for another arm
    assert api.post("/robots", json={"name": "gone", **two_link(0.2)}).status_code == 201
    assert api.get("/robots/gone").json()["content_hash"] != plan["robot_hash"]


def _plot_rows(api: TestClient, plan_id: str) -> int:
    """Rows of the time plot (q, q̇, q̈, and τ when drawn): its height is 2.1 rows + 0.6 in."""
    import re

    svg = api.get(f"/plans/{plan_id}/plot.svg").text
    height = float(re.search(r'<svg[^>]* height="([0-9.]+)pt"', svg).group(1))  # type: ignore[union-attr]
    return round((height / 72 - 0.6) / 2.1)


def test_plots_draw_torques_only_for_the_robot_the_plan_was_made_for(api: TestClient) -> None:
    assert api.post("/robots", json={"name": "arm", **two_link()}).status_code == 201
    dyn = {"robot": "arm", **PLAN, "options": {"dynamics": True}}
    now, later = api.post("/plans", json=dyn).json(), api.post("/plans", json=dyn).json()
    assert _plot_rows(api, now["id"]) == 4  # q, q̇, q̈, τ
    assert api.put("/robots/arm", json=two_link(0.7, 0.3)).status_code == 200
    assert _plot_rows(api, later["id"]) == 3  # the arm changed: no τ from the wrong arm
    plain = api.post("/plans", json={"robot": "arm", **PLAN}).json()
    assert _plot_rows(api, plain["id"]) == 3


def test_an_old_database_file_is_migrated(tmp_path: Path) -> None:
    """A file written before robot_hash and the robot columns existed: its robot
    loads, its names still clash ignoring case, new plans record hashes."""
    import json

    db = tmp_path / "old.sqlite3"
    with sqlite3.connect(db) as conn:
        conn.executescript(
            "CREATE TABLE plans (id TEXT PRIMARY KEY, created REAL NOT NULL, robot TEXT NOT "
            "NULL, request TEXT NOT NULL, response TEXT NOT NULL);"
            "CREATE TABLE robots (name TEXT PRIMARY KEY, created REAL NOT NULL, definition "
            "TEXT NOT NULL);")
        conn.execute("INSERT INTO robots VALUES ('Legacy', 1.0, ?)",
                     (json.dumps({"name": "Legacy", **two_link()}),))
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as api:
        info = api.get("/robots/Legacy").json()
        assert info["origin"] == "dh" and info["created"] == 1.0
        assert api.post("/robots", json={"name": "legacy", **two_link()}).status_code == 409
        plan = api.post("/plans", json={"robot": "Legacy", **PLAN}).json()
        assert plan["robot_hash"] == info["content_hash"]
