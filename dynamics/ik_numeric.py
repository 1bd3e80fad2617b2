"""Numeric inverse kinematics: Levenberg–Marquardt on the geometric Jacobian.

For arms without the decoupled closed form (``ik_closed``), :func:`numeric`
runs damped least squares from every seed at once (projected at the joint
limits); :func:`numeric_solutions` tries ``near`` and seeded random restarts
and keeps the converged, in-limits solutions (``ik_pose.finish``). Tolerance
``NUMERIC_TOL`` m / rad on the pose error.
"""

from __future__ import annotations

import numpy as np

from dynamics.ik_pose import finish, twist_error
from dynamics.kinematics import link_frames
from dynamics.model import Arm

NUMERIC_TOL = 1e-10  # m and rad: the damped least-squares stopping tolerance


def _frames_error(arm: Arm, q: np.ndarray, target: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Link frames W_0..W_n (s, n+1, 4, 4) and the pose error (s, 6) at q (s, n)."""
    w = link_frames(arm, q)
    return w, twist_error(w[:, -1] @ arm.tool, target)


def _jacobian(arm: Arm, w: np.ndarray) -> np.ndarray:
    """Geometric Jacobian (s, 6, n) from link frames: column j is (z_j × (p − o_j), z_j)
    (revolute) or (z_j, 0) (prismatic), z_j and o_j the joint's axis line in the base."""
    placements = np.stack([j.placement for j in arm.joints])
    axes = np.stack([j.axis for j in arm.joints])
    frames = w[:, :-1] @ placements  # (s, n, 4, 4)
    z = np.einsum("snab,nb->sna", frames[..., :3, :3], axes)
    r = (w[:, -1] @ arm.tool)[:, None, :3, 3] - frames[..., :3, 3]
    lin = np.stack([z[..., 1] * r[..., 2] - z[..., 2] * r[..., 1],
                    z[..., 2] * r[..., 0] - z[..., 0] * r[..., 2],
                    z[..., 0] * r[..., 1] - z[..., 1] * r[..., 0]], axis=-1)
    prismatic = arm.prismatic[:, None]
    jac = np.concatenate([np.where(prismatic, z, lin), np.where(prismatic, 0.0, z)], axis=-1)
    return np.swapaxes(jac, -1, -2)


def numeric(arm: Arm, target: np.ndarray, seeds: np.ndarray, *, iterations: int = 100,
            tol: float = NUMERIC_TOL) -> tuple[np.ndarray, np.ndarray]:
    """Levenberg–Marquardt damped least squares from every seed (s, n) at once.
    A joint at a position limit whose step points outwards is frozen for that
    step (projected LM); a seed whose damping grows past 1e6 is abandoned.
    Returns (q (s, n), converged (s,))."""
    lo, hi = arm.min_position, arm.max_position
    q = np.clip(np.array(seeds, dtype=float), lo, hi)
    mu = np.full(q.shape[0], 1e-3)
    w, err = _frames_error(arm, q, target)
    cost = np.sum(err**2, axis=-1)
    eye = np.eye(6)
    for _ in range(iterations):
        active = (np.max(np.abs(err), axis=-1) > 0.5 * tol) & (mu < 1e6)
        if not np.any(active):
            break
        idx = np.flatnonzero(active)
        jac, e, m = _jacobian(arm, w[idx]), err[idx], mu[idx]
        step = _lm_step(jac, e, m, eye)
        blocked = ((q[idx] <= lo) & (step < 0)) | ((q[idx] >= hi) & (step > 0))
        if np.any(blocked):
            step = _lm_step(np.where(blocked[:, None, :], 0.0, jac), e, m, eye)
        trial = np.clip(q[idx] + step, lo, hi)
        tw, terr = _frames_error(arm, trial, target)
        better = np.sum(terr**2, axis=-1) < cost[idx]
        keep = idx[better]
        q[keep], w[keep], err[keep] = trial[better], tw[better], terr[better]
        cost[keep] = np.sum(terr[better] ** 2, axis=-1)
        mu[idx] = np.where(better, np.maximum(m * 0.1, 1e-12), m * 10.0)
    return q, np.max(np.abs(err), axis=-1) <= tol


def _lm_step(jac: np.ndarray, err: np.ndarray, mu: np.ndarray, eye: np.ndarray) -> np.ndarray:
    jjt = jac @ np.swapaxes(jac, -1, -2) + mu[:, None, None] * eye
    return np.einsum("sji,sj->si", jac, np.linalg.solve(jjt, err[..., None])[..., 0])


def _seeds(arm: Arm, near: np.ndarray, restarts: int, round_: int = 0) -> np.ndarray:
    rng = np.random.default_rng(20260101 + round_)
    lo, hi = arm.min_position.copy(), arm.max_position.copy()
    rev = ~arm.prismatic
    lo[rev], hi[rev] = np.maximum(lo[rev], -np.pi), np.minimum(hi[rev], np.pi)
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    lo, hi = np.where(np.isfinite(lo), lo, near - 1.0), np.where(np.isfinite(hi), hi, near + 1.0)
    return np.vstack([near[None], rng.uniform(lo, hi, size=(restarts, arm.dof))])


def numeric_solutions(arm: Arm, target: np.ndarray, near: np.ndarray, restarts: int,
                       rounds: int = 3) -> list[np.ndarray]:
    """Numeric solutions from ``near`` and ``restarts`` seeds; up to ``rounds``
    fresh batches of seeds while none has converged."""
    for r in range(rounds):
        seeds = _seeds(arm, near, restarts, r)
        q, conv = numeric(arm, target, seeds if r == 0 else seeds[1:])
        sols = finish(arm, q, conv, target, near)
        if sols:
            return sols
    return []
