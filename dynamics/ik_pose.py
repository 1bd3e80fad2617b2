"""Hand poses for inverse kinematics: targets, pose errors, joint wrapping.

A hand pose is the paper's hand coordinates (``kinematics.py``): the position
(3,) in m of the hand point H and the angles (phi, theta, psi) in rad with
R_hand = Rz(psi) Ry(theta) Rx(phi); :func:`hand_transform` makes the 4x4
target. :func:`into_limits` moves revolute components by multiples of 2π into
the joint limits nearest a reference; :func:`finish` keeps the candidate
solutions that are in the limits and reproduce the target to ``POSE_TOL``,
nearest first and without duplicates (< 1e-8).
"""

from __future__ import annotations

import numpy as np

from dynamics.errors import InvalidRequest
from dynamics.kinematics import hand_frame, rotation_from_rpy
from dynamics.model import Arm

POSE_TOL = 1e-9  # m and rad: a returned solution reproduces the pose this well
TWO_PI = 2 * np.pi


def vec3(x: object, fld: str) -> np.ndarray:
    """``x`` as finite 3-vectors (..., 3); raises InvalidRequest at ``/hand/fld``."""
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


def twist_error(t: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Twist error (..., 6) from frames ``t`` to ``target`` (..., 4, 4 each):
    position difference (m) and the rotation vector of R_target R_tᵀ (rad)."""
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
    return twist_error(hand_frame(arm, q), target)


def pose_ok(arm: Arm, q: np.ndarray, target: np.ndarray, tol: float) -> np.ndarray:
    """Mask (...,): hand(q) (q (..., n)) within ``tol`` m and ``tol`` rad of ``target``."""
    e = pose_error(arm, q, target)
    return (np.linalg.norm(e[..., :3], axis=-1) <= tol) & (np.linalg.norm(e[..., 3:], axis=-1)
                                                          <= tol)


def default_near(arm: Arm) -> np.ndarray:
    """The default reference (n,) for "nearest": zero clipped into the limits."""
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


def sorted_unique(arm: Arm, q: np.ndarray, near: np.ndarray) -> list[np.ndarray]:
    """Rows of q (k, n) nearest ``near`` (n,) first, duplicates (< 1e-8) dropped."""
    order = np.argsort(np.linalg.norm(q - near, axis=-1), kind="stable")
    out: list[np.ndarray] = []
    for row in q[order]:
        if all(np.max(np.abs(row - prev)) > 1e-8 for prev in out):
            out.append(row.copy())
    return out


def finish(arm: Arm, q: np.ndarray, valid: np.ndarray, target: np.ndarray,
           near: np.ndarray) -> list[np.ndarray]:
    """Keep valid, in-limits rows of q (k, n) that reproduce target (4, 4)."""
    q = q[valid]
    if q.shape[0] == 0:
        return []
    q, inside = into_limits(arm, q, near)
    q = q[inside]
    if q.shape[0] == 0:
        return []
    q = q[pose_ok(arm, q, target, POSE_TOL)]
    return sorted_unique(arm, q, near)
