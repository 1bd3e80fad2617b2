"""Stored plans as a resource: GET /plans pages and filters, DELETE /plans/{id},
the retention sweep by age and count, compressed rows (and old uncompressed ones)
read back byte for byte."""

from __future__ import annotations

import sqlite3
import warnings
import zlib
from collections.abc import Iterator
from pathlib import Path

import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from service.app import create_app
from service.settings import Settings
from service.store import Store
from tests import service_cases as cases


@pytest.fixture()
def api(tmp_path: Path) -> Iterator[TestClient]:
    app = create_app(Settings(db_path=tmp_path / "db.sqlite3", start_workers=False,
                              plan_max_age=0, plan_max_count=0))
    with TestClient(app) as c:
        yield c


def _set_created(db: Path, created: dict[str, float]) -> None:
    with sqlite3.connect(db) as conn:
        conn.executemany("UPDATE plans SET created = ? WHERE id = ?",
                         [(t, i) for i, t in created.items()])


def _post(api: TestClient, robot: str = "puma560") -> str:
    r = api.post("/plans", json=cases.switching(robot))
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


def _walk(api: TestClient, url: str) -> list[str]:
    ids: list[str] = []
    while url:
        r = api.get(url)
        assert r.status_code == 200, r.text
        ids += [i["id"] for i in r.json()["items"]]
        url = r.json()["next"]
    return ids


def test_pages_are_newest_first_and_complete(api: TestClient, tmp_path: Path) -> None:
    ids = [_post(api) for _ in range(7)]
    _set_created(tmp_path / "db.sqlite3", {i: 1000.0 + k for k, i in enumerate(ids)})
    assert _walk(api, "/plans?limit=3") == ids[::-1]
    first = api.get("/plans?limit=3").json()
    assert len(first["items"]) == 3 and first["next"]
    row = first["items"][0]
    assert row["robot"] == "puma560" and row["methods"]["switching"]["status"] == "ok"
    duration = api.get(f"/plans/{row['id']}").json()["plans"]["switching"]["duration"]
    assert row["methods"]["switching"]["duration"] == duration
    # deleting a plan already listed does not make the next page skip one
    assert api.delete(f"/plans/{first['items'][1]['id']}").status_code == 204
    rest = _walk(api, first["next"])
    assert rest == ids[::-1][3:]


def test_filters_by_robot_and_time(api: TestClient, tmp_path: Path) -> None:
    puma = [_post(api) for _ in range(3)]
    ur5 = [_post(api, "ur5") for _ in range(2)]
    _set_created(tmp_path / "db.sqlite3", {i: 2000.0 + k for k, i in
                                           enumerate(puma + ur5)})
    assert _walk(api, "/plans?robot=ur5") == ur5[::-1]
    assert _walk(api, "/plans?robot=puma560&created_after=2000.5") == puma[:0:-1]
    assert _walk(api, "/plans?created_after=2000.5&created_before=2003.5") == \
        (puma + ur5)[1:4][::-1]
    assert _walk(api, "/plans?robot=panda") == []


@pytest.mark.parametrize("query", ["limit=0", "limit=1001", "cursor=nonsense",
                                   "created_after=nan", "robot=../x"])
def test_bad_queries_are_named(api: TestClient, query: str) -> None:
    r = api.get(f"/plans?{query}")
    assert r.status_code == 422, r.text
    assert r.json()["errors"][0]["parameter"] == query.split("=")[0]


def test_delete_removes_the_plan_and_its_views(api: TestClient) -> None:
    pid = _post(api)
    assert api.get(f"/plans/{pid}/plot.svg").status_code == 200  # rendered and cached
    assert api.delete(f"/plans/{pid}").status_code == 204
    for path in ("", "/trajectory", "/plot.svg", "/plot.png", "/view"):
        r = api.get(f"/plans/{pid}{path}")
        assert r.status_code == 404 and r.json()["code"] == "not_found", path
    assert api.delete(f"/plans/{pid}").status_code == 404
    assert pid not in _walk(api, "/plans")


def test_get_answers_the_bytes_post_answered_compressed_in_the_store(
        api: TestClient, tmp_path: Path) -> None:
    r = api.post("/plans", json=cases.five_waypoints())
    pid = r.json()["id"]
    assert api.get(f"/plans/{pid}").content == r.content
    with sqlite3.connect(tmp_path / "db.sqlite3") as conn:
        blob, text = conn.execute("SELECT response_z, response FROM plans WHERE id = ?",
                                  (pid,)).fetchone()
    assert zlib.decompress(blob) == r.content and text == ""
    assert len(blob) < 0.6 * len(r.content)


def test_rows_stored_before_compression_are_read(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite3"
    with sqlite3.connect(db) as conn:  # the schema before compression
        conn.execute("CREATE TABLE plans (id TEXT PRIMARY KEY, created REAL NOT NULL, "
                     "robot TEXT NOT NULL, request TEXT NOT NULL, response TEXT NOT NULL, "
                     "robot_hash TEXT)")
        conn.execute("INSERT INTO plans VALUES ('old', 5.0, 'puma560', '{\"r\": 1}', "
                     "'{\"id\": \"old\", \"plans\": {}}', NULL)")
    store = Store(db)
    assert store.get_plan("old") == {"id": "old", "plans": {}}
    assert store.plan_request("old") == {"r": 1}
    assert [r["id"] for r in store.list_plans()] == ["old"]
    assert store.delete_plan("old") and store.get_plan("old") is None


def test_retention_by_age_and_count(tmp_path: Path) -> None:
    store = Store(tmp_path / "r.sqlite3")
    for k in range(10):
        store.save_plan(f"p{k}", "puma560", {}, {"plans": {}})
    _set_created(tmp_path / "r.sqlite3", {f"p{k}": 100.0 + k for k in range(10)})
    done = store.sweep(max_age=None, max_count=6, now=200.0)
    assert done["plans"] == 4
    assert [r["id"] for r in store.list_plans()] == [f"p{k}" for k in range(9, 3, -1)]
    done = store.sweep(max_age=93.5, max_count=None, now=200.0)  # created < 106.5 goes
    assert done["plans"] == 3
    assert [r["id"] for r in store.list_plans()] == ["p9", "p8", "p7"]
    old = store.create_job({"robot": "puma560"})["id"]
    queued = store.create_job({"robot": "puma560"})["id"]
    store.update_job(old, "succeeded", plan_id="p9")
    with sqlite3.connect(tmp_path / "r.sqlite3") as conn:
        conn.execute("UPDATE jobs SET updated = 10.0")
    assert store.sweep(max_age=50.0, max_count=None, now=200.0)["jobs"] == 1
    assert store.get_job(old) is None and store.get_job(queued) is not None


def test_the_service_sweeps_at_start(tmp_path: Path) -> None:
    db = tmp_path / "s.sqlite3"
    store = Store(db)
    for k in range(5):
        store.save_plan(f"p{k}", "puma560", {}, {"plans": {}})
    app = create_app(Settings(db_path=db, start_workers=False, plan_max_count=2))
    with TestClient(app) as c:
        ids = _walk(c, "/plans")
        deadline = 200
        while len(ids) > 2 and deadline:  # the sweep thread runs at start
            deadline -= 1
            ids = _walk(c, "/plans")
        assert len(ids) == 2
