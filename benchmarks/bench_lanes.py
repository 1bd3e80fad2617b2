"""The service lanes' cost model against the measured solve (issue 17 finding 10, kept
true after issue 15's linear search).

A switching-only request holds a slot of its lane (``service/lanes.py``) while
``service.worker.run_request`` plans, verifies and compares it. This measures that
call on seeded Puma 560 walks (free via velocities; some with free via positions or
torque limits) and sets it beside ``lanes.estimate``: the estimate only sorts
requests into two lanes, so what matters is that it grows like the measured time and
puts the threshold (``Settings.sync_large_cost``) near the intended size.

Run: ``python -m benchmarks.run lanes``.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

from benchmarks.bench_scale import walk
from dynamics import robots
from service import convert, lanes
from service.schemas import PlanRequest
from service.settings import Settings
from service.worker import run_request

#: (waypoints, free positions, torque limits) measured.
SHAPES = ((2, False, False), (5, False, False), (20, False, False), (50, False, False),
          (100, False, False), (200, False, False), (1000, False, False),
          (20, True, False), (100, True, False), (5, False, True), (20, False, True))


def _body(n: int, free_q: bool, torque: bool) -> PlanRequest:
    arm = robots.get("puma560")
    wps = walk(arm, n, seed=7)
    if free_q:
        for w in wps[1:-1:2]:
            w["q"] = [None if j % 2 else x for j, x in enumerate(w["q"])]
    body: dict[str, Any] = {"robot": "puma560", "waypoints": wps, "methods": ["switching"]}
    if torque:
        body["options"] = {"torque_limits": True}
    return PlanRequest.model_validate(body)


def _solve_ms(body: PlanRequest, repeat: int) -> float:
    """Median wall time (ms) of the in-request solve of ``body`` (build + run)."""
    arm = robots.get("puma560")
    runs = []
    for _ in range(repeat + 1):
        t0 = time.perf_counter()
        prob = convert.problem(arm, body)
        out = run_request(body, None, problem=prob, arm=arm, request_id="bench")
        runs.append((time.perf_counter() - t0) * 1e3)
        if out["status"] != "ok":
            raise RuntimeError(f"{out['error']}")
    return statistics.median(runs[1:])


def main() -> str:
    arm = robots.get("puma560")
    threshold = Settings(start_workers=False).sync_large_cost
    rows = ["| waypoints | free positions | torque limits | measured ms | estimate ms | "
            "estimate / measured | lane |", "|---|---|---|---|---|---|---|"]
    for n, free_q, torque in SHAPES:
        body = _body(n, free_q, torque)
        measured = _solve_ms(body, 5 if n <= 200 else 1)
        est = lanes.estimate(convert.problem(arm, body)[0]) * 1e3
        lane = "large" if est > threshold * 1e3 else "small"
        rows.append(f"| {n} | {'yes' if free_q else 'no'} | {'yes' if torque else 'no'} | "
                    f"{measured:.1f} | {est:.1f} | {est / measured:.2f} | {lane} |")
    return "\n".join([
        "## Service lanes: the cost estimate against the measured in-request solve", "",
        "Puma 560 seeded walks (free via velocities; free positions: every other joint of "
        "every other via). Measured: `service.worker.run_request` (build, plan, verify, "
        f"compare), median. Lane threshold `sync_large_cost` {threshold * 1e3:.0f} ms.", "",
        *rows])
