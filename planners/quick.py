"""The common request's problem, validated in one compiled pass.

``planners.plan`` without limit overrides or options that change the problem
(:func:`plain`: no scaling, torque limits or payload), with joint waypoints (``q``
fully given as lists of numbers or float arrays, ``qd`` given or omitted), spends
most of its time in ``request.build``'s general checks. :func:`problem` builds the
same :class:`~planners.problem.Problem` for such a request: the arm's limits in
force and their plausibility computed once per arm (``dynamics.cache``), then one
compiled test (:func:`admissible`) that every waypoint is inside its limits and that
``planners.feasibility`` has nothing to prove (every fully given segment has a
motion: ``box.segment_sets`` and ``synchronize.common_duration``, its own test).

Anything else returns None and ``request.build`` decides: a value outside (or within
the input tolerance of) a limit, a free via position, a number that is not a plain
float (or int, or float array), a waypoint whose braking or direction the general
checks must look at, a request shape it does not know. So errors and messages are
always the general path's, and a problem from here equals ``request.build``'s
(tests/test_fastpath.py, on thousands of seeded requests).

Shapes: W waypoints, n joints; SI units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from dynamics.cache import arm_cache
from dynamics.errors import PhaseplanError
from dynamics.model import Arm
from planners.jit import njit, on_warm_up
from planners.limits import check_plausible, resolve_limits
from planners.problem import MAX_WAYPOINTS, Limits, PlanOptions, Problem, Waypoint
from planners.switching.box import segment_sets
from planners.switching.synchronize import common_duration

#: The options of a request that gives none (shared: PlanOptions is frozen).
DEFAULT_OPTIONS = PlanOptions()
#: ``planners.feasibility.TURN_TOL``: the slack before a turn point is beyond a limit.
TURN_TOL = 1e-12
_EXACT_INT = 1 << 53


@arm_cache(64)
def arm_limits(arm: Arm) -> tuple[Limits, np.ndarray, np.ndarray] | None:
    """The limits in force for a request without overrides or scaling, as
    contiguous arrays ((6, n): min/max position, velocity, acceleration) and the
    turn-point slack (n,); None where ``request.build`` would refuse them."""
    try:
        lim = resolve_limits(arm, {})
        check_plausible(Problem(arm, (), lim), set())
    except PhaseplanError:
        return None
    bounds = np.ascontiguousarray(np.stack([
        lim.min_position, lim.max_position, lim.min_velocity, lim.max_velocity,
        lim.min_acceleration, lim.max_acceleration]), dtype=float)
    slack = TURN_TOL * np.maximum(1.0, np.abs(lim.min_position) + np.abs(lim.max_position))
    return lim, bounds, np.ascontiguousarray(slack, dtype=float)


def plain(options: PlanOptions) -> bool:
    """Whether ``options`` leave the problem as the arm's own limits make it (no
    scaling, torque limits or payload; the others only steer the methods)."""
    return (options.velocity_scaling == 1.0 and options.acceleration_scaling == 1.0
            and not options.torque_limits and options.effort_scaling == 1.0
            and options.payload is None)


def _numbers(value: object, n: int) -> bool:
    """Whether ``value`` is n plain numbers: a list of floats (or ints that floats
    hold exactly) or a 1-D float64 array."""
    if type(value) is list:
        return len(value) == n and all(
            type(x) is float or (type(x) is int and -_EXACT_INT <= x <= _EXACT_INT)
            for x in value)
    return (type(value) is np.ndarray and value.dtype == np.float64  # type: ignore[union-attr]
            and value.shape == (n,))  # type: ignore[union-attr]


def _rows(waypoints: Sequence[Any], n: int) -> tuple[list[Any], list[Any]] | None:
    """Every waypoint's q and qd (None: omitted), or None for any other shape."""
    qs: list[Any] = []
    qds: list[Any] = []
    for wp in waypoints:
        if type(wp) is not dict or "q" not in wp or len(wp) > 2:
            return None
        qd = wp.get("qd")
        if (len(wp) == 2 and "qd" not in wp) or not _numbers(wp["q"], n) or (
                qd is not None and not _numbers(qd, n)):
            return None
        qs.append(wp["q"])
        qds.append(qd)
    return qs, qds


