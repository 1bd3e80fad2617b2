"""Post-solve correction of the IPOPT baseline: the decision vector becomes exact
constant-acceleration segments.

IPOPT meets each node's integration equality only to its tolerance (~1e-10), and
over many segments the defects add up (~1e-9 at the goal). ``polish`` removes them
with a minimum-norm change of the accelerations (durations fixed), and ``to_plan``
re-integrates the motion exactly from the start state (``planners.motion.chain``),
so every specified waypoint component is met to rounding error. Units: SI.
"""

from __future__ import annotations

import numpy as np

from planners.motion import Segment, chain
from planners.optimal.nlp import Layout
from planners.problem import Problem


def chain_matrices(h: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Node times t (S+1,) and the linear maps from piece accelerations (S,) to node
    velocities and positions: v_k = v0 + V a, q_k = q0 + v0 t_k + P a, (S+1, S) each."""
    t = np.concatenate([[0.0], np.cumsum(h)])
    k, i = np.arange(len(t))[:, None], np.arange(len(h))[None, :]
    before = i < k
    vmat = np.where(before, h[None, :], 0.0)
    pmat = np.where(before, 0.5 * h * h + h * (t[:, None] - t[1:][None, :]), 0.0)
    return t, vmat, pmat


def polish(problem: Problem, layout: Layout, h: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Accelerations (S, n) corrected so that the exact integration from the start
    state meets every specified waypoint component to rounding error.

    IPOPT satisfies each node's integration equality to its tolerance (~1e-10); over
    many segments the defects add up. With the durations fixed the waypoint states
    are linear in the accelerations, so a weighted minimum-norm correction per joint
    removes the miss; pieces at an acceleration bound or coasting at a velocity bound
    get a tiny weight (they move by ~1e-12 relative instead of ~1e-9)."""
    lim = problem.limits
    t, vmat, pmat = chain_matrices(h)
    start = problem.waypoints[0]
    out = a.copy()
    nodes = [m * layout.per_interval for m in range(1, layout.intervals + 1)]
    for j in range(layout.n):
        rows, rhs = [], []
        v = start.qd[j] + vmat @ a[:, j]
        q = start.q[j] + start.qd[j] * t + pmat @ a[:, j]
        for m, node in enumerate(nodes, start=1):
            wp = problem.waypoints[m]
            if not np.isnan(wp.q[j]):
                rows.append(pmat[node])
                rhs.append(wp.q[j] - q[node])
            if not np.isnan(wp.qd[j]):
                rows.append(vmat[node])
                rhs.append(wp.qd[j] - v[node])
        if not rows:
            continue
        amp = np.maximum(lim.max_acceleration[j], -lim.min_acceleration[j])
        vmp = np.maximum(lim.max_velocity[j], -lim.min_velocity[j])
        at_a = np.minimum(lim.max_acceleration[j] - a[:, j], a[:, j] - lim.min_acceleration[j])
        at_v = np.minimum(lim.max_velocity[j] - np.maximum(v[:-1], v[1:]),
                          np.minimum(v[:-1], v[1:]) - lim.min_velocity[j])
        weight = np.where((at_a < 1e-7 * amp) | (at_v < 1e-7 * vmp), 1e-6, 1.0) * h * h
        mat = np.array(rows)
        gram = (mat * weight) @ mat.T
        lam = np.linalg.lstsq(gram, np.array(rhs), rcond=1e-14)[0]
        out[:, j] = a[:, j] + weight * (mat.T @ lam)
    return out


def to_plan(problem: Problem, layout: Layout, x: np.ndarray) -> tuple[list[Segment], list[float]]:
    """Decision vector -> segments re-integrated exactly from the start state (a
    segment boundary at every waypoint) after ``polish``, and the waypoint times (s)."""
    h, a, _, _ = layout.split(x)
    h = np.clip(h, 0.0, None)
    a = polish(problem, layout, h, a)
    h = h.reshape(layout.intervals, -1)
    a = a.reshape(layout.intervals, layout.per_interval, layout.n)
    start = problem.waypoints[0]
    q, qd, t = np.asarray(start.q, float), np.asarray(start.qd, float), 0.0
    segs: list[Segment] = []
    times = [0.0]
    for hm, am in zip(h, a, strict=True):
        part = chain(q, qd, hm, am, t)
        if part:
            segs.extend(part)
            q, qd = part[-1].end_state()
            t = part[-1].t + part[-1].duration
        times.append(t)
    return segs, times
