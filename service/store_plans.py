"""The plans table of the store: saved compressed, listed, deleted, swept.

A plan's response (and its request) is stored as zlib-compressed JSON
(``COMPRESSION``, level 1: ~2.7x smaller, ~0.15 ms for a 20 KB answer here);
rows written before compression keep their JSON text and are read as they are.
Each row also keeps a small summary (every method's status and duration) so
listing never decompresses a response. Listing is newest first, paged by a
keyset cursor (``created``, ``id``), so deleting while paging skips nothing.
The retention sweep removes plans older than a maximum age and beyond a maximum
count (newest kept), and finished jobs older than the maximum age.
"""

from __future__ import annotations

import base64
import json
import sqlite3
import time
import zlib
from collections.abc import Callable
from contextlib import AbstractContextManager
from typing import Any, TypedDict

from pydantic_core import to_json

COMPRESSION = 1
FINISHED = ("succeeded", "failed", "cancelled")
PLAN_COLUMNS = (("plans", "response_z", "BLOB"), ("plans", "request_z", "BLOB"),
                ("plans", "summary", "TEXT"))
PLAN_INDEXES = ("CREATE INDEX IF NOT EXISTS plans_created ON plans (created, id)",
                "CREATE INDEX IF NOT EXISTS plans_robot_created ON plans (robot, created, id)")


class PlanRow(TypedDict):
    """One stored plan as listed: id, robot, robot_hash, created (s since epoch),
    methods {name: {status, duration}}, stored bytes (compressed)."""

    id: str
    robot: str
    robot_hash: str | None
    created: float
    methods: dict[str, dict[str, Any]]
    stored_bytes: int


