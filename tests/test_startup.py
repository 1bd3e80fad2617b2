"""Start-up as a user meets it: the log says when the planner's kernels compile
(first start only) and when the process is ready; /ready answers 503 with the
reason until then."""

from __future__ import annotations

import logging
import threading
import time
from pathlib import Path

import httpx
import pytest

from service import startup
from tests.service_fixtures import Server


def test_a_fresh_cache_is_announced(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                    caplog: pytest.LogCaptureFixture) -> None:
    monkeypatch.setattr(startup, "kernel_cache", lambda: (tmp_path, False))
    s = startup.Startup()
    assert s.reason(True) == "loading the planner's compiled kernels"
    with caplog.at_level(logging.INFO, logger="phaseplan"):
        s.watch(lambda: True, threading.Event())
    text = caplog.text
    assert f"compiling planner kernels (first start only; cache in {tmp_path})" in text
    assert "planner kernels ready" in text and "ready in " in text
    assert "job workers ready in " in text
    assert s.kernels.is_set() and s.ready_at is not None


def test_reasons() -> None:
    s = startup.Startup()
    assert s.reason(False) == "the database does not answer"
    s.compiling = True
    assert "compiling" in s.reason(True)
    s.kernels.set()
    assert s.reason(True) == ""  # plans are served; the job workers are reported apart
    assert s.job_reason(0, 2).startswith("starting job workers (0 of 2 ready")
    assert s.job_reason(2, 2) == ""


def test_a_cached_start_is_not_called_compiling(monkeypatch: pytest.MonkeyPatch,
                                                tmp_path: Path,
                                                caplog: pytest.LogCaptureFixture) -> None:
    monkeypatch.setattr(startup, "kernel_cache", lambda: (tmp_path, True))
    with caplog.at_level(logging.INFO, logger="phaseplan"):
        startup.Startup().load_kernels()
    assert "compiling" not in caplog.text and "planner kernels ready" in caplog.text


@pytest.mark.integration
def test_ready_says_why_until_it_is(tmp_path: Path) -> None:
    srv = Server(tmp_path / "db.sqlite3", PHASEPLAN_JOB_WORKERS="1")
    srv.start()
    try:
        answers = []
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            r = httpx.get(srv.url + "/ready", timeout=5)
            answers.append((r.status_code, r.json()))
            if r.status_code == 200:
                break
            assert r.headers["retry-after"]
            time.sleep(0.02)
        assert answers[-1][0] == 200 and answers[-1][1]["reason"] == ""
        for status, body in answers[:-1]:
            assert status == 503 and body["status"] == "starting" and body["reason"], body
        log = srv.log.read_text()
        for _ in range(100):  # the watcher logs within its 0.1 s poll of the workers
            if "] ready in " in log:
                break
            time.sleep(0.1)
            log = srv.log.read_text()
        assert "planner kernels ready" in log and "] ready in " in log, log[-2000:]
    finally:
        srv.stop()


def test_startup_objects_are_frozen_out_of_the_collector(monkeypatch: pytest.MonkeyPatch,
                                                          tmp_path: Path) -> None:
    """After the warm-up every object alive is frozen (gc.freeze): a full collection no
    longer scans the imported libraries (~130 ms here before: a p99 latency tail)."""
    import gc

    monkeypatch.setattr(startup, "kernel_cache", lambda: (tmp_path, True))
    try:
        s = startup.Startup()
        s.watch(lambda: True, threading.Event())
        frozen = gc.get_freeze_count()
        assert frozen > 10_000
        assert len(gc.get_objects(generation=2)) < frozen
    finally:
        gc.unfreeze()
