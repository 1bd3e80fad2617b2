"""Forward kinematics in the paper's terms (section II), vectorised over
leading batch axes.

Shapes: ``q`` is (..., n). Link indices in arrays are 0-based: ``W[..., i]``
is the paper's W_i for i = 0..n (W_0 = the arm's base transform, the identity
for DH arms); ``A[..., i]`` and ``U[..., i, j]`` are the paper's A_{i+1} and
U_{i+1, j+1}.

Hand-oriented coordinates (the paper's): the hand point P_H = W_n h and three
angles (phi, theta, psi) of the hand frame relative to the base, composed as
rotations about the FIXED base axes x0, then y0, then z0:

    R_hand = Rz(psi) · Ry(theta) · Rx(phi)

phi (about x0) is the angle from y0 to y_h, theta (about y0) from z0 to z_h,
psi (about z0) from x0 to x_h, in the sense of this composition. Ranges:
phi, psi in (−π, π], theta in [−π/2, π/2]. The representation is singular at
theta = ±π/2 (the hand's x axis along ±z0): there only phi − psi (or phi +
psi) is defined; we then report psi = 0.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from dynamics.model import Arm


def joint_transforms(arm: Arm, q: np.ndarray) -> np.ndarray:
    """A_i for every joint, shape (..., n, 4, 4)."""
    q = np.asarray(q, dtype=float)
    return np.stack([j.transform(q[..., i]) for i, j in enumerate(arm.joints)], axis=-3)


def link_frames(arm: Arm, q: np.ndarray) -> np.ndarray:
    """W_0 .. W_n (link frame -> base frame), shape (..., n+1, 4, 4)."""
    a = joint_transforms(arm, q)
    w = [np.broadcast_to(arm.base, (*a.shape[:-3], 4, 4))]
    for i in range(arm.dof):
        w.append(w[-1] @ a[..., i, :, :])
    return np.stack(w, axis=-3)


def partials(arm: Arm, q: np.ndarray) -> np.ndarray:
    """U_ij = dW_i/dq_j = A_1 … A_{j-1} Q_j A_j … A_i (j ≤ i), 0 for j > i.
    Shape (..., n, n, 4, 4), ``U[..., i, j]`` is the paper's U_{i+1,j+1}."""
    a = joint_transforms(arm, q)
    w = link_frames(arm, q)
    n = arm.dof
    u = np.zeros((*a.shape[:-3], n, n, 4, 4))
    for j in range(n):
        x = w[..., j, :, :] @ arm.joints[j].Q @ a[..., j, :, :]
        u[..., j, j, :, :] = x
        for i in range(j + 1, n):
            x = x @ a[..., i, :, :]
            u[..., i, j, :, :] = x
    return u


def second_partials(arm: Arm, q: np.ndarray) -> np.ndarray:
    """U_ijk = dU_ij/dq_k, shape (..., n, n, n, 4, 4). Built as the product
    A_1 … A_i with Q inserted before A_j and before A_k (twice when j = k)."""
    a = joint_transforms(arm, q)
    n = arm.dof
    u3 = np.zeros((*a.shape[:-3], n, n, n, 4, 4))
    for j in range(n):
        for k in range(n):
            x = np.broadcast_to(arm.base, (*a.shape[:-3], 4, 4))
            for i in range(n):
                factor = a[..., i, :, :]
                if i == j:
                    factor = arm.joints[i].Q @ factor
                if i == k:
                    factor = arm.joints[i].Q @ factor
                x = x @ factor
                if i >= max(j, k):
                    u3[..., i, j, k, :, :] = x
    return u3


