"""Switching planner speed and quality against toppra and IPOPT, one run.

Cases (puma560, its limits, seeded):
- 2-point: random start and goal states with nonzero velocities;
- 5-waypoint: rest at both ends, three via points with free velocities.

toppra: ``planners.topp.plan`` (100 gridpoints per waypoint interval, seidel,
the piecewise-linear path, which must stop at each corner); IPOPT:
``planners.optimal.plan`` warm-started from the switching plan and cold;
both on both cases, in the same run as the switching planner (the anchor).
Every plan goes through ``planners.checks.verify``; the table gives medians. The
compiled kernels are loaded (or compiled) by ``jit.warm_up()`` first, which
is timed and reported; for the 2-point case the switching time is split into
the free-via step (``freevia.choose``), the compiled call
(``segments.plan_arrays``) and the rest (Python: Segment objects, the Plan).

    python -m benchmarks.bench_planner
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from dynamics import robots
from planners import jit, request, switching
from planners import problem as pb
from planners.checks.verify import verify
from planners.motion import Plan
from planners.switching import freevia, segments

ARM = "puma560"
CASES = 8
#: Timed repeats per plan: switching (2-point, 5-waypoint), toppra, IPOPT.
REPEATS = {"switching": (300, 20), "toppra": (10, 10), "IPOPT": (1, 1)}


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
    return request.build(arm, wps)


def _rest_to_rest(rng: np.random.Generator) -> pb.Problem:
    arm = robots.get(ARM)
    lim = pb.Limits.from_arm(arm)
    return request.build(arm, [{"q": rng.uniform(lim.min_position, lim.max_position).tolist()}
                          for _ in range(2)])


def _five_point(rng: np.random.Generator) -> pb.Problem:
    arm = robots.get(ARM)
    lim = pb.Limits.from_arm(arm)
    return request.build(arm, [{"q": rng.uniform(lim.min_position, lim.max_position).tolist()}
                          for _ in range(5)])


def _row(name: str, results: list[dict[str, Any]], anchor: float | None) -> str:
    t = float(np.median([r["time"] for r in results]))
    planned = [r for r in results if r["status"] == "ok"]
    dur = f"{np.median([r['duration'] for r in planned]):.4f}" if planned else "—"
    rel = f"{np.median([r['rel'] for r in planned]):+.4%}" if planned else "—"
    viol = f"{max(r['violation'] for r in planned):.2e}" if planned else "—"
    ok = sum(r["ok"] for r in results)
    ratio = f"{t / anchor:.2f}" if anchor else "1"
    return (f"| {name} | {t * 1e3:.3f} | {ratio} | {dur} | {rel} | {viol} | "
            f"{ok}/{len(results)} |")


def _failures(res: dict[str, list[dict[str, Any]]]) -> str:
    """One sentence per method with plans that did not succeed: status, count, reason."""
    out = []
    for name, results in res.items():
        bad = [r for r in results if r["status"] != "ok"]
        if bad:
            out.append(f"{name}: {len(bad)}/{len(results)} {bad[0]['status']} "
                       f"({bad[0]['reason'].split(' [')[0].split(':')[0]})")
    return "; ".join(out)


def _measure(problems: list[pb.Problem], methods: dict[str, Callable[..., Plan]],
             repeat: int) -> dict[str, list[dict[str, Any]]]:
    out: dict[str, list[dict[str, Any]]] = {k: [] for k in methods}
    for prob in problems:
        ref = switching.plan(prob)
        for name, fn in methods.items():
            plan, t = _timed(partial(fn, prob, ref), repeat)
            rep = verify(plan, prob)
            out[name].append({"time": t, "status": plan.status, "reason": plan.reason,
                              "duration": plan.duration if plan.ok else np.nan,
                              "rel": plan.duration / ref.duration - 1 if plan.ok else np.nan,
                              "violation": rep.max_violation, "ok": rep.ok})
    return out


def _split(problems: list[pb.Problem], total_s: float) -> str:
    """Where a 2-point switching plan's time goes (medians over the problems, µs);
    the rest is the plan's median less the two parts."""
    parts: dict[str, list[float]] = {"freevia.choose": [], "segments.plan_arrays": []}
    for prob in problems:
        acc = freevia.kinematic_bounds(prob)
        q, v, _ = freevia.choose(prob, acc)
        lim = prob.limits
        parts["freevia.choose"].append(_timed_us(partial(freevia.choose, prob, acc)))
        parts["segments.plan_arrays"].append(_timed_us(partial(
            segments.plan_arrays, q, v, lim.min_position, lim.max_position, lim.min_velocity,
            lim.max_velocity, acc[0], acc[1],
            switching.DEVIATION_SAMPLES)))
    med = {k: float(np.median(v)) for k, v in parts.items()}
    rest = total_s * 1e6 - sum(med.values())
    return (", ".join(f"{k} {v:.1f} µs" for k, v in med.items())
            + f", the rest {rest:.1f} µs (Python: the Plan and its info)")


def _timed_us(fn: Callable[[], object], repeat: int = 300) -> float:
    fn()
    runs = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        runs.append(time.perf_counter() - t)
    return float(np.median(runs)) * 1e6


def main() -> str:
    t0 = time.perf_counter()
    backend = jit.warm_up()
    warm = time.perf_counter() - t0
    rng = np.random.default_rng(2026)
    fast: dict[str, Callable[..., Plan]] = {}
    try:
        from planners import topp

        topp.plan(_five_point(rng))  # import toppra (1.2 s) outside the timing
        fast["toppra (100 grid, polyline)"] = lambda p, ref: topp.plan(p, reference=ref,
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
    cases = [("6-DOF 2-point, nonzero boundary velocities", _two_point, 0),
             ("6-DOF 5 waypoints, free via velocities", _five_point, 1),
             ("6-DOF 2-point, rest to rest (toppra's path is the motion's)", _rest_to_rest, 0)]
    sets = [[make(rng) for _ in range(CASES)] for _, make, _ in cases]
    for (title, _, case), problems in sorted(zip(cases, sets, strict=True),
                                             key=lambda c: c[0][2]):
        res = _measure(problems, {"switching": lambda p, ref: switching.plan(p)},
                       REPEATS["switching"][case])
        res.update(_measure(problems, fast, REPEATS["toppra"][case]))
        res.update(_measure(problems, slow, REPEATS["IPOPT"][case]))
        anchor = float(np.median([r["time"] for r in res["switching"]]))
        rows = [_row(k, v, anchor if k != "switching" else None) for k, v in res.items()]
        dev = [switching.plan(p).info["path_deviation"] for p in problems]
        note = (f"switching path deviation from the polyline: median "
                f"{np.median([d['max'] for d in dev]):.3f} rad (relative "
                f"{np.median([d['relative'] for d in dev]):.1%} of the segment length)")
        if case == 0:
            note += f". Switching time split: {_split(problems, anchor)}"
        if _failures(res):
            note += f". Not planned: {_failures(res)}"
        tables.append(f"**{title}** ({CASES} seeded problems, puma560 limits)\n\n"
                      + "\n".join(lines + rows) + f"\n\n{note}")
    head = (f"Compiled kernels: {backend}; `jit.warm_up()` took {warm:.2f} s in this "
            f"process (loaded from the cache, or compiled when the cache is cold).\n\n")
    return ("## Planner: switching vs toppra and IPOPT\n\n" + head + "\n\n".join(tables)
            + "\n")


if __name__ == "__main__":
    print(main())
