"""Switching planner speed and quality against toppra and IPOPT, one run.

Cases (puma560, its limits, seeded):
- 2-point: random start and goal states with nonzero velocities;
- 5-waypoint: rest at both ends, three via points with free velocities.

toppra: ``planners.topp.plan`` (100 gridpoints per waypoint interval, seidel,
the piecewise-linear path, which must stop at each corner); IPOPT:
``planners.optimal.plan`` warm-started from the switching plan and cold.
Every plan goes through ``planners.verify``; the table gives medians.

    python -m benchmarks.bench_planner
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from dynamics import robots
from planners import problem as pb
from planners import switching
from planners.plan import Plan
from planners.verify import verify

ARM = "puma560"
CASES = 8


def _timed(fn: Callable[[], Plan], repeat: int) -> tuple[Plan, float]:
    best = []
    plan = fn()
    for _ in range(repeat):
        t = time.perf_counter()
        plan = fn()
        best.append(time.perf_counter() - t)
    return plan, float(np.median(best))


def _two_point(rng: np.random.Generator) -> pb.Problem:
    arm = robots.get(ARM)
    lim = pb.Limits.from_arm(arm)
    wps = []
    for i in range(2):
        q = rng.uniform(lim.min_position, lim.max_position)
        lo, hi = pb.velocity_window(q, lim, backward=i > 0)
        wps.append({"q": q.tolist(), "qd": rng.uniform(0.5 * lo, 0.5 * hi).tolist()})
    return pb.build(arm, wps)


def _five_point(rng: np.random.Generator) -> pb.Problem:
    arm = robots.get(ARM)
    lim = pb.Limits.from_arm(arm)
    return pb.build(arm, [{"q": rng.uniform(lim.min_position, lim.max_position).tolist()}
                          for _ in range(5)])


def _row(name: str, results: list[dict[str, Any]], anchor: float | None) -> str:
    t = float(np.median([r["time"] for r in results]))
    dur = float(np.median([r["duration"] for r in results]))
    viol = max(r["violation"] for r in results)
    ok = sum(r["ok"] for r in results)
    ratio = f"{t / anchor:.2f}" if anchor else "1"
    rel = np.median([r["rel"] for r in results])
    return (f"| {name} | {t * 1e3:.3f} | {ratio} | {dur:.4f} | {rel:+.4%} | {viol:.2e} | "
            f"{ok}/{len(results)} |")


def _measure(problems: list[pb.Problem], methods: dict[str, Callable[..., Plan]],
             repeat: int) -> dict[str, list[dict[str, Any]]]:
    out: dict[str, list[dict[str, Any]]] = {k: [] for k in methods}
    for prob in problems:
        ref = switching.plan(prob)
        for name, fn in methods.items():
            plan, t = _timed(partial(fn, prob, ref), repeat)
            rep = verify(plan, prob)
            out[name].append({"time": t, "duration": plan.duration if plan.ok else np.nan,
                              "rel": plan.duration / ref.duration - 1 if plan.ok else np.nan,
                              "violation": rep.max_violation, "ok": rep.ok})
    return out


def main() -> str:
    rng = np.random.default_rng(2026)
    methods: dict[str, Callable[..., Plan]] = {"switching": lambda p, ref: switching.plan(p)}
    try:
        from planners import topp

        topp.plan(_five_point(rng))  # import toppra (1.2 s) outside the timing
        methods["toppra (100 grid, polyline)"] = lambda p, ref: topp.plan(p, reference=ref,
                                                                       gridpoints=100)
    except ImportError:
        pass
    slow: dict[str, Callable[..., Plan]] = {}
    try:
        from planners import optimal

        slow["IPOPT (warm from switching)"] = lambda p, ref: optimal.plan(p, warm_start=ref)
        slow["IPOPT (cold)"] = lambda p, ref: optimal.plan(p)
    except ImportError:
        pass
    lines = ["| method | median time (ms) | time / switching | median duration (s) | "
             "duration vs switching (median) | worst violation | verified |",
             "|---|---|---|---|---|---|---|"]
    tables = []
    for title, make, repeat in (("6-DOF 2-point, nonzero boundary velocities", _two_point, 50),
                                ("6-DOF 5 waypoints, free via velocities", _five_point, 10)):
        problems = [make(rng) for _ in range(CASES)]
        res = _measure(problems, {"switching": methods["switching"]}, repeat)
        if title.startswith("6-DOF 5"):
            res.update(_measure(problems, {k: v for k, v in methods.items()
                                           if k != "switching"}, repeat))
            res.update(_measure(problems, slow, 1))
        anchor = float(np.median([r["time"] for r in res["switching"]]))
        rows = [_row(k, v, anchor if k != "switching" else None) for k, v in res.items()]
        dev = [switching.plan(p).info["path_deviation"] for p in problems]
        note = (f"switching path deviation from the polyline: median "
                f"{np.median([d['max'] for d in dev]):.3f} rad (relative "
                f"{np.median([d['relative'] for d in dev]):.1%} of the segment length)")
        tables.append(f"**{title}** ({CASES} seeded problems, puma560 limits)\n\n"
                      + "\n".join(lines + rows) + f"\n\n{note}")
    return ("## Planner: switching vs toppra and IPOPT\n\n" + "\n\n".join(tables) + "\n")


if __name__ == "__main__":
    print(main())
