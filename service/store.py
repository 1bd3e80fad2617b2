"""Persistent storage of plans, jobs and user robots: stdlib SQLite in WAL mode.

One connection per thread, kept open (sqlite3 connections must stay in their
thread; the request thread pool and the job threads are long-lived). Keeping
it open matters for speed: closing the last connection to a WAL database
checkpoints and fsyncs (about 10 ms a request here), and with
``synchronous=NORMAL`` a WAL commit does not fsync. Each operation is its own
transaction. Documents are stored as JSON text (plans compressed:
``service.store_plans``).
"""

from __future__ import annotations

import json
import sqlite3
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Any, TypedDict

from pydantic_core import to_json

from service.store_plans import PLAN_COLUMNS, PLAN_INDEXES, PlanRows

_SCHEMA = """
CREATE TABLE IF NOT EXISTS plans (
    id TEXT PRIMARY KEY, created REAL NOT NULL, robot TEXT NOT NULL,
    request TEXT NOT NULL, response TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS jobs (
    id TEXT PRIMARY KEY, status TEXT NOT NULL, created REAL NOT NULL, updated REAL NOT NULL,
    request TEXT NOT NULL, plan_id TEXT, error TEXT, owner INTEGER);
CREATE TABLE IF NOT EXISTS robots (
    name TEXT PRIMARY KEY, created REAL NOT NULL, definition TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS typicals (
    plan_id TEXT PRIMARY KEY, created REAL NOT NULL, terms TEXT NOT NULL);
"""
# Columns added after the first release: (table, column, type). Added to old files on open.
_ADDED = (("plans", "robot_hash", "TEXT"), ("jobs", "robot", "TEXT"),
          ("robots", "name_key", "TEXT"), ("robots", "content_hash", "TEXT"),
          ("robots", "updated", "REAL"), *PLAN_COLUMNS)


class StoredRobot(TypedDict):
    """A user robot as stored: its definition (the POST /robots body), the content
    hash of the arm it built when stored (``Arm.content_hash``), times (s since epoch)."""

    name: str
    definition: dict[str, Any]
    content_hash: str | None
    created: float
    updated: float

ACTIVE = ("queued", "running")


def _dumps(value: Any) -> str:
    """JSON text like ``json.dumps`` (NaN/Infinity as constants), ~7x faster on plans."""
    return to_json(value).decode()


def new_id() -> str:
    return uuid.uuid4().hex