def problem(arm: Arm, waypoints: object) -> Problem | None:
    """``request.build(arm, waypoints)`` for a request that passes every check
    (see the module doc); None when the general build must decide."""
    if type(waypoints) is not list or not 2 <= len(waypoints) <= MAX_WAYPOINTS:
        return None
    setup = arm_limits(arm)
    n = arm.dof
    rows = _rows(waypoints, n) if setup is not None else None
    if rows is None or setup is None:
        return None
    qs, qds = rows
    last = len(qs) - 1
    rest, nan = np.zeros(n), np.full(n, np.nan)
    q = np.array(qs, dtype=float)
    qd = np.array([(rest if i in (0, last) else nan) if v is None else v
                   for i, v in enumerate(qds)], dtype=float)
    free = np.array([v is None and 0 < i < last for i, v in enumerate(qds)])
    lim, bounds, slack = setup
    if not admissible(q, qd, free, bounds, slack):
        return None
    return Problem(arm, tuple(Waypoint(q[i], qd[i]) for i in range(len(q))), lim)


@njit
def admissible(q: np.ndarray, v: np.ndarray, free: np.ndarray, bounds: np.ndarray,
               slack: np.ndarray) -> bool:
    """Whether the waypoints q, v (W, n) (v NaN exactly where ``free`` (W,) says the
    velocity was omitted) are finite, inside ``bounds`` (6, n) (min/max position,
    velocity, acceleration), and give ``planners.feasibility`` nothing to prove: no
    velocity that pins a joint's direction (when some are free), every fully given
    segment's joints feasible alone (finite t_min) and in common (a finite common
    duration)."""
    W, n = q.shape
    pmin, pmax, vmin, vmax, amin, amax = (bounds[0], bounds[1], bounds[2], bounds[3],
                                          bounds[4], bounds[5])
    for i in range(W):
        for j in range(n):
            x, u = q[i, j], v[i, j]
            if not (math.isfinite(x) and pmin[j] <= x <= pmax[j]):
                return False
            if free[i]:
                continue
            if not (math.isfinite(u) and vmin[j] <= u <= vmax[j]):
                return False
    some = free.any()
    for i in range(W if some else 0):
        for j in range(n):
            if not free[i] and free_pins(
                    q[i, j], v[i, j], pmin[j] - slack[j], pmax[j] + slack[j], amin[j], amax[j]):
                return False
    sets, _ = segment_sets(q, v, pmin, pmax, vmin, vmax, amin, amax)
    return _synchronisable(sets)


@njit
def free_pins(x: float, u: float, lo: float, hi: float, amin: float, amax: float) -> bool:
    """Whether velocity u at x turns back beyond [lo, hi] forward or backward in
    time (``feasibility._check_chain``'s pinned directions)."""
    if u > 0.0:
        return x - 0.5 * u * u / amin > hi or x - 0.5 * u * u / amax < lo
    if u < 0.0:
        return x - 0.5 * u * u / amax < lo or x - 0.5 * u * u / amin > hi
    return False


@njit
def _synchronisable(sets: np.ndarray) -> bool:
    """Whether on every segment every given joint has a finite t_min and, where a
    joint cannot take longer than its gap's start, the given joints a finite
    common duration (sets (3, K, n): t_min, gap_lo, gap_hi; NaN = not given)."""
    _, K, n = sets.shape
    for k in range(K):
        m, capped = 0, False
        t0, g0, g1 = np.empty(n), np.empty(n), np.empty(n)
        for j in range(n):
            if sets[0, k, j] != sets[0, k, j]:
                continue
            if math.isinf(sets[0, k, j]):
                return False
            capped = capped or math.isinf(sets[2, k, j])
            t0[m], g0[m], g1[m] = sets[0, k, j], sets[1, k, j], sets[2, k, j]
            m += 1
        if capped and not math.isfinite(common_duration(t0[:m], g0[:m], g1[:m])):
            return False
    return True


@on_warm_up
def _warm() -> None:
    one = np.ones(1)
    admissible(np.zeros((3, 1)), np.zeros((3, 1)), np.array([False, True, False]),
               np.stack([-one, one] * 3), one * 1e-12)
