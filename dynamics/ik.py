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

Pose targets, errors and joint wrapping are in :mod:`dynamics.ik_pose`, the
numeric solver in :mod:`dynamics.ik_numeric`; their public names
(``hand_transform``, ``pose_error``, ``into_limits``, ``numeric``, the
tolerances) are re-exported here.
"""

from __future__ import annotations

import numpy as np

from dynamics import ik_branch, ik_closed
from dynamics.errors import InvalidRequest, SingularConfiguration, UnreachablePose
from dynamics.ik_branch import Branch
from dynamics.ik_numeric import NUMERIC_TOL, numeric, numeric_solutions
from dynamics.ik_pose import (
    POSE_TOL,
    TWO_PI,
    default_near,
    hand_transform,
    into_limits,
    pose_error,
    pose_ok,
    sorted_unique,
    vec3,
)
from dynamics.kinematics import hand_coordinates_jacobian, hand_state
from dynamics.model import Arm

__all__ = ["NUMERIC_TOL", "POSE_TOL", "TWO_PI", "Branch", "finite_difference_rate",
           "hand_transform", "into_limits", "joint_difference", "numeric", "pose_error",
           "resolved_rate", "solve", "solve_many"]


def solve_many(arm: Arm, positions: np.ndarray, angles: np.ndarray,
               near: np.ndarray | None = None, *, restarts: int = 7
               ) -> list[list[np.ndarray]]:
    """:func:`solve` for m poses (m, 3), (m, 3) at once (closed form vectorised);
    ``near`` (n,) or (m, n). An unreachable pose gives an empty list."""
    positions, angles = vec3(positions, "position"), vec3(angles, "angles")
    positions, angles = np.atleast_2d(positions), np.atleast_2d(angles)
    m = positions.shape[0]
    near_arr = default_near(arm) if near is None else arm.check_q(near, "near")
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
        good = ok.ravel() & inside & pose_ok(arm, shifted, np.repeat(targets, b, axis=0),
                                              POSE_TOL)
        shifted, good = shifted.reshape(m, b, arm.dof), good.reshape(m, b)
        out = [sorted_unique(arm, shifted[i][good[i]], near_m[i]) for i in range(m)]
    else:
        out = [[] for _ in range(m)]
    for i in range(m):
        if not out[i]:  # no closed form, or only a singular continuum: numeric
            out[i] = numeric_solutions(arm, targets[i], near_m[i], restarts)
    return out


def solve(arm: Arm, position: np.ndarray, angles: np.ndarray,
          near: np.ndarray | None = None, *, restarts: int = 7,
          branch: Branch | None = None) -> list[np.ndarray]:
    """Every joint solution (n,) reaching the hand pose (position (3,) m,
    angles (3,) rad) within the joint limits, nearest ``near`` first (default:
    zero clipped into the limits); with ``branch`` only those on it
    (``dynamics.ik_branch``: the arm/elbow/wrist choices of a closed-form arm;
    InvalidRequest for an arm without them). Raises UnreachablePose if there
    is none."""
    sols = solve_many(arm, np.reshape(vec3(position, "position"), (1, 3)),
                      np.reshape(vec3(angles, "angles"), (1, 3)), near, restarts=restarts)[0]
    where = {"position": np.asarray(position, float).tolist(),
             "angles": np.asarray(angles, float).tolist()}
    if not sols:
        raise UnreachablePose(f"no joint configuration of {arm.name} within its limits "
                              "reaches the hand pose", pointer="/hand", **where)
    if branch is not None:
        on = ik_branch.select(arm, sols, branch)
        if not on:
            have = [b.as_dict() for q in sols if (b := ik_branch.classify(arm, q)) is not None]
            raise UnreachablePose(
                f"no joint configuration of {arm.name} within its limits reaches the hand "
                f"pose on the branch {_label(branch)}; reachable: "
                f"{'; '.join(_label(ik_branch.Branch(**b)) for b in have)}",
                pointer="/branch", branch=branch.as_dict(), reachable=have, **where)
        sols = on
    return sols


def _label(branch: Branch) -> str:
    return " ".join(f"{k}={v}" for k, v in branch.as_dict().items() if v is not None) or "any"


def resolved_rate(arm: Arm, q: np.ndarray, hand_velocity: np.ndarray,
                  angle_rates: np.ndarray, damping: float = 0.0, rcond: float = 1e-9
                  ) -> np.ndarray:
    """Whitney's resolved rate Q̇ = J(Q)⁻¹ Ṡ (n,) for Ṡ = (hand velocity m/s,
    angle rates rad/s); see the module doc for the singularity policy."""
    q = arm.check_q(q)
    sdot = np.concatenate([vec3(hand_velocity, "velocity"), vec3(angle_rates, "angle_rates")])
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
    p1 = s.position + dt * vec3(hand_velocity, "velocity")
    a1 = s.angles + dt * vec3(angle_rates, "angle_rates")
    try:  # the nearest solution: numeric IK from Q alone suffices for small steps
        q1 = solve(arm, p1, a1, near=q, restarts=0)[0]
    except UnreachablePose:
        q1 = solve(arm, p1, a1, near=q)[0]
    return joint_difference(arm, q1, q) / dt