class Store(PlanRows):
    """Plans (``service.store_plans``), jobs and robot definitions in one SQLite
    file at ``path``."""

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        self._local = threading.local()
        if self.path != ":memory:":
            Path(self.path).parent.mkdir(parents=True, exist_ok=True)
        with self._db() as db:
            db.execute("PRAGMA auto_vacuum=INCREMENTAL")  # a new file only: before tables
            db.execute("PRAGMA journal_mode=WAL")
            db.executescript(_SCHEMA)
            _migrate(db)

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

    # jobs ----------------------------------------------------------------------------------
    def create_job(self, request: dict[str, Any],
                   robot: StoredRobot | None = None) -> dict[str, Any]:
        """A queued job for ``request``; ``robot``: the user robot's row as it was when
        the job was submitted (the job plans with exactly that definition)."""
        now, job_id = time.time(), new_id()
        with self._db() as db:
            db.execute("INSERT INTO jobs (id, status, created, updated, request, robot) "
                       "VALUES (?, 'queued', ?, ?, ?, ?)",
                       (job_id, now, now, _dumps(request),
                        None if robot is None else _dumps(robot)))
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

    def job_robot(self, job_id: str) -> StoredRobot | None:
        """The user robot's row stored with the job at submit time (None: a built-in,
        or a job from before robots were stored with jobs)."""
        with self._db() as db:
            row = db.execute("SELECT robot FROM jobs WHERE id = ?", (job_id,)).fetchone()
        if row is None or row[0] is None:
            return None
        stored: StoredRobot = json.loads(row[0])
        return stored

    def jobs_in(self, statuses: tuple[str, ...]) -> list[str]:
        with self._db() as db:
            rows = db.execute(f"SELECT id FROM jobs WHERE status IN "
                              f"({', '.join('?' * len(statuses))}) ORDER BY created",
                              statuses).fetchall()
        return [r[0] for r in rows]

    # robots --------------------------------------------------------------------------------
    def add_robot(self, name: str, definition: dict[str, Any], content_hash: str) -> str | None:
        """Store a new robot; names are unique ignoring case. Returns None, or the
        existing name that ``name`` clashes with (nothing is stored then)."""
        existing = self.robot_named_like(name)
        if existing is not None:
            return existing
        now = time.time()
        try:
            with self._db() as db:
                db.execute("INSERT INTO robots (name, created, definition, name_key, "
                           "content_hash, updated) VALUES (?, ?, ?, ?, ?, ?)",
                           (name, now, _dumps(definition), name.lower(), content_hash, now))
        except sqlite3.IntegrityError:  # another process stored it just now
            return self.robot_named_like(name) or name
        return None

    def replace_robot(self, name: str, definition: dict[str, Any], content_hash: str) -> bool:
        """Replace the definition of the robot called exactly ``name``; False if absent."""
        with self._db() as db:
            return db.execute("UPDATE robots SET definition = ?, content_hash = ?, updated = ? "
                              "WHERE name = ?", (_dumps(definition), content_hash, time.time(),
                                                 name)).rowcount > 0

    def delete_robot(self, name: str) -> bool:
        """Remove the robot called exactly ``name`` (its plans stay); False if absent."""
        with self._db() as db:
            return db.execute("DELETE FROM robots WHERE name = ?", (name,)).rowcount > 0

    def robot_named_like(self, name: str) -> str | None:
        """The stored name equal to ``name`` ignoring case, if any."""
        with self._db() as db:
            row = db.execute("SELECT name FROM robots WHERE name_key = ?",
                             (name.lower(),)).fetchone()
        return None if row is None else str(row[0])

    def robot(self, name: str) -> StoredRobot | None:
        """One stored robot by exact name (a primary-key lookup), None if absent."""
        with self._db() as db:
            row = db.execute(f"SELECT {_ROBOT_COLUMNS} FROM robots WHERE name = ?",
                             (name,)).fetchone()
        return None if row is None else _robot(row)

    def robot_version(self, name: str) -> tuple[str | None, float] | None:
        """(content hash, updated) of the robot called ``name`` without its definition
        (a cheap check that a cached arm is current), None if absent."""
        with self._db() as db:
            row = db.execute("SELECT content_hash, COALESCE(updated, created) FROM robots "
                             "WHERE name = ?", (name,)).fetchone()
        return None if row is None else (row[0], float(row[1]))

    def robot_names(self) -> list[str]:
        """Every stored robot's name, oldest first (no definitions parsed)."""
        with self._db() as db:
            return [r[0] for r in db.execute("SELECT name FROM robots ORDER BY created")]

    def robots(self) -> list[StoredRobot]:
        """Every stored robot, oldest first."""
        with self._db() as db:
            rows = db.execute(f"SELECT {_ROBOT_COLUMNS} FROM robots ORDER BY created").fetchall()
        return [_robot(r) for r in rows]

    # typical trajectories (service/typicals.py) ------------------------------------------
    def save_typical(self, plan_id: str, terms: bytes) -> None:
        """Store a plan's typical trajectory (its JSON), replacing an older one."""
        with self._db() as db:
            db.execute("INSERT OR REPLACE INTO typicals VALUES (?, ?, ?)",
                       (plan_id, time.time(), terms.decode()))

    def get_typical(self, plan_id: str) -> bytes | None:
        """A plan's typical trajectory as stored (JSON bytes), None if absent."""
        with self._db() as db:
            row = db.execute("SELECT terms FROM typicals WHERE plan_id = ?",
                             (plan_id,)).fetchone()
        return None if row is None else str(row[0]).encode()


_ROBOT_COLUMNS = "name, definition, content_hash, created, updated"


def _robot(row: tuple[Any, ...]) -> StoredRobot:
    name, definition, content_hash, created, updated = row
    return StoredRobot(name=name, definition=json.loads(definition), content_hash=content_hash,
                       created=created, updated=created if updated is None else updated)


def _migrate(db: sqlite3.Connection) -> None:
    """Add the columns of ``_ADDED`` missing from an older file, and the index that
    keeps robot names unique ignoring case (not created when an old file already
    holds two names differing only in case; add_robot still checks)."""
    for table, column, kind in _ADDED:
        have = {r[1] for r in db.execute(f"PRAGMA table_info({table})")}
        if column not in have:
            db.execute(f"ALTER TABLE {table} ADD COLUMN {column} {kind}")
    for sql in PLAN_INDEXES:
        db.execute(sql)
    db.execute("UPDATE robots SET name_key = lower(name) WHERE name_key IS NULL")
    with suppress(sqlite3.IntegrityError):
        db.execute("CREATE UNIQUE INDEX IF NOT EXISTS robots_name_key ON robots (name_key)")