def summary(response: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Every method's status and duration (s, None without a plan) of a response."""
    return {m: {"status": p.get("status"), "duration": p.get("duration")}
            for m, p in (response.get("plans") or {}).items()}


def encode_cursor(created: float, plan_id: str) -> str:
    return base64.urlsafe_b64encode(to_json([created, plan_id])).decode().rstrip("=")


def decode_cursor(cursor: str) -> tuple[float, str] | None:
    """(created, id) of a cursor, None if it is not one of ours."""
    try:
        created, plan_id = json.loads(base64.urlsafe_b64decode(cursor + "=" * (-len(cursor) % 4)))
        return float(created), str(plan_id)
    except (ValueError, TypeError):
        return None


class PlanRows:
    """Plan storage; mixed into ``service.store.Store`` (which provides ``_db``)."""

    def _db(self) -> AbstractContextManager[sqlite3.Connection]:  # pragma: no cover
        raise NotImplementedError

    def save_plan(self, plan_id: str, robot: str, request: dict[str, Any],
                  response: dict[str, Any] | bytes, robot_hash: str | None = None,
                  response_dict: dict[str, Any] | None = None) -> None:
        """Store a plan response (a dict, or its JSON bytes when already serialised;
        then ``response_dict`` is the same response as a dict, for the summary) with
        the content hash of the robot it was planned for."""
        raw = response if isinstance(response, bytes) else to_json(response)
        doc = response if isinstance(response, dict) else response_dict or json.loads(raw)
        row = (plan_id, time.time(), robot, robot_hash, zlib.compress(raw, COMPRESSION),
               zlib.compress(to_json(request), COMPRESSION), to_json(summary(doc)).decode())
        self._write_soon(lambda db: db.execute(
            "INSERT OR REPLACE INTO plans (id, created, robot, request, response, "
            "robot_hash, response_z, request_z, summary) VALUES (?, ?, ?, '', '', ?, ?, ?, ?)",
            row))

    def _write_soon(self, write: Callable[[sqlite3.Connection], Any],
                    patience: float = 30.0) -> None:
        """Run ``write`` in its own transaction, retrying every 0.2-2 ms while another
        process holds the write lock (up to ``patience`` s). SQLite's own busy handler
        sleeps 1, 2, 5, 10, ... 100 ms between tries, which with two service processes
        saving ~100 plans/s each turned a 0.3 ms write into a tail of hundreds of ms."""
        delay, end = 2e-4, time.monotonic() + patience
        while True:
            with self._db() as db:
                db.execute("PRAGMA busy_timeout = 0")
                try:
                    write(db)
                    return
                except sqlite3.OperationalError as exc:
                    if "locked" not in str(exc) and "busy" not in str(exc):
                        raise
                    if time.monotonic() > end:
                        raise
                    db.rollback()
                finally:
                    db.execute("PRAGMA busy_timeout = 30000")
            time.sleep(delay)
            delay = min(2 * delay, 2e-3)

    def plan_bytes(self, plan_id: str) -> bytes | None:
        """The stored response's JSON bytes, None if there is no such plan."""
        with self._db() as db:
            row = db.execute("SELECT response_z, response FROM plans WHERE id = ?",
                             (plan_id,)).fetchone()
        if row is None:
            return None
        return zlib.decompress(row[0]) if row[0] is not None else str(row[1]).encode()

    def get_plan(self, plan_id: str) -> dict[str, Any] | None:
        raw = self.plan_bytes(plan_id)
        return None if raw is None else json.loads(raw)

    def plan_request(self, plan_id: str) -> dict[str, Any] | None:
        """The request a stored plan was made from, None if there is no such plan."""
        with self._db() as db:
            row = db.execute("SELECT request_z, request FROM plans WHERE id = ?",
                             (plan_id,)).fetchone()
        if row is None:
            return None
        return json.loads(zlib.decompress(row[0]) if row[0] is not None else row[1])

    def delete_plan(self, plan_id: str) -> bool:
        """Remove a stored plan; False if there is none."""
        with self._db() as db:
            return db.execute("DELETE FROM plans WHERE id = ?", (plan_id,)).rowcount > 0

    def list_plans(self, *, robot: str | None = None, created_after: float | None = None,
                   created_before: float | None = None, limit: int = 50,
                   after: tuple[float, str] | None = None) -> list[PlanRow]:
        """Stored plans, newest first: at most ``limit``, after the cursor position
        ``after`` (created, id), of ``robot``, created in (created_after, created_before)
        (s since epoch)."""
        where, args = [], []
        for cond, value in (("robot = ?", robot), ("created > ?", created_after),
                            ("created < ?", created_before)):
            if value is not None:
                where.append(cond)
                args.append(value)
        if after is not None:
            where.append("(created < ? OR (created = ? AND id < ?))")
            args += [after[0], after[0], after[1]]
        sql = ("SELECT id, robot, robot_hash, created, summary, "
               "COALESCE(LENGTH(response_z), LENGTH(response)) FROM plans"
               + (" WHERE " + " AND ".join(where) if where else "")
               + " ORDER BY created DESC, id DESC LIMIT ?")
        with self._db() as db:
            rows = db.execute(sql, [*args, limit]).fetchall()
        return [PlanRow(id=r[0], robot=r[1], robot_hash=r[2], created=r[3],
                        methods=json.loads(r[4]) if r[4] else {}, stored_bytes=int(r[5] or 0))
                for r in rows]

    def count_plans(self) -> int:
        with self._db() as db:
            return int(db.execute("SELECT COUNT(*) FROM plans").fetchone()[0])

    def sweep(self, max_age: float | None, max_count: int | None,
              now: float | None = None) -> dict[str, int]:
        """Retention: delete plans created more than ``max_age`` s before ``now`` and
        all but the newest ``max_count``, and finished jobs older than ``max_age``;
        then give freed pages back to the file system (incremental vacuum, for files
        created with auto_vacuum). Returns the numbers deleted."""
        now = time.time() if now is None else now
        plans = jobs = 0
        with self._db() as db:
            if max_age is not None:
                plans += db.execute("DELETE FROM plans WHERE created < ?",
                                    (now - max_age,)).rowcount
                jobs += db.execute(f"DELETE FROM jobs WHERE updated < ? AND status IN "
                                   f"({', '.join('?' * len(FINISHED))})",
                                   (now - max_age, *FINISHED)).rowcount
            if max_count is not None:
                plans += db.execute("DELETE FROM plans WHERE id IN (SELECT id FROM plans "
                                    "ORDER BY created DESC, id DESC LIMIT -1 OFFSET ?)",
                                    (max_count,)).rowcount
        if plans or jobs:
            with self._db() as db:  # executescript steps the pragma to its end
                db.executescript("PRAGMA incremental_vacuum;")
        return {"plans": plans, "jobs": jobs}
