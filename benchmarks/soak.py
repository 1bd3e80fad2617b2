"""Soak test: seeded random problems through the switching planner and the
independent verifier (``make soak`` runs ``python -m benchmarks.soak``).

    python -m benchmarks.soak [--count 1000000] [--seed 0] [--workers 2] [--max-seconds S]

Each problem mixes: puma560 / stanford (a prismatic joint) arms, random
asymmetric limits and scalings, 2 to 7 waypoints, nonzero start/goal/via
velocities, free via velocities and free via positions, tiny moves,
near-duplicate waypoints, and hand-coordinate waypoints (dynamics.ik). A
failure prints its seed and the full input as JSON; the exit
status is 1 if any problem failed. ``random_request(rng)`` is shared with
the unit tests.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import deque
from concurrent.futures import ProcessPoolExecutor
from itertools import islice
from typing import Any

import numpy as np

from dynamics import kinematics, robots
from dynamics.model import Arm
from planners import problem as pb
from planners import request, switching
from planners.checks import verify
from planners.limits import resolve_limits

ARMS = ("puma560", "stanford")




def random_limits(arm: Arm, rng: np.random.Generator) -> dict[str, list[float]]:
    """Asymmetric limits around the arm's own, sometimes narrowed positions."""
    n = arm.dof
    vmax = arm.max_velocity * rng.uniform(0.3, 1.5, n)
    amax = arm.max_acceleration * rng.uniform(0.3, 1.5, n)
    lo, hi = arm.min_position, arm.max_position
    width = hi - lo
    shrink = rng.uniform(0.0, 0.3, (2, n)) * (rng.random(n) < 0.5)
    return {"max_velocity": vmax.tolist(),
            "min_velocity": (-vmax * rng.uniform(0.3, 1.5, n)).tolist(),
            "max_acceleration": amax.tolist(),
            "min_acceleration": (-amax * rng.uniform(0.3, 1.5, n)).tolist(),
            "min_position": (lo + shrink[0] * width).tolist(),
            "max_position": (hi - shrink[1] * width).tolist()}


def hardware_for(arm: Arm, limits: dict[str, list[float]]) -> Arm:
    """``arm`` with hard limits wide enough for ``limits`` (a request may only tighten
    a robot's position, velocity and effort limits): the soak exercises the planner
    on arbitrary asymmetric limits, so each request gets a robot whose hardware
    admits them."""
    vmax = np.maximum.reduce([arm.max_velocity, np.asarray(limits["max_velocity"]),
                              -np.asarray(limits["min_velocity"])])
    return arm.with_joint_limits(max_velocity=vmax)


def _velocity(x: np.ndarray, lim: pb.Limits, rng: np.random.Generator, start: bool) -> np.ndarray:
    vlo, vhi = pb.velocity_window(x, lim, forward=True, backward=not start)
    v = rng.uniform(vlo, vhi) * rng.choice([0.0, 0.3, 1.0], x.shape)
    return np.where(rng.random(x.shape) < 0.05, vhi, v)


