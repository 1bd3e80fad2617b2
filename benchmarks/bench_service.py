"""Service load test on loopback: switching plans (PUMA 560, 6-DOF, 5
waypoints) through HTTP at 1 and several plans in flight, and /health latency
while IPOPT jobs run. The load generator is ``benchmarks.http_client`` (raw
HTTP/1.1 keep-alive on asyncio streams, uvloop): it shares the 2 cores with the
server, and httpx's client costs ~1.3 ms CPU per request here, this one ~0.1 ms;
its CPU per request is reported next to the server's.

Bounded in count and time: ``ROUNDS`` rounds of ``PER_ROUND`` requests per
level, each round capped at ``ROUND_CAP`` s. The server is a uvicorn
subprocess on a free 127.0.0.1 port with its own temporary database, once per
entry of ``SERVERS`` (uvicorn processes). The machine is shared, so every
figure is the median over rounds, and the load average is printed.

Anchor measured in the same run: the same request solved in-process
(``service.worker.run_request``, what the route calls), and /health on the
idle server.
"""

from __future__ import annotations

import asyncio
import json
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

from benchmarks.http_client import Connection

ROOT = Path(__file__).resolve().parents[1]
LEVELS = (1, 4, 8)  # plans in flight
ROUNDS = 5
PER_ROUND = 200  # plan requests per round (>= ~1 s of server CPU: /proc ticks are 10 ms)
ROUND_CAP = 20.0  # s per round, whatever the count
SERVERS = (1, 2)  # uvicorn --workers
HEALTH_PROBES = 40
PROBED_ROUNDS = 2  # extra rounds at the top level with /health probed alongside
DIRECT = 30  # in-process solves for the anchor
JOB_WORKERS = 2  # job worker processes: both IPOPT jobs of the /health probe run at once


def _request() -> dict[str, Any]:
    qs = [[0.0] * 6, [0.5, 0.2, -0.3, 0.0, 0.1, 0.0], [0.8, 0.4, -0.6, 0.3, 0.2, -0.2],
          [0.4, 0.6, -0.9, 0.1, -0.3, 0.5], [0.0, 0.3, -0.2, -0.2, 0.0, 0.1]]
    return {"robot": "puma560", "waypoints": [{"q": q} for q in qs], "methods": ["switching"]}


def _slow() -> dict[str, Any]:
    return {**_request(), "robot": "ur5", "methods": ["optimal"],
            "options": {"torque_limits": True, "allowed_planning_time": 20.0}}


def _start(db: Path, workers: int) -> tuple[subprocess.Popen[bytes], str]:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "PHASEPLAN_DB_PATH": str(db), "PHASEPLAN_JOB_WORKERS": str(JOB_WORKERS)}
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "service.app:app", "--host",
                             "127.0.0.1", "--port", str(port), "--log-level", "warning",
                             "--workers", str(workers)],
                            cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    ready = 0
    while time.monotonic() < deadline and ready < 3 * workers:
        try:  # every worker process must answer: ask a few times in a row
            r = httpx.get(url + "/ready", timeout=2)  # plans served, job workers started
            ok = r.status_code == 200 and r.json().get("job_workers") != "starting"
            ready = ready + 1 if ok else 0
        except httpx.HTTPError:
            ready = 0
        time.sleep(0.1)
    if ready < 3 * workers:
        _stop(proc)
        raise RuntimeError("server did not start")
    return proc, url


