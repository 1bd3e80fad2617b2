"""Inverse kinematics and the paper's two ways to get joint rates.

Hand poses are the paper's hand coordinates (``kinematics.py``): the position
(3,) in m of the hand point H (origin of W_n · tool) and the angles
(phi, theta, psi) in rad with R_hand = Rz(psi) Ry(theta) Rx(phi).

* :func:`solve` — every joint solution (n,) within the joint limits, nearest
  to ``near`` first. Arms with the decoupled geometry (``ik_closed``: Puma
  560, Stanford, user DH arms with a spherical wrist and a1 = 0) use the
  closed form (8 branches); others use damped least squares on the geometric
  Jacobian from ``near`` and seeded restarts (tolerance 1e-10 m / rad).
  "Nearest": each revolute component is moved by a multiple of 2π to the
  in-limits value closest to ``near``; solutions are sorted by the Euclidean
  norm of (q − near) after that shift (so it is the wrap-aware distance
  whenever the limits allow the wrap) and duplicates (< 1e-8) dropped.
* :func:`resolved_rate` — Whitney: Q̇ = J⁻¹ Ṡ, J = ``hand_coordinates_jacobian``
  (pseudo-inverse for n ≠ 6). Singularity policy: with ``damping = 0`` (the
  default) raise :class:`SingularConfiguration` when σ_min < ``rcond``·σ_max
  or when the angle representation is singular (theta = ±π/2); with
  ``damping = λ > 0`` return the damped least-squares Jᵀ(JJᵀ + λ²I)⁻¹ Ṡ,
  which never raises (and is biased by ~λ²/σ² where σ is small).
* :func:`finite_difference_rate` — the paper's cheap alternative:
  S' = S + Ṡ dt, Q' = IK(S') nearest Q, Q̇ ≈ (Q' − Q)/dt (error O(dt)).
"""

from __future__ import annotations

import numpy as np

from dynamics import ik_closed
from dynamics.errors import InvalidRequest, SingularConfiguration, UnreachablePose
from dynamics.kinematics import (
    hand_coordinates_jacobian,
    hand_frame,
    hand_state,
    link_frames,
    rotation_from_rpy,
)
from dynamics.model import Arm

POSE_TOL = 1e-9  # m and rad: a returned solution reproduces the pose this well
NUMERIC_TOL = 1e-10  # m and rad: the damped least-squares stopping tolerance
TWO_PI = 2 * np.pi


def _vec3(x: object, fld: str) -> np.ndarray:
    arr = np.asarray(x, dtype=float)
    if arr.shape[-1:] != (3,) or not np.all(np.isfinite(arr)):
        raise InvalidRequest(f"{fld} must be finite 3-vectors, got shape {list(arr.shape)}",
                             pointer=f"/hand/{fld}", value=np.nan_to_num(arr).tolist())
    return arr