def random_request(rng: np.random.Generator) -> dict[str, Any]:
    """A random (valid) plan request: {"robot", "waypoints", "limits", scalings}."""
    name = str(rng.choice(ARMS))
    limits = random_limits(robots.get(name), rng)
    arm = hardware_for(robots.get(name), limits)
    vs = float(rng.choice([1.0, rng.uniform(0.1, 1.0)]))
    acs = float(rng.choice([1.0, rng.uniform(0.1, 1.0)]))
    lim = resolve_limits(arm, request.limits_from_mapping(limits).given(), vs, acs)
    n, count = arm.dof, int(rng.choice([2, 2, 3, 5, 7]))
    lo, hi = lim.min_position, lim.max_position
    qs = [rng.uniform(lo, hi)]
    for _ in range(count - 1):
        kind = rng.random()
        if kind < 0.04:  # exact duplicate
            q = qs[-1].copy()
        elif kind < 0.1:  # near-duplicate
            q = qs[-1] + rng.normal(0.0, 1e-9, n)
        elif kind < 0.25:  # tiny move
            q = qs[-1] + rng.normal(0.0, 1e-3, n)
        else:
            q = rng.uniform(lo, hi)
        qs.append(np.clip(q, lo, hi))
    wps: list[dict[str, Any]] = []
    for i, q in enumerate(qs):
        via = 0 < i < count - 1
        wp: dict[str, Any] = {"q": q.tolist()}
        if i == 0 or (i == count - 1 and rng.random() < 0.3):
            wp["qd"] = _velocity(q, lim, rng, start=i == 0).tolist()
        elif via:
            free_q = rng.random(n) < 0.15
            wp["q"] = [None if f else float(x) for f, x in zip(free_q, q, strict=True)]
            if rng.random() < 0.4:
                v = _velocity(q, lim, rng, start=False)
                keep = (rng.random(n) < 0.5) & ~free_q
                wp["qd"] = [float(x) if k else None for k, x in zip(keep, v, strict=True)]
        wps.append(wp)
    if rng.random() < 0.1:  # a hand-coordinate waypoint (arm's position limits)
        limits.pop("min_position")
        limits.pop("max_position")
        i = int(rng.integers(1, count))
        if "qd" in wps[i]:
            wps[i].pop("qd")  # the hand waypoint's velocity: free (via) or rest (goal)
        hand = kinematics.hand_state(arm, np.clip(qs[i], arm.min_position, arm.max_position))
        wps[i] = {"hand": {"position": hand.position.tolist(), "angles": hand.angles.tolist()}}
    return {"robot": name, "waypoints": wps, "limits": limits, "velocity_scaling": vs,
            "acceleration_scaling": acs}


def run_request(req: dict[str, Any], tol: float = 1e-9) -> tuple[bool, str, pb.Problem | None]:
    """Build, plan, verify one request -> (ok, message, problem)."""
    arm = hardware_for(robots.get(req["robot"]), req["limits"])
    prob = request.build(arm, req["waypoints"], req["limits"],
                    velocity_scaling=req["velocity_scaling"],
                    acceleration_scaling=req["acceleration_scaling"])
    plan = switching.plan(prob)
    rep = verify.verify(plan, prob, tol)
    stop = plan.info.get("search", {}).get("stop_duration", np.inf)
    if plan.duration > stop * (1 + 1e-12) + 1e-12:
        return False, f"duration {plan.duration} worse than stopping {stop}", prob
    return rep.ok, "; ".join(rep.violations), prob


def _chunk(args: tuple[int, int, int]) -> list[tuple[int, str]]:
    seed, start, stop = args
    failures = []
    for k in range(start, stop):
        rng = np.random.default_rng([seed, k])
        req = random_request(rng)
        try:
            ok, msg, _ = run_request(req)
        except Exception as exc:  # report, do not stop the soak
            ok, msg = False, f"{type(exc).__name__}: {exc}"
        if not ok:
            failures.append((k, msg + "\n" + json.dumps(req)))
    return failures


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=1_000_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=2000)
    ap.add_argument("--max-seconds", type=float, default=float("inf"))
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    chunks = [(a.seed, s, min(s + a.chunk, a.count)) for s in range(0, a.count, a.chunk)]
    done, failed = 0, 0
    pending = iter(chunks)
    with ProcessPoolExecutor(a.workers) as pool:
        # A bounded window of chunks in flight, so --max-seconds stops within one chunk.
        window = deque((pool.submit(_chunk, c), c) for c in islice(pending, 2 * a.workers))
        while window:
            future, (_, s, e) = window.popleft()
            fails = future.result()
            done += e - s
            for k, msg in fails:
                failed += 1
                print(f"FAIL seed=[{a.seed}, {k}]: {msg}", flush=True)
            rate = done / (time.perf_counter() - t0)
            print(f"{done}/{a.count} problems, {failed} failures, {rate:.0f}/s", flush=True)
            if time.perf_counter() - t0 > a.max_seconds:
                print(f"stopped after {a.max_seconds} s (--max-seconds)")
                for f, _ in window:
                    f.cancel()
                break
            window.extend((pool.submit(_chunk, c), c) for c in islice(pending, 1))
    print(f"soak: {done} problems, {failed} failures, {time.perf_counter() - t0:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
