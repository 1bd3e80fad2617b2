"""Soak of the service (issue 17): ``phaseplan serve`` as ``make serve`` starts it,
under steady load for ``--minutes`` (default 30), its memory sampled every
``SAMPLE`` s: is it flat?

The load: ``--inflight`` (default ``INFLIGHT``) keep-alive connections
(``benchmarks.http_client``) sending seeded random PUMA 560 switching requests
(2-6 waypoints, some free via positions, so nothing repeats), and every
``TRAJECTORY_EVERY``-th answer's trajectory fetched (GET /plans/{id}/trajectory),
which reads the plan store back. Memory is the proportional set size summed over
the server's process tree (the uvicorn processes and the job workers). Not part
of ``make test``; run ``python -m benchmarks.soak_service [--minutes M]
[--inflight N]``. Units: MB (10^6 bytes), s.
"""

from __future__ import annotations

import asyncio
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.bench_service import _run, _serve, _stop
from benchmarks.http_client import Connection

INFLIGHT = 8
SAMPLE = 30.0
TRAJECTORY_EVERY = 20
#: Samples before this (s) are the warm-up: caches and the store filling.
WARM = 120.0


def _children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                ppid = int((p / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            if ppid == pid:
                out.append(int(p.name))
    return out


def tree_rss_mb(pid: int) -> float:
    """Memory (MB) of ``pid`` and all its descendants: the proportional set size
    (shared pages split between the processes sharing them; VmRSS would count
    the forked workers' shared libraries once per process)."""
    total, todo = 0.0, [pid]
    while todo:
        p = todo.pop()
        try:
            for line in Path(f"/proc/{p}/smaps_rollup").read_text().splitlines():
                if line.startswith("Pss:"):
                    total += int(line.split()[1]) * 1024 / 1e6
        except OSError:
            continue
        todo.extend(_children(p))
    return total


def request(rng: np.random.Generator) -> dict[str, Any]:
    """A random PUMA 560 switching request within the nominal joint ranges."""
    n = int(rng.integers(2, 7))
    wps: list[dict[str, Any]] = [{"q": rng.uniform(-0.8, 0.8, 6).round(4).tolist()}
                                 for _ in range(n)]
    for w in wps[1:-1]:
        if rng.random() < 0.3:
            w["q"][int(rng.integers(6))] = None
    return {"robot": "puma560", "waypoints": wps, "methods": ["switching"]}


async def _client(conn: Connection, seed: int, until: float, counts: dict[str, int]) -> None:
    rng = np.random.default_rng(seed)
    while time.monotonic() < until:
        status, body = await conn.request("POST", "/plans",
                                          json.dumps(request(rng)).encode())
        key = "plans" if status == 201 else "refused" if status == 422 else "errors"
        counts[key] += 1
        if status == 201 and counts["plans"] % TRAJECTORY_EVERY == 0:
            plan_id = json.loads(body)["id"]
            got, _ = await conn.request("GET", f"/plans/{plan_id}/trajectory?dt=0.01")
            counts["trajectories" if got == 200 else "errors"] += 1


async def _soak(url: str, pid: int, seconds: float,
                inflight: int) -> list[dict[str, float]]:
    counts = {"plans": 0, "refused": 0, "errors": 0, "trajectories": 0}
    start = time.monotonic()
    until = start + seconds
    conns = [Connection(url) for _ in range(inflight)]
    tasks = [asyncio.create_task(_client(c, k, until, counts)) for k, c in enumerate(conns)]
    samples = [{"t": 0.0, "rss": tree_rss_mb(pid), **counts}]
    while time.monotonic() < until:
        await asyncio.sleep(min(SAMPLE, max(0.0, until - time.monotonic())))
        samples.append({"t": time.monotonic() - start, "rss": tree_rss_mb(pid), **counts})
    await asyncio.gather(*tasks)
    for c in conns:
        await c.close()
    return samples


def report(samples: list[dict[str, float]], minutes: float, inflight: int) -> str:
    """The soak's table (every 5th sample) and its verdict on the memory after
    warm-up."""
    warm = [s for s in samples if s["t"] >= WARM] or samples
    first, last = warm[0], samples[-1]
    slope = np.polyfit([s["t"] for s in warm], [s["rss"] for s in warm], 1)[0] * 600.0 \
        if len(warm) > 1 else 0.0
    rows = ["| minute | server memory (PSS) MB | plans | 422 | other errors |",
            "|---|---|---|---|---|"]
    for s in samples[::5] + ([samples[-1]] if len(samples) % 5 != 1 else []):
        rows.append(f"| {s['t'] / 60:.1f} | {s['rss']:.0f} | {s['plans']:.0f} | "
                    f"{s['refused']:.0f} | {s['errors']:.0f} |")
    growth = last["rss"] - first["rss"]
    flat = abs(growth) <= 0.05 * first["rss"]
    return (f"## service soak (issue 17)\n\n`python -m benchmarks.soak_service --minutes "
            f"{minutes:g} --inflight {inflight}`: {inflight} connections of random PUMA 560 "
            f"switching requests (2-6 waypoints), every {TRAJECTORY_EVERY}th trajectory "
            "read back, against "
            f"`phaseplan serve` as `make serve` starts it; {last['plans']:.0f} plans, "
            f"{last['trajectories']:.0f} trajectories, {last['refused']:.0f} refused (422, "
            f"a random position outside a joint's range), {last['errors']:.0f} other errors. "
            f"Server memory (PSS of the process tree) after the {WARM / 60:.0f}-minute warm-up "
            f"{first['rss']:.0f} MB, at the end {last['rss']:.0f} MB ({growth:+.0f} MB; fit "
            f"{slope:+.1f} MB per 10 min): **{'flat' if flat else 'not flat'}** (within 5 %).\n\n"
            + "\n".join(rows))


def main(argv: list[str]) -> str:
    minutes = float(argv[argv.index("--minutes") + 1]) if "--minutes" in argv else 30.0
    inflight = int(argv[argv.index("--inflight") + 1]) if "--inflight" in argv else INFLIGHT
    with tempfile.TemporaryDirectory() as tmp:
        proc, url = _serve(Path(tmp) / "soak.sqlite3")
        try:
            samples = _run(_soak(url, proc.pid, minutes * 60.0, inflight))
        finally:
            _stop(proc)
    return report(samples, minutes, inflight)


if __name__ == "__main__":
    print(main(sys.argv[1:]))
