"""Saving a plan while another process holds SQLite's write lock: retried every few
ms (``PlanRows._write_soon``), not after SQLite's own 1-100 ms busy sleeps; a lock
held beyond the patience still raises."""

from __future__ import annotations

import sqlite3
import threading
import time
from pathlib import Path

import pytest

from service.store import Store


def _hold_lock(path: Path, seconds: float, held: threading.Event) -> None:
    db = sqlite3.connect(path, timeout=0, isolation_level=None)
    db.execute("BEGIN IMMEDIATE")  # the write lock, as another service process saving
    held.set()
    time.sleep(seconds)
    db.execute("COMMIT")
    db.close()


def _locked(tmp_path: Path, seconds: float) -> tuple[Store, threading.Thread]:
    """A store whose database another connection holds locked for ``seconds``."""
    path = tmp_path / "db.sqlite3"
    store = Store(path)
    held = threading.Event()
    t = threading.Thread(target=_hold_lock, args=(path, seconds, held))
    t.start()
    assert held.wait(5)
    return store, t


def test_save_waits_for_the_lock_then_writes(tmp_path: Path) -> None:
    store, t = _locked(tmp_path, 0.2)
    store.save_plan("p1", "puma560", {"robot": "puma560"}, {"id": "p1", "plans": {}})
    t.join(5)
    assert store.get_plan("p1") == {"id": "p1", "plans": {}}


def test_a_lock_held_beyond_the_patience_raises(tmp_path: Path) -> None:
    store, t = _locked(tmp_path, 0.5)
    with pytest.raises(sqlite3.OperationalError):
        store._write_soon(lambda db: db.execute("DELETE FROM plans"), patience=0.05)
    t.join(5)
    store._write_soon(lambda db: db.execute("DELETE FROM plans"), patience=0.05)  # free now