def _stat(proc: Path) -> list[str] | None:
    """The fields of /proc/<pid>/stat after the command name (state, ppid, ...), or
    None when the process is gone."""
    try:
        return (proc / "stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None


def _tree_cpu(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` and all its descendants (Linux
    /proc): the server's own cost per request, whatever else loads the machine."""
    stats: dict[int, tuple[int, float]] = {}
    tick = os.sysconf("SC_CLK_TCK")
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        fields = _stat(entry)
        if fields is None:
            continue
        stats[int(entry.name)] = (int(fields[1]), (int(fields[11]) + int(fields[12])) / tick)
    tree, total, grew = {pid}, 0.0, True
    while grew:
        more = {p for p, (ppid, _) in stats.items() if ppid in tree} - tree
        tree |= more
        grew = bool(more)
    for p in tree:
        total += stats.get(p, (0, 0.0))[1]
    return total


def _stop(proc: subprocess.Popen[bytes]) -> None:
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(10)


def _socket_owners(pid: int) -> dict[int, int]:
    """Socket inode -> the child process of ``pid`` holding it (Linux /proc)."""
    owners: dict[int, int] = {}
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or _parent(proc) != pid:
            continue
        try:
            for fd in (proc / "fd").iterdir():
                link = os.readlink(fd)
                if link.startswith("socket:["):
                    owners[int(link[8:-1])] = int(proc.name)
        except OSError:
            continue
    return owners


async def _spread(url: str, pid: int, workers: int, count: int,
                  most: int = 64) -> list[Connection]:
    """``count`` keep-alive connections spread over the uvicorn processes, ordered so
    that every prefix is round-robin over them. The processes share one listening
    socket, and a process accepts every connection it sees while it is free, so a
    handful of connections opened at once all land on one process (measured: all 8 on
    one of 2, one core busy); many independent clients spread evenly. Connections are
    opened one at a time, each while the connections kept so far carry a request (so
    their processes are busy), until every process owns its share (at most ``most``
    tries); the owner is found through /proc: the server-side
    socket whose remote port is the client's local port."""
    share = -(-count // workers)
    groups: dict[int, list[Connection]] = {}
    spare: list[Connection] = []
    body = json.dumps(_request()).encode()
    for _ in range(most):
        if sum(len(g) for g in groups.values()) >= count:
            break
        conn = Connection(url)
        busy = [c for g in groups.values() for c in g]  # keep the owning processes busy
        await asyncio.gather(conn.request("POST", "/plans", body),
                             *(c.request("POST", "/plans", body) for c in busy))
        owner = _owner(conn, pid)
        keep = owner != -1 and len(groups.get(owner, [])) < share
        (groups.setdefault(owner, []) if keep else spare).append(conn)
    for conn in spare:
        await conn.close()
    queues = sorted(groups.values(), key=len, reverse=True)
    out: list[Connection] = []
    while any(queues):
        out += [q.pop(0) for q in queues if q]
    return (out + spare)[:count] if len(out) < count else out[:count]


def _parent(proc: Path) -> int:
    fields = _stat(proc)
    return int(fields[1]) if fields else -1


def _owner(conn: Connection, pid: int) -> int:
    """The uvicorn process (a child of ``pid``) holding ``conn``'s server side, or -1."""
    port = conn.writer.get_extra_info("sockname")[1] if conn.writer else -1
    inode = -1
    for line in Path("/proc/net/tcp").read_text().splitlines()[1:]:
        f = line.split()
        if int(f[2].split(":")[1], 16) == port:
            inode = int(f[9])
    return _socket_owners(pid).get(inode, -1)


async def _round(conns: list[Connection], inflight: int) -> tuple[list[float], float, int]:
    """PER_ROUND plan requests, ``inflight`` at a time, each on its own keep-alive
    connection (``conns[:inflight]``): (latencies s, wall s, non-201)."""
    body = json.dumps(_request()).encode()
    lat: list[float] = []
    errors = 0
    stop = time.monotonic() + ROUND_CAP
    todo = iter(range(PER_ROUND))

    async def worker(conn: Connection) -> None:
        nonlocal errors
        for _ in todo:
            if time.monotonic() > stop:
                return
            t0 = time.perf_counter()
            status, _ = await conn.request("POST", "/plans", body)
            if status == 201:
                lat.append(time.perf_counter() - t0)
            else:
                errors += 1

    t0 = time.perf_counter()
    await asyncio.gather(*(worker(c) for c in conns[:inflight]))
    return lat, time.perf_counter() - t0, errors


async def _probe(url: str, until: asyncio.Event, out: list[float]) -> None:
    """GET /health every 20 ms on its own connection until ``until`` is set."""
    conn = Connection(url)
    while not until.is_set():
        t0 = time.perf_counter()
        await conn.request("GET", "/health")
        out.append(time.perf_counter() - t0)
        await asyncio.sleep(0.02)
    await conn.close()


async def _load(url: str, pid: int,
                workers: int) -> tuple[dict[int, dict[str, float]], list[float]]:
    """Per in-flight level: medians over rounds of p50, p99 (s), plans/s, server and
    client CPU s per plan; and /health latencies (s) probed during the busiest level."""
    out: dict[int, dict[str, float]] = {}
    health: list[float] = []
    conns = await _spread(url, pid, workers, max(LEVELS))
    await _round(conns, max(LEVELS))  # warm every connection and worker
    for level in LEVELS:
        p50, p99, rate, cpu, own, errs = [], [], [], [], [], 0
        for _ in range(ROUNDS):
            c0, o0 = _tree_cpu(pid), time.process_time()
            lat, wall, errors = await _round(conns, level)
            errs += errors
            if lat:
                cpu.append((_tree_cpu(pid) - c0) / (len(lat) + errors))
                own.append((time.process_time() - o0) / (len(lat) + errors))
                p50.append(float(np.percentile(lat, 50)))
                p99.append(float(np.percentile(lat, 99)))
                rate.append(len(lat) / wall)
        out[level] = {"p50": statistics.median(p50), "p99": statistics.median(p99),
                      "rate": statistics.median(rate), "cpu": statistics.median(cpu),
                      "client": statistics.median(own), "errors": errs}
    done = asyncio.Event()  # extra rounds, not in the figures above: /health probed
    probe = asyncio.create_task(_probe(url, done, health))
    for _ in range(PROBED_ROUNDS):
        await _round(conns, max(LEVELS))
    done.set()
    await probe
    for c in conns:
        await c.close()
    return out, health


def _run(coro: Any) -> Any:
    """``asyncio.run`` on uvloop when installed (the client's CPU is on these cores too)."""
    try:
        import uvloop
    except ImportError:
        return asyncio.run(coro)
    return uvloop.run(coro)


def _health(url: str, n: int) -> list[float]:
    out = []
    with httpx.Client(base_url=url, timeout=10) as c:
        for _ in range(n):
            t0 = time.perf_counter()
            c.get("/health")
            out.append(time.perf_counter() - t0)
            time.sleep(0.02)
    return out


def _health_under_jobs(url: str) -> tuple[list[float], list[float], int]:
    """/health idle, then while two IPOPT jobs run (they are cancelled after).

    Each IPOPT job keeps one core busy in its worker process; the probe shows the
    event loop still answers (the service process does not wait on the jobs)."""
    idle = _health(url, HEALTH_PROBES)
    jobs = [httpx.post(url + "/plans", json=_slow(), timeout=30) for _ in range(2)]
    time.sleep(0.5)  # let a worker pick one up
    running = sum(httpx.get(url + f"/jobs/{j.json()['id']}", timeout=10).json()["status"]
                  == "running" for j in jobs if j.status_code == 202)
    busy = _health(url, HEALTH_PROBES)
    for j in jobs:
        if j.status_code == 202:
            httpx.delete(url + f"/jobs/{j.json()['id']}", timeout=10)
    return idle, busy, running


def _direct() -> tuple[float, float]:
    """In-process ``run_request``: median wall and CPU s."""
    from service.worker import run_request

    body = _request()
    run_request(body)  # warm
    wall, cpu = [], []
    for _ in range(DIRECT):
        t0, c0 = time.perf_counter(), time.process_time()
        run_request(body)
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - t0)
    return statistics.median(wall), statistics.median(cpu)


def _ms(x: float) -> str:
    return f"{x * 1e3:.1f}"


def _server_rows(workers: int, d50: float) -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        proc, url = _start(Path(tmp) / "bench.sqlite3", workers)
        try:
            load, loaded = _run(_load(url, proc.pid, workers))
            idle, busy, running = _health_under_jobs(url) if workers == 1 else ([], [], 0)
        finally:
            _stop(proc)
    rows = []
    for level, m in load.items():
        rows.append(f"| {workers} | {level} | {_ms(m['p50'])} | {_ms(m['p99'])} | "
                    f"{m['rate']:.0f} | {m['p50'] / d50:.2f}x | {_ms(m['cpu'])} | "
                    f"{_ms(m['client'])} | {m['errors']:.0f} |")
    if loaded:
        rows.append(f"| {workers} | GET /health while {max(LEVELS)} plans in flight | "
                    f"{_ms(statistics.median(loaded))} | {_ms(float(np.percentile(loaded, 99)))}"
                    f" (max {_ms(max(loaded))}) | | | | | |")
    if idle:
        rows.append(f"| {workers} | GET /health idle | {_ms(statistics.median(idle))} | "
                    f"{_ms(float(np.percentile(idle, 99)))} (max {_ms(max(idle))}) | | | | | |")
        rows.append(f"| {workers} | GET /health, {running} IPOPT job(s) running | "
                    f"{_ms(statistics.median(busy))} | {_ms(float(np.percentile(busy, 99)))} "
                    f"(max {_ms(max(busy))}) | | "
                    f"{statistics.median(busy) / statistics.median(idle):.1f}x idle | | | |")
    return rows


def main() -> str:
    load0 = os.getloadavg()[0]
    d50, c50 = _direct()
    rows = ["| uvicorn processes | plans in flight | p50 ms | p99 ms | plans/s | "
            "p50 / in-process | server CPU ms per plan | client CPU ms per plan | non-201 |",
            "|---|---|---|---|---|---|---|---|---|"]
    for workers in SERVERS:
        rows += _server_rows(workers, d50)
    load1 = os.getloadavg()[0]
    return ("## service\n\nPOST /plans, switching only, PUMA 560 (6-DOF), 5 joint waypoints, "
            "rest to rest, over loopback (`benchmarks.http_client`: keep-alive, one "
            f"connection per request in flight). Per level {ROUNDS} rounds of "
            f"{PER_ROUND} requests; medians over rounds. Anchor: the same request solved "
            f"in-process (`service.worker.run_request`), median of {DIRECT}: "
            f"**{_ms(d50)} ms** wall, {_ms(c50)} ms CPU ({1 / d50:.0f} plans/s on one core). "
            "Server CPU per plan is the uvicorn process tree's user + system time over a "
            "round / requests (robust to other load; the client's CPU is not in it: it is "
            "the next column, this benchmark process's CPU per request, on the same 2 cores). "
            f"{JOB_WORKERS} job worker processes. Load average (1 min) {load0:.1f} before, "
            f"{load1:.1f} after, on {os.cpu_count()} cores.\n\n" + "\n".join(rows))


# ---- issue 17's target: concurrency 16 against the default `make serve` ------------------

TARGET_CONCURRENCY = 16
TARGET_ROUNDS = 3
TARGET_PER_ROUND = 400


def _serve(db: Path) -> tuple[subprocess.Popen[bytes], str]:
    """``phaseplan serve`` as ``make serve`` runs it (one uvicorn process per core, the
    job workers prebuilding ``puma560:5``), on a free port; returns once /ready says the
    plans are served and the job workers are done starting (no prebuild left running)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "PHASEPLAN_DB_PATH": str(db), "PHASEPLAN_PREBUILD": "puma560:5"}
    proc = subprocess.Popen([str(Path(sys.executable).parent / "phaseplan"), "serve",
                             "--port", str(port)], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    url, seen, deadline = f"http://127.0.0.1:{port}", 0, time.monotonic() + 300
    while time.monotonic() < deadline and seen < 10:  # every process, several times
        try:
            r = httpx.get(url + "/ready", timeout=2)
            ok = r.status_code == 200 and r.json().get("job_workers") != "starting"
            seen = seen + 1 if ok else 0
        except httpx.HTTPError:
            seen = 0
        time.sleep(0.2)
    if seen < 10:
        _stop(proc)
        raise RuntimeError("server did not get ready")
    return proc, url


async def _target_load(url: str, pid: int) -> list[dict[str, float]]:
    workers = len([p for p in Path("/proc").iterdir()
                   if p.name.isdigit() and _parent(p) == pid and _stat(p)]) or 1
    conns = await _spread(url, pid, max(1, min(workers, 2)), TARGET_CONCURRENCY)
    await _round(conns, TARGET_CONCURRENCY)  # warm-up
    out = []
    for _ in range(TARGET_ROUNDS):
        c0, o0 = _tree_cpu(pid), time.process_time()
        lat, wall, errors = await _round(conns, TARGET_CONCURRENCY)
        n = len(lat) + errors
        out.append({"rate": len(lat) / wall, "p50": float(np.percentile(lat, 50)),
                    "p99": float(np.percentile(lat, 99)), "errors": float(errors),
                    "cpu": (_tree_cpu(pid) - c0) / n, "client": (time.process_time() - o0) / n})
    for c in conns:
        await c.close()
    return out


def target() -> str:
    """Issue 17's load figure: 5-waypoint switching plans at concurrency 16 against the
    default ``make serve`` on this machine, the client in this (separate) process, with
    Ruckig's calculate() measured in the same run (rates also scaled to the issue's
    1.2 µs machine: divided by REFERENCE_US / measured)."""
    global PER_ROUND
    from benchmarks import ruckig_anchor

    load0, r0 = os.getloadavg()[0], ruckig_anchor.calculate_us()
    d50, c50 = _direct()
    PER_ROUND, per_round = TARGET_PER_ROUND, PER_ROUND
    try:
        with tempfile.TemporaryDirectory() as tmp:
            proc, url = _serve(Path(tmp) / "bench.sqlite3")
            try:
                rounds = _run(_target_load(url, proc.pid))
            finally:
                _stop(proc)
    finally:
        PER_ROUND = per_round
    r1, load1 = ruckig_anchor.calculate_us(), os.getloadavg()[0]
    ruckig = statistics.median([x for x in (r0, r1) if x is not None] or [0.0]) or None
    factor = ruckig_anchor.scale(ruckig)
    med = {k: statistics.median(r[k] for r in rounds) for k in rounds[0]}
    rows = ["| round | plans/s | plans/s scaled | p50 ms | p99 ms | p99 ms scaled | "
            "server CPU ms/plan | client CPU ms/plan | non-201 |",
            "|---|---|---|---|---|---|---|---|---|"]
    for i, r in enumerate([*rounds, med]):
        rows.append(f"| {'median' if i == len(rounds) else i + 1} | {r['rate']:.0f} | "
                    f"{r['rate'] / factor:.0f} | {_ms(r['p50'])} | {_ms(r['p99'])} | "
                    f"{_ms(r['p99'] * factor)} | {_ms(r['cpu'])} | {_ms(r['client'])} | "
                    f"{r['errors']:.0f} |")
    met = med["rate"] >= 200 and med["p99"] <= 0.1
    return ("## service target (issue 17)\n\n`python -m benchmarks.bench_service --target`: "
            "POST /plans, switching only, PUMA 560, 5 joint waypoints, "
            f"{TARGET_CONCURRENCY} requests in flight (keep-alive connections, "
            "`benchmarks.http_client`, in this benchmark process) against `phaseplan serve` "
            f"as `make serve` starts it ({os.cpu_count()} cores: one uvicorn process per core, "
            f"PHASEPLAN_PREBUILD=puma560:5), {TARGET_ROUNDS} rounds of {TARGET_PER_ROUND}. "
            f"{ruckig_anchor.line(ruckig)} Scaled rates are divided by that factor, scaled "
            f"times multiplied. Load average (1 min) {load0:.1f} before, {load1:.1f} after "
            f"(the machine is shared). The same request in-process "
            f"(`service.worker.run_request`): {_ms(d50)} ms wall, {_ms(c50)} ms CPU. "
            f"Target ≥ 200 plans/s with p99 ≤ 100 ms: "
            f"**{'met' if met else 'not met'}** here (unscaled).\n\n" + "\n".join(rows))


if __name__ == "__main__":
    print(target() if "--target" in sys.argv[1:] else main())
