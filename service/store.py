"""Persistent storage of plans, jobs and user robots: stdlib SQLite in WAL mode.

One connection per thread, kept open (sqlite3 connections must stay in their
thread; the request thread pool and the job threads are long-lived). Keeping
it open matters for speed: closing the last connection to a WAL database
checkpoints and fsyncs (about 10 ms a request here), and with
``synchronous=NORMAL`` a WAL commit does not fsync. Each operation is its own
transaction. Documents are stored as JSON text.
"""

from __future__ import annotations

import json
import sqlite3
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from pydantic_core import to_json

_SCHEMA = """
CREATE TABLE IF NOT EXISTS plans (
    id TEXT PRIMARY KEY, created REAL NOT NULL, robot TEXT NOT NULL,
    request TEXT NOT NULL, response TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY, status TEXT NOT NULL, created REAL NOT NULL, updated REAL NOT NULL,
    request TEXT NOT NULL, plan_id TEXT, error TEXT, owner INTEGER);
CREATE TABLE IF NOT EXISTS robots (
    name TEXT PRIMARY KEY, created REAL NOT NULL, definition TEXT NOT NULL);
"""

ACTIVE = ("queued", "running")


def _dumps(value: Any) -> str:
    """JSON text like ``json.dumps`` (NaN/Infinity as constants), ~7x faster on plans."""
    return to_json(value).decode()


def new_id() -> str:
    return uuid.uuid4().hex


class Store:
    """Plans, jobs and robot definitions in one SQLite file at ``path``."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        self._local = threading.local()
        if self.path != ":memory:":
            Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        with self._db() as db:
            db.execute("PRAGMA journal_mode=WAL")
            db.executescript(_SCHEMA)

    def _connect(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, timeout=30.0)
        db.execute("PRAGMA synchronous=NORMAL")
        return db

    @contextmanager
    def _db(self) -> Iterator[sqlite3.Connection]:
        """This thread's connection, inside one transaction (committed on exit)."""
        db: sqlite3.Connection | None = getattr(self._local, "db", None)
        if db is None:
            db = self._local.db = self._connect()
        with db:
            yield db

    def ping(self) -> bool:
        """A fresh connection answers (not this thread's cached one)."""
        try:
            db = self._connect()
            try:
                db.execute("SELECT 1").fetchone()
            finally:
                db.close()
            return True
        except sqlite3.Error:
            return False

    # plans ---------------------------------------------------------------------------------
    def save_plan(self, plan_id: str, robot: str, request: dict[str, Any],
                  response: dict[str, Any] | bytes) -> None:
        """Store a plan response (a dict, or its JSON bytes when already serialised)."""
        text = response.decode() if isinstance(response, bytes) else _dumps(response)
        with self._db() as db:
            db.execute("INSERT OR REPLACE INTO plans VALUES (?, ?, ?, ?, ?)",
                       (plan_id, time.time(), robot, _dumps(request), text))

    def get_plan(self, plan_id: str) -> dict[str, Any] | None:
        with self._db() as db:
            row = db.execute("SELECT response FROM plans WHERE id = ?", (plan_id,)).fetchone()
        return None if row is None else json.loads(row[0])

    # jobs ----------------------------------------------------------------------------------
    def create_job(self, request: dict[str, Any]) -> dict[str, Any]:
        now, job_id = time.time(), new_id()
        with self._db() as db:
            db.execute("INSERT INTO jobs VALUES (?, 'queued', ?, ?, ?, NULL, NULL, NULL)",
                       (job_id, now, now, _dumps(request)))
        return {"id": job_id, "status": "queued", "created": now, "updated": now,
                "plan_id": None, "error": None}

    def update_job(self, job_id: str, status: str, *, plan_id: str | None = None,
                   error: dict[str, Any] | None = None, only_if: tuple[str, ...] = ()) -> bool:
        """Set a job's status; with ``only_if`` only from those states. True if changed."""
        sql = "UPDATE jobs SET status = ?, updated = ?, plan_id = ?, error = ? WHERE id = ?"
        args: list[Any] = [status, time.time(), plan_id,
                           None if error is None else _dumps(error), job_id]
        if only_if:
            sql += f" AND status IN ({', '.join('?' * len(only_if))})"
            args += list(only_if)
        with self._db() as db:
            return db.execute(sql, args).rowcount > 0

    def claim_job(self, job_id: str, owner: int) -> bool:
        """queued -> running, owned by process ``owner`` (pid). False if not queued."""
        with self._db() as db:
            return db.execute("UPDATE jobs SET status = 'running', updated = ?, owner = ? "
                              "WHERE id = ? AND status = 'queued'",
                              (time.time(), owner, job_id)).rowcount > 0

    def running_owners(self) -> dict[str, int | None]:
        with self._db() as db:
            rows = db.execute("SELECT id, owner FROM jobs WHERE status = 'running'").fetchall()
        return {r[0]: r[1] for r in rows}

    def job_status(self, job_id: str) -> str | None:
        with self._db() as db:
            row = db.execute("SELECT status FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return None if row is None else str(row[0])

    def get_job(self, job_id: str) -> dict[str, Any] | None:
        with self._db() as db:
            row = db.execute("SELECT id, status, created, updated, plan_id, error FROM jobs "
                             "WHERE id = ?", (job_id,)).fetchone()
        if row is None:
            return None
        return {"id": row[0], "status": row[1], "created": row[2], "updated": row[3],
                "plan_id": row[4], "error": None if row[5] is None else json.loads(row[5])}

    def job_request(self, job_id: str) -> dict[str, Any]:
        with self._db() as db:
            row = db.execute("SELECT request FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return json.loads(row[0])

    def jobs_in(self, statuses: tuple[str, ...]) -> list[str]:
        with self._db() as db:
            rows = db.execute(f"SELECT id FROM jobs WHERE status IN "
                              f"({', '.join('?' * len(statuses))}) ORDER BY created",
                              statuses).fetchall()
        return [r[0] for r in rows]

    # robots --------------------------------------------------------------------------------
    def save_robot(self, name: str, definition: dict[str, Any]) -> None:
        with self._db() as db:
            db.execute("INSERT OR REPLACE INTO robots VALUES (?, ?, ?)",
                       (name, time.time(), _dumps(definition)))

    def robot(self, name: str) -> dict[str, Any] | None:
        """One stored definition by name (a primary-key lookup), None if absent."""
        with self._db() as db:
            row = db.execute("SELECT definition FROM robots WHERE name = ?", (name,)).fetchone()
        return None if row is None else json.loads(row[0])

    def robots(self) -> dict[str, dict[str, Any]]:
        with self._db() as db:
            rows = db.execute("SELECT name, definition FROM robots ORDER BY created").fetchall()
        return {name: json.loads(d) for name, d in rows}
