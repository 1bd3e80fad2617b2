"""The product's own plans for the servo: switching plans with Paul's D/E.

A plan here is what the service hands a servo for a switching-only request
with ``options.dynamics``: ``planners.problem.build(arm, waypoints, ...)``,
``planners.switching.plan(problem)``, then ``planners.pipeline.attach_dynamics``
(D, E at every segment start, and the peak |τ| at ``compare.TORQUE_FRACTIONS``
of every segment). The switching planner ignores torques, so :func:`within_effort`
lowers the velocity and acceleration scaling (MoveIt-style, the request's
``options.velocity_scaling``/``acceleration_scaling``) until the sampled peak
torques are within the arm's effort limits.

Waypoints are joint positions (n,) in rad or m. The start and the goal are at
rest; a via's velocity is free unless its index is in ``rest_at`` (then the
arm stops there: a pick point, or a move that keeps the hand still).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from dynamics.errors import PhaseplanError
from dynamics.model import Arm
from planners import pipeline, request, switching
from planners.motion import Plan

#: Scalings tried by :func:`within_effort`, largest first.
SCALINGS = (1.0, 0.8, 0.65, 0.5, 0.4, 0.3, 0.2)


def waypoints(points: Sequence[np.ndarray], rest_at: Sequence[int] = ()) -> list[dict[str, Any]]:
    """The request's ``waypoints`` for joint positions ``points`` (each (n,)):
    vias in ``rest_at`` get ``qd = 0``, the others a free velocity."""
    out: list[dict[str, Any]] = []
    for i, p in enumerate(points):
        wp: dict[str, Any] = {"q": np.asarray(p, float).tolist()}
        if i in rest_at:
            wp["qd"] = [0.0] * len(wp["q"])
        out.append(wp)
    return out


def plan(arm: Arm, points: Sequence[np.ndarray], *, scaling: float = 1.0,
         rest_at: Sequence[int] = (), dynamics: bool = True) -> Plan:
    """The switching plan through ``points`` with velocity and acceleration
    limits scaled by ``scaling``; with ``dynamics`` every segment carries D, E
    and ``info["torque"]`` the peak |τ| per joint (N·m or N) and its ratio to
    the effort limit. Raises PhaseplanError when the planner has no plan."""
    prob = request.build(arm, waypoints(points, rest_at), velocity_scaling=scaling,
                         acceleration_scaling=scaling)
    out = switching.plan(prob)
    if not out.ok:
        raise PhaseplanError(f"no switching plan: {out.reason}", pointer="/waypoints",
                             status=out.status)
    out = out.with_info(scaling=scaling)
    if dynamics:
        out, torque = pipeline.attach_dynamics(prob, out)
        out = out.with_info(torque={"peak": torque.peak.tolist(),
                                    "max_effort": torque.max_effort.tolist(),
                                    "ratio": torque.ratio.tolist()})
    return out


def within_effort(arm: Arm, points: Sequence[np.ndarray], *, rest_at: Sequence[int] = (),
                  fraction: float = 1.0, scalings: Sequence[float] = SCALINGS) -> Plan:
    """The plan (with D, E) at the largest of ``scalings`` whose sampled peak
    torques are at most ``fraction`` of the effort limits on every joint
    (``info["scaling"]``, ``info["torque"]["ratio"]``). Raises PhaseplanError
    when even the smallest scaling exceeds them."""
    ratio: list[float] = []
    for s in scalings:
        out = plan(arm, points, scaling=s, rest_at=rest_at)
        ratio = out.info["torque"]["ratio"]
        if max(ratio) <= fraction:
            return out
    raise PhaseplanError(f"{arm.name}: torques exceed {fraction} of the effort limits "
                         f"even at scaling {scalings[-1]}", pointer="/options",
                         ratio=ratio)


def random_points(arm: Arm, seed: int, n_points: int = 5, span: float = 0.4,
                  still_hand: Sequence[int] = ()) -> list[np.ndarray]:
    """``n_points`` seeded joint positions (each (n,)) around the middle of the
    joint ranges, steps up to ``span`` of the half range (at most ``span`` rad
    or m); the moves whose index is in ``still_hand`` (move i goes from point
    i to i+1) keep the last three joints still."""
    rng = np.random.default_rng(seed)
    lo, hi = arm.min_position, arm.max_position
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    q = mid + rng.uniform(-0.3, 0.3, arm.dof) * half
    points = [q]
    for i in range(n_points - 1):
        step = rng.uniform(-span, span, arm.dof) * np.minimum(half, 1.0)
        if i in still_hand:
            step[max(arm.dof - 3, 0):] = 0.0
        q = np.clip(q + step, lo + 0.05 * half, hi - 0.05 * half)
        points.append(q)
    return points


def random_plan(arm: Arm, seed: int, n_points: int = 5, *, rest_at: Sequence[int] = (),
                still_hand: Sequence[int] = ()) -> Plan:
    """A seeded rest-to-rest switching plan through ``n_points`` waypoints
    (:func:`random_points`), scaled to stay within the effort limits."""
    return within_effort(arm, random_points(arm, seed, n_points, still_hand=still_hand),
                         rest_at=rest_at)