def hand_transform(position: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """The hand frame (..., 4, 4) for positions (..., 3) and angles (..., 3)."""
    position, angles = np.asarray(position, float), np.asarray(angles, float)
    t = np.zeros((*position.shape[:-1], 4, 4))
    t[..., :3, :3] = rotation_from_rpy(angles)
    t[..., :3, 3] = position
    t[..., 3, 3] = 1.0
    return t


def _twist_error(t: np.ndarray, target: np.ndarray) -> np.ndarray:
    dp = target[..., :3, 3] - t[..., :3, 3]
    re = target[..., :3, :3] @ np.swapaxes(t[..., :3, :3], -1, -2)
    s = 0.5 * np.stack([re[..., 2, 1] - re[..., 1, 2], re[..., 0, 2] - re[..., 2, 0],
                        re[..., 1, 0] - re[..., 0, 1]], axis=-1)
    sin = np.linalg.norm(s, axis=-1)
    ang = np.arctan2(sin, 0.5 * (np.trace(re, axis1=-2, axis2=-1) - 1.0))
    scale = np.where(sin > 1e-12, ang / np.where(sin > 1e-12, sin, 1.0), 1.0)
    return np.concatenate([dp, s * scale[..., None]], axis=-1)


def pose_error(arm: Arm, q: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Twist error (..., 6) from hand(q) to ``target`` (..., 4, 4): the
    position difference (m) and the rotation vector of R_target R(q)ᵀ (rad)."""
    return _twist_error(hand_frame(arm, q), target)


def _pose_ok(arm: Arm, q: np.ndarray, target: np.ndarray, tol: float) -> np.ndarray:
    e = pose_error(arm, q, target)
    return (np.linalg.norm(e[..., :3], axis=-1) <= tol) & (np.linalg.norm(e[..., 3:], axis=-1)
                                                          <= tol)


def _default_near(arm: Arm) -> np.ndarray:
    return np.clip(np.zeros(arm.dof), arm.min_position, arm.max_position)


def into_limits(arm: Arm, q: np.ndarray, near: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shift revolute components of q (k, n) by multiples of 2π into the limits,
    nearest ``near`` (n,) or (k, n); returns (shifted q, mask (k,) of in-limits rows)."""
    lo, hi = arm.min_position - 1e-10, arm.max_position + 1e-10
    rev = ~arm.prismatic
    k = np.arange(-3, 4)[:, None, None] * TWO_PI * rev
    base = q + np.round((near - q) / TWO_PI) * TWO_PI * rev
    cand = base[None] + k  # (7, k, n)
    inside = (cand >= lo) & (cand <= hi)
    dist = np.where(inside, np.abs(cand - near), np.inf)
    best = np.take_along_axis(cand, np.argmin(dist, axis=0)[None], axis=0)[0]
    ok = np.all(inside.any(axis=0), axis=-1) & np.all(np.isfinite(q), axis=-1)
    return np.clip(best, arm.min_position, arm.max_position), ok


def _sorted_unique(arm: Arm, q: np.ndarray, near: np.ndarray) -> list[np.ndarray]:
    order = np.argsort(np.linalg.norm(q - near, axis=-1), kind="stable")
    out: list[np.ndarray] = []
    for row in q[order]:
        if all(np.max(np.abs(row - prev)) > 1e-8 for prev in out):
            out.append(row.copy())
    return out


def _finish(arm: Arm, q: np.ndarray, valid: np.ndarray, target: np.ndarray,
            near: np.ndarray) -> list[np.ndarray]:
    """Keep valid, in-limits rows of q (k, n) that reproduce target (4, 4)."""
    q = q[valid]
    if q.shape[0] == 0:
        return []
    q, inside = into_limits(arm, q, near)
    q = q[inside]
    if q.shape[0] == 0:
        return []
    q = q[_pose_ok(arm, q, target, POSE_TOL)]
    return _sorted_unique(arm, q, near)


def _frames_error(arm: Arm, q: np.ndarray, target: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Link frames W_0..W_n (s, n+1, 4, 4) and the pose error (s, 6) at q (s, n)."""
    w = link_frames(arm, q)
    return w, _twist_error(w[:, -1] @ arm.tool, target)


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


def _numeric_solutions(arm: Arm, target: np.ndarray, near: np.ndarray, restarts: int,
                       rounds: int = 3) -> list[np.ndarray]:
    """Numeric solutions from ``near`` and ``restarts`` seeds; up to ``rounds``
    fresh batches of seeds while none has converged."""
    for r in range(rounds):
        seeds = _seeds(arm, near, restarts, r)
        q, conv = numeric(arm, target, seeds if r == 0 else seeds[1:])
        sols = _finish(arm, q, conv, target, near)
        if sols:
            return sols
    return []


def solve_many(arm: Arm, positions: np.ndarray, angles: np.ndarray,
               near: np.ndarray | None = None, *, restarts: int = 7
               ) -> list[list[np.ndarray]]:
    """:func:`solve` for m poses (m, 3), (m, 3) at once (closed form vectorised);
    ``near`` (n,) or (m, n). An unreachable pose gives an empty list."""
    positions, angles = _vec3(positions, "position"), _vec3(angles, "angles")
    positions, angles = np.atleast_2d(positions), np.atleast_2d(angles)
    m = positions.shape[0]
    near_arr = _default_near(arm) if near is None else arm.check_q(near, "near")
    near_m = np.broadcast_to(near_arr, (m, arm.dof))
    targets = hand_transform(positions, angles)
    geom = ik_closed.decoupled(arm)
    out: list[list[np.ndarray]] = []
    if geom is not None:
        qs, ok = ik_closed.solve_closed(geom, targets, near_m)
        b = qs.shape[1]
        flat = np.where(ok[..., None], qs, 0.0).reshape(m * b, arm.dof)
        near_flat = np.repeat(near_m, b, axis=0)
        shifted, inside = into_limits(arm, flat, near_flat)
        good = ok.ravel() & inside & _pose_ok(arm, shifted, np.repeat(targets, b, axis=0),
                                              POSE_TOL)
        shifted, good = shifted.reshape(m, b, arm.dof), good.reshape(m, b)
        out = [_sorted_unique(arm, shifted[i][good[i]], near_m[i]) for i in range(m)]
    else:
        out = [[] for _ in range(m)]
    for i in range(m):
        if not out[i]:  # no closed form, or only a singular continuum: numeric
            out[i] = _numeric_solutions(arm, targets[i], near_m[i], restarts)
    return out


def solve(arm: Arm, position: np.ndarray, angles: np.ndarray,
          near: np.ndarray | None = None, *, restarts: int = 7) -> list[np.ndarray]:
    """Every joint solution (n,) reaching the hand pose (position (3,) m,
    angles (3,) rad) within the joint limits, nearest ``near`` first (default:
    zero clipped into the limits). Raises UnreachablePose if there is none."""
    sols = solve_many(arm, np.reshape(_vec3(position, "position"), (1, 3)),
                      np.reshape(_vec3(angles, "angles"), (1, 3)), near, restarts=restarts)[0]
    if not sols:
        raise UnreachablePose(f"no joint configuration of {arm.name} within its limits "
                              "reaches the hand pose", pointer="/hand",
                              position=np.asarray(position, float).tolist(),
                              angles=np.asarray(angles, float).tolist())
    return sols


def resolved_rate(arm: Arm, q: np.ndarray, hand_velocity: np.ndarray,
                  angle_rates: np.ndarray, damping: float = 0.0, rcond: float = 1e-9
                  ) -> np.ndarray:
    """Whitney's resolved rate Q̇ = J(Q)⁻¹ Ṡ (n,) for Ṡ = (hand velocity m/s,
    angle rates rad/s); see the module doc for the singularity policy."""
    q = arm.check_q(q)
    sdot = np.concatenate([_vec3(hand_velocity, "velocity"), _vec3(angle_rates, "angle_rates")])
    theta = hand_state(arm, q).angles[1]
    if abs(np.cos(theta)) < 1e-9:
        raise SingularConfiguration("the hand angles are singular at theta = ±π/2",
                                    pointer="/q", q=q.tolist(), theta=float(theta))
    jac = hand_coordinates_jacobian(arm, q)
    if damping > 0:
        return jac.T @ np.linalg.solve(jac @ jac.T + damping**2 * np.eye(6), sdot)
    sigma = np.linalg.svd(jac, compute_uv=False)
    smin = sigma[min(6, arm.dof) - 1]
    if smin < rcond * sigma[0]:
        raise SingularConfiguration(f"{arm.name} is singular at q (σ_min {smin:.3g} < "
                                    f"{rcond:g}·σ_max)", pointer="/q", q=q.tolist(),
                                    sigma_min=float(smin), sigma_max=float(sigma[0]))
    return np.linalg.lstsq(jac, sdot, rcond=None)[0]


def joint_difference(arm: Arm, q1: np.ndarray, q0: np.ndarray) -> np.ndarray:
    """q1 − q0 (..., n) with revolute components wrapped into (−π, π]."""
    d = np.asarray(q1, float) - np.asarray(q0, float)
    wrapped = d - TWO_PI * np.round(d / TWO_PI)
    return np.where(arm.prismatic, d, wrapped)


def finite_difference_rate(arm: Arm, q: np.ndarray, hand_velocity: np.ndarray,
                           angle_rates: np.ndarray, dt: float) -> np.ndarray:
    """The paper's Q̇ ≈ (IK(S + Ṡ dt) − Q)/dt (n,), IK nearest Q; dt in s."""
    q = arm.check_q(q)
    if not (dt > 0 and np.isfinite(dt)):
        raise InvalidRequest(f"dt must be positive and finite, got {dt}", pointer="/dt", dt=dt)
    s = hand_state(arm, q)
    p1 = s.position + dt * _vec3(hand_velocity, "velocity")
    a1 = s.angles + dt * _vec3(angle_rates, "angle_rates")
    try:  # the nearest solution: numeric IK from Q alone suffices for small steps
        q1 = solve(arm, p1, a1, near=q, restarts=0)[0]
    except UnreachablePose:
        q1 = solve(arm, p1, a1, near=q)[0]
    return joint_difference(arm, q1, q) / dt
