"""The plan store: growth per 1000 plans, bytes per stored answer, save and read
times, and the retention sweep.

Real answers: POST /plans bodies of the service's own pipeline (``service.worker``,
switching only, PUMA 560): a 2-point rest-to-rest plan ("small") and a
5-waypoint plan. Each is stored 1000 times under new ids, (a) as the store kept
them before compression (JSON text, the same SQLite schema and pragmas) and (b)
as it keeps them now (zlib level 1 plus a summary row); the growth is the
database file plus its WAL after a checkpoint. Then the retention sweep deletes
the oldest 900 of 1000 (by count) and the file size after it is measured (new
files use auto_vacuum=INCREMENTAL). Times: medians of 5 rounds.

Run: ``.venv/bin/python -m benchmarks.run store``.
"""

from __future__ import annotations

import sqlite3
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from pydantic_core import to_json

from service.store import Store, new_id
from service.worker import run_request
from tests import service_cases as cases

PLANS = 1000
ROUNDS = 5


def _answers() -> dict[str, tuple[dict[str, Any], dict[str, Any]]]:
    small = {"robot": "puma560", "waypoints": [{"q": cases.Q0}, {"q": cases.Q1}]}
    out = {}
    for name, req in (("2-point (small)", small), ("5 waypoints", cases.five_waypoints())):
        res = run_request(req)
        if res["status"] != "ok":
            raise RuntimeError(res)
        out[name] = (req, res["response"])
    return out


def _size(path: Path) -> int:
    with sqlite3.connect(path) as db:
        db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    return sum(p.stat().st_size for p in path.parent.glob(path.name + "*"))


def _old_save(store: Store, req: dict[str, Any], body: bytes, robot_hash: str) -> None:
    """The store's save before compression (JSON text in the response column)."""
    with store._db() as db:
        db.execute("INSERT INTO plans (id, created, robot, request, response, robot_hash) "
                   "VALUES (?, ?, ?, ?, ?, ?)", (new_id(), time.time(), "puma560",
                                                 to_json(req).decode(), body.decode(),
                                                 robot_hash))


def _fill(folder: Path, req: dict[str, Any], resp: dict[str, Any],
          compressed: bool) -> tuple[Store, Path, float]:
    path = folder / ("new.sqlite3" if compressed else "old.sqlite3")
    store = Store(path)
    body = to_json(resp)
    t0 = time.perf_counter()
    for _ in range(PLANS):
        if compressed:
            store.save_plan(new_id(), "puma560", req, body, resp["robot_hash"], resp)
        else:
            _old_save(store, req, body, resp["robot_hash"])
    return store, path, (time.perf_counter() - t0) / PLANS


def _round(req: dict[str, Any], resp: dict[str, Any]) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        base = _size(Path(Store(folder / "empty.sqlite3").path))
        _, old_path, old_save = _fill(folder, req, resp, compressed=False)
        store, new_path, new_save = _fill(folder, req, resp, compressed=True)
        ident = store.list_plans(limit=1)[0]["id"]
        t0 = time.perf_counter()
        for _ in range(200):
            store.plan_bytes(ident)
        read = (time.perf_counter() - t0) / 200
        old_mb, new_mb = _size(old_path) - base, _size(new_path) - base
        t0 = time.perf_counter()
        swept = store.sweep(None, PLANS // 10)["plans"]
        sweep = time.perf_counter() - t0
        if swept != PLANS - PLANS // 10 or store.count_plans() != PLANS // 10:
            raise RuntimeError(f"the sweep deleted {swept}")
        after = _size(new_path) - base
        return {"old_mb": old_mb / 1e6, "new_mb": new_mb / 1e6, "old_save": old_save * 1e3,
                "new_save": new_save * 1e3, "read": read * 1e3, "sweep": sweep * 1e3,
                "after_mb": after / 1e6, "body": len(to_json(resp)),
                "stored": store.list_plans(limit=1)[0]["stored_bytes"]}


def main() -> str:
    rows = []
    for name, (req, resp) in _answers().items():
        runs = [_round(req, resp) for _ in range(ROUNDS)]
        m = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
        rows.append(f"| {name} | {m['body'] / 1e3:.1f} KB | {m['stored'] / 1e3:.1f} KB "
                    f"({m['body'] / m['stored']:.1f}x) | {m['old_mb']:.2f} MB | "
                    f"**{m['new_mb']:.2f} MB** | {m['old_save']:.3f} / {m['new_save']:.3f} ms | "
                    f"{m['read']:.3f} ms | {m['sweep']:.0f} ms | {m['after_mb']:.2f} MB |")
    return "\n".join([
        "## store", "",
        f"Stored plans (`service/store_plans.py`): {PLANS} copies of one real answer per row "
        f"(POST /plans bodies, switching, PUMA 560), medians of {ROUNDS} rounds. Growth: the "
        "SQLite file and its WAL after a checkpoint, minus an empty store. Before: the "
        "answer as JSON text (the store until issue 13); now: zlib level 1 plus a status "
        f"summary. Sweep: retention by count deleting {PLANS - PLANS // 10} of {PLANS} "
        "plans, then incremental vacuum; the file size after it.", "",
        "| answer | JSON | stored | growth per 1000, before | growth per 1000, now | "
        "save before / now | read (decompress) | sweep | file after sweep |",
        "|---|---|---|---|---|---|---|---|---|", *rows])
