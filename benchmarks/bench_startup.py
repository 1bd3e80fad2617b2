"""Start-up: from ``phaseplan serve`` to /ready answering 200, in a fresh cache
(the first start of a checkout: the planner's numba kernels and the compiled
recurrence are built) and in a warm one.

``phaseplan serve`` as ``make serve`` runs it: one uvicorn process per core
(``--workers 2`` here), one job worker each, ``PHASEPLAN_PREBUILD=puma560:5``
(and, for comparison, without prebuild). Fresh: ``PHASEPLAN_CACHE`` a new empty
folder (so also ``NUMBA_CACHE_DIR`` unset); warm: the same folder again. The
clock runs from the spawn to the first 200 of /ready; /ready polled every 50 ms.
One fresh start per configuration (each costs minutes of CPU), warm: median of 3.

Run: ``.venv/bin/python -m benchmarks.run startup``.
"""

from __future__ import annotations

import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
TIMEOUT = 900.0


def _port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _start(cache: Path, db: Path, prebuild: str) -> float:
    """Seconds from spawning the service to /ready 200."""
    port = _port()
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PHASEPLAN_CACHE=str(cache), PHASEPLAN_DB_PATH=str(db),
               PHASEPLAN_PREBUILD=prebuild, PHASEPLAN_JOB_WORKERS="1")
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "service.cli", "serve", "--port", str(port),
                             "--workers", "2"], cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        while time.perf_counter() - t0 < TIMEOUT:
            try:
                if httpx.get(f"http://127.0.0.1:{port}/ready", timeout=2).status_code == 200:
                    return time.perf_counter() - t0
            except httpx.HTTPError:
                pass
            time.sleep(0.05)
        raise RuntimeError("the service did not get ready")
    finally:
        proc.terminate()
        proc.wait(30)


def main() -> str:
    rows = []
    for prebuild in ("puma560:5", ""):
        with tempfile.TemporaryDirectory() as tmp:
            cache, db = Path(tmp) / "cache", Path(tmp) / "db.sqlite3"
            fresh = _start(cache, db, prebuild)
            warm = statistics.median(_start(cache, db, prebuild) for _ in range(3))
        rows.append(f"| {prebuild or '(none)'} | **{fresh:.1f} s** | {warm:.1f} s |")
    return "\n".join([
        "## startup", "",
        "`phaseplan serve --workers 2` (as `make serve` on 2 cores: 2 uvicorn processes, "
        "one job worker each) until GET /ready answers 200. Fresh: an empty "
        "`PHASEPLAN_CACHE` (first start: numba kernels compiled, one process compiling "
        "while the others wait on the cache lock and load; the compiled recurrence built "
        "with gcc); warm: the same cache again, median of 3.", "",
        "| PHASEPLAN_PREBUILD | fresh cache | warm cache |", "|---|---|---|", *rows])