def frame_velocities(arm: Arm, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """V_i = dW_i/dt = Σ_j U_ij q̇_j, shape (..., n, 4, 4)."""
    u = partials(arm, q)
    return np.einsum("...ijab,...j->...iab", u, np.asarray(qd, dtype=float))


def hand_frame(arm: Arm, q: np.ndarray) -> np.ndarray:
    """The hand frame W_n · tool in the base frame, shape (..., 4, 4)."""
    return link_frames(arm, q)[..., -1, :, :] @ arm.tool


def rpy_from_rotation(r: np.ndarray) -> np.ndarray:
    """(phi, theta, psi) with R = Rz(psi) Ry(theta) Rx(phi); r (..., 3, 3)."""
    theta = np.arctan2(-r[..., 2, 0], np.hypot(r[..., 0, 0], r[..., 1, 0]))
    singular = np.hypot(r[..., 0, 0], r[..., 1, 0]) < 1e-12
    psi = np.where(singular, 0.0, np.arctan2(r[..., 1, 0], r[..., 0, 0]))
    phi = np.where(singular, np.arctan2(-r[..., 1, 2], r[..., 1, 1]),
                   np.arctan2(r[..., 2, 1], r[..., 2, 2]))
    return np.stack([phi, theta, psi], axis=-1)


def rotation_from_rpy(angles: np.ndarray) -> np.ndarray:
    """R = Rz(psi) Ry(theta) Rx(phi) for angles (..., 3) -> (..., 3, 3)."""
    angles = np.asarray(angles, dtype=float)
    c, s = np.cos(angles), np.sin(angles)
    cf, ct, cp = c[..., 0], c[..., 1], c[..., 2]
    sf, st, sp = s[..., 0], s[..., 1], s[..., 2]
    row0 = np.stack([cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf], axis=-1)
    row1 = np.stack([sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf], axis=-1)
    row2 = np.stack([-st, ct * sf, ct * cf], axis=-1)
    return np.stack([row0, row1, row2], axis=-2)


def angle_rate_matrix(angles: np.ndarray) -> np.ndarray:
    """E with ω = E · (φ̇, θ̇, ψ̇) for the fixed-axis composition, (..., 3, 3)."""
    angles = np.asarray(angles, dtype=float)
    ct, st = np.cos(angles[..., 1]), np.sin(angles[..., 1])
    cp, sp = np.cos(angles[..., 2]), np.sin(angles[..., 2])
    zero, one = np.zeros_like(ct), np.ones_like(ct)
    col_phi = np.stack([cp * ct, sp * ct, -st], axis=-1)  # Rz(psi) Ry(theta) x
    col_theta = np.stack([-sp, cp, zero], axis=-1)  # Rz(psi) y
    col_psi = np.stack([zero, zero, one], axis=-1)  # z
    return np.stack([col_phi, col_theta, col_psi], axis=-1)


def geometric_jacobian(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Jacobian of the hand point's linear velocity (rows 0-2) and the hand's
    angular velocity (rows 3-5), both in the base frame; shape (..., 6, n)."""
    u = partials(arm, q)
    h = arm.hand_point
    w_rot = link_frames(arm, q)[..., -1, :3, :3]
    jv = np.einsum("...jab,b->...aj", u[..., -1, :, :, :], h)[..., :3, :]
    # dR/dq_j Rᵀ is skew(ω_j).
    s = np.einsum("...jab,...cb->...jac", u[..., -1, :, :3, :3], w_rot)
    jw = np.stack([s[..., 2, 1], s[..., 0, 2], s[..., 1, 0]], axis=-1)
    return np.concatenate([jv, np.swapaxes(jw, -1, -2)], axis=-2)


class HandState(NamedTuple):
    """Hand-oriented coordinates. Shapes (..., 3) each; ``transform`` (..., 4, 4)."""

    position: np.ndarray
    angles: np.ndarray
    velocity: np.ndarray
    angular_velocity: np.ndarray
    angle_rates: np.ndarray
    transform: np.ndarray


def hand_state(arm: Arm, q: np.ndarray, qd: np.ndarray | None = None) -> HandState:
    """Joint state -> the paper's hand coordinates (position m, angles rad,
    velocity m/s, angular velocity rad/s in the base frame, angle rates rad/s)."""
    q = np.asarray(q, dtype=float)
    t = hand_frame(arm, q)
    angles = rpy_from_rotation(t[..., :3, :3])
    if qd is None:
        zero = np.zeros_like(t[..., :3, 3])
        return HandState(t[..., :3, 3], angles, zero, zero, zero, t)
    jac = geometric_jacobian(arm, q)
    twist = np.einsum("...ij,...j->...i", jac, np.asarray(qd, dtype=float))
    omega = twist[..., 3:]
    rates = np.linalg.solve(angle_rate_matrix(angles), omega[..., None])[..., 0]
    return HandState(t[..., :3, 3], angles, twist[..., :3], omega, rates, t)


def hand_coordinates_jacobian(arm: Arm, q: np.ndarray) -> np.ndarray:
    """Whitney's J_ij = dS_i/dq_j for S = (P_H, phi, theta, psi); (..., 6, n).
    Singular where theta = ±π/2 (the angle representation) or where the arm
    is (the geometric Jacobian)."""
    jac = geometric_jacobian(arm, q)
    angles = rpy_from_rotation(hand_frame(arm, q)[..., :3, :3])
    jw = np.linalg.solve(angle_rate_matrix(angles), jac[..., 3:, :])
    return np.concatenate([jac[..., :3, :], jw], axis=-2)
