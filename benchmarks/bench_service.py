"""Service load test on loopback: switching plans (6-DOF, 5 waypoints)
through HTTP with an httpx asyncio driver, and /health latency while IPOPT
jobs run. Bounded in count and time; the server is a uvicorn subprocess on a
free 127.0.0.1 port with its own temporary database.

Anchors measured in the same run: the same request solved in-process
(``service.worker.run_request``), and /health on the idle server.
"""

from __future__ import annotations

import asyncio
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REQUESTS = 200  # plan requests in the load test
CONCURRENCY = 8
TIME_CAP = 60.0  # s, whatever the count
HEALTH_PROBES = 40


def _request() -> dict[str, Any]:
    qs = [[0.0] * 6, [0.5, 0.2, -0.3, 0.0, 0.1, 0.0], [0.8, 0.4, -0.6, 0.3, 0.2, -0.2],
          [0.4, 0.6, -0.9, 0.1, -0.3, 0.5], [0.0, 0.3, -0.2, -0.2, 0.0, 0.1]]
    return {"robot": "puma560", "waypoints": [{"q": q} for q in qs], "methods": ["switching"]}


def _slow() -> dict[str, Any]:
    return {**_request(), "robot": "ur5", "methods": ["optimal"],
            "options": {"torque_limits": True, "allowed_planning_time": 20.0}}


def _start(db: Path) -> tuple[subprocess.Popen[bytes], str]:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "PHASEPLAN_DB_PATH": str(db), "PHASEPLAN_JOB_WORKERS": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "service.app:app", "--host",
                             "127.0.0.1", "--port", str(port), "--log-level", "warning"],
                            cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        try:
            if httpx.get(url + "/ready", timeout=1).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    proc.kill()
    raise RuntimeError("server did not start")


async def _load(url: str) -> tuple[list[float], float, int]:
    body = _request()
    lat: list[float] = []
    errors = 0
    sem = asyncio.Semaphore(CONCURRENCY)
    stop = time.monotonic() + TIME_CAP

    async with httpx.AsyncClient(base_url=url, timeout=30) as client:
        async def one() -> None:
            nonlocal errors
            if time.monotonic() > stop:
                return
            async with sem:
                t0 = time.perf_counter()
                r = await client.post("/plans", json=body)
                if r.status_code == 201:
                    lat.append(time.perf_counter() - t0)
                else:
                    errors += 1

        t0 = time.perf_counter()
        await asyncio.gather(*(one() for _ in range(REQUESTS)))
        wall = time.perf_counter() - t0
    return lat, wall, errors


def _health(url: str, n: int) -> list[float]:
    out = []
    with httpx.Client(base_url=url, timeout=10) as c:
        for _ in range(n):
            t0 = time.perf_counter()
            c.get("/health")
            out.append(time.perf_counter() - t0)
            time.sleep(0.02)
    return out


def _ms(x: float) -> str:
    return f"{x * 1e3:.2f}"


def main() -> str:
    from service.worker import run_request

    body = _request()
    run_request(body)  # warm
    direct = []
    for _ in range(20):
        t0 = time.perf_counter()
        run_request(body)
        direct.append(time.perf_counter() - t0)
    with tempfile.TemporaryDirectory() as tmp:
        proc, url = _start(Path(tmp) / "bench.sqlite3")
        try:
            httpx.post(url + "/plans", json=body, timeout=30)  # warm the server
            lat, wall, errors = asyncio.run(_load(url))
            idle = _health(url, HEALTH_PROBES)
            jobs = [httpx.post(url + "/plans", json=_slow(), timeout=30) for _ in range(2)]
            busy = _health(url, HEALTH_PROBES)
            for j in jobs:
                if j.status_code == 202:
                    httpx.delete(url + f"/jobs/{j.json()['id']}", timeout=10)
        finally:
            proc.send_signal(signal.SIGTERM)
            proc.wait(20)
    p50, p99 = np.percentile(lat, 50), np.percentile(lat, 99)
    d50 = statistics.median(direct)
    h_idle, h_busy = statistics.median(idle), statistics.median(busy)
    rows = [
        "| measure | value | anchor | ratio |", "|---|---|---|---|",
        f"| POST /plans p50 latency (ms), {CONCURRENCY} concurrent | {_ms(p50)} | "
        f"in-process solve {_ms(d50)} | {p50 / d50:.1f}x |",
        f"| POST /plans p99 latency (ms) | {_ms(p99)} | | |",
        f"| throughput (plans/s) | {len(lat) / wall:.1f} | in-process {1 / d50:.1f} | "
        f"{len(lat) / wall * d50:.2f}x |",
        f"| non-201 answers (503 busy) | {errors} of {len(lat) + errors} | | |",
        f"| GET /health p50 (ms) while 2 IPOPT jobs run | {_ms(h_busy)} | idle {_ms(h_idle)} | "
        f"{h_busy / h_idle:.1f}x |",
        f"| GET /health max (ms) while IPOPT runs | {_ms(max(busy))} | idle max "
        f"{_ms(max(idle))} | |",
    ]
    return ("## service\n\nSwitching plans, PUMA 560 (6-DOF), 5 waypoints, rest to rest, "
            f"{len(lat)} requests over loopback (httpx asyncio, {CONCURRENCY} in flight), "
            "uvicorn 1 process, 1 job worker. Medians of the same run.\n\n" + "\n".join(rows))


if __name__ == "__main__":
    print(main())
