"""The paper's decoupled closed-form inverse for arms with a spherical wrist.

Works on the joint model (``A_i = P_i · Motion(axis_i, q_i) · F_i``), not on
DH numbers, so it covers every 6-joint arm of this shape:

* joints 1, 2 revolute with intersecting, non-parallel axes (the point O is
  fixed by both: the Puma 560's and the Stanford arm's ``a1 = 0``);
* joint 3 revolute or prismatic;
* joints 4, 5, 6 revolute with axes meeting in the wrist point W.

From the hand pose: W = W_6 · w6 (w6 = W in link-6 coordinates). Then

1. q3 from the distance |W − O| (rotations about axes 1 and 2 keep it):
   ``A cos q3 + B sin q3 = C`` (revolute) or a quadratic (prismatic) — 2 roots;
2. q2 from the component of W − O along axis 1 (joint 1 keeps it) — 2 roots;
3. q1 from the angle about axis 1 (Paden–Kahan subproblem 1) — 1 root
   (on the axis, a shoulder singularity, q1 = ``near``'s);
4. q4, q5 from R_3ᵀ R_hand as two rotations carrying axis 6 to its target
   (subproblem 2) — 2 roots, the wrist flip; q6 from the rest. At the wrist
   singularity (axes 4 and 6 aligned) q4 = ``near``'s and q5, q6 follow.

So up to 2·2·2 = 8 branches (shoulder, elbow, wrist flip). Everything is
vectorised over a batch of poses: arrays of shape (m, 8, 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dynamics.cache import arm_cache
from dynamics.kinematics import link_frames
from dynamics.model import Arm

_EPS = 1e-10


def _line_gap(p1: np.ndarray, d1: np.ndarray, p2: np.ndarray, d2: np.ndarray
              ) -> tuple[float, np.ndarray]:
    """Distance between two non-parallel lines and their midpoint of closest approach."""
    w = p1 - p2
    b, d, e = d1 @ d2, d1 @ w, d2 @ w
    den = 1.0 - b * b
    s, t = (b * e - d) / den, (e - b * d) / den
    c1, c2 = p1 + s * d1, p2 + t * d2
    return float(np.linalg.norm(c1 - c2)), 0.5 * (c1 + c2)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b for broadcastable (..., 3) arrays (np.cross is slow on small arrays)."""
    a, b = np.broadcast_arrays(a, b)
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def rotate(axis: np.ndarray, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rodrigues: Rot(axis, q) v, broadcasting over leading axes (..., 3)."""
    c, s = np.cos(q)[..., None], np.sin(q)[..., None]
    par = axis * np.sum(axis * v, axis=-1, keepdims=True)
    return par + c * (v - par) + s * cross(axis, v)


def rotation(axis: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rot(axis, q) as matrices (..., 3, 3)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    q = np.asarray(q)[..., None, None]
    return np.eye(3) + np.sin(q) * k + (1 - np.cos(q)) * (k @ k)


def angle_about(axis: np.ndarray, p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Subproblem 1: the angle of the rotation about ``axis`` taking p towards q
    (..., 3) -> (...); also a mask where p has no component off the axis."""
    pp = p - axis * np.sum(axis * p, axis=-1, keepdims=True)
    qp = q - axis * np.sum(axis * q, axis=-1, keepdims=True)
    ang = np.arctan2(np.sum(axis * cross(pp, qp), axis=-1), np.sum(pp * qp, axis=-1))
    return ang, np.linalg.norm(pp, axis=-1) < 1e-9 * np.maximum(1.0, np.linalg.norm(p, axis=-1))


def _trig_roots(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both roots of a cos x + b sin x = c, (..., 2); NaN-free, with a validity mask."""
    r = np.hypot(a, b)
    ratio = c / np.where(r > 0, r, 1.0)
    ok = (r > _EPS) & (np.abs(ratio) <= 1 + 1e-9)
    phi, delta = np.arctan2(b, a), np.arccos(np.clip(ratio, -1, 1))
    return np.stack([phi + delta, phi - delta], axis=-1), np.stack([ok, ok], axis=-1)


@dataclass(frozen=True, eq=False)
class Decoupled:
    """Constant geometry of a decoupled arm (see module doc)."""

    arm: Arm
    b1_inv: np.ndarray  # (base · P1)⁻¹
    g: np.ndarray  # F1 · P2
    f2p3: np.ndarray  # F2 · P3
    o1: np.ndarray  # O in the joint-1 motion frame
    o3: np.ndarray  # O in the joint-3 motion frame
    z3: np.ndarray  # W in the joint-3 motion frame at q3 = 0
    w6: np.ndarray  # W in link-6 coordinates
    tool_inv: np.ndarray

    def axis(self, i: int) -> np.ndarray:
        return self.arm.joints[i].axis


def _axis_lines(arm: Arm) -> tuple[list[np.ndarray], list[np.ndarray], float]:
    """Points, unit directions (base frame, q = 0) of every joint axis, and a length scale."""
    w = link_frames(arm, np.zeros(arm.dof))
    frames = [w[i] @ j.placement for i, j in enumerate(arm.joints)]
    dirs = [f[:3, :3] @ j.axis for f, j in zip(frames, arm.joints, strict=True)]
    return [f[:3, 3] for f in frames], dirs, max(1.0, float(np.max(np.abs(w[:, :3, 3]))))


def wrist_point(arm: Arm) -> np.ndarray | None:
    """Where the last three (revolute) joint axes meet, in the base frame at
    q = 0, or None when they do not meet in one point (no spherical wrist).
    The point is fixed in links n-3 .. n, so q = 0 is as good as any q."""
    if arm.dof < 3 or not all(j.revolute for j in arm.joints[-3:]):
        return None
    pts, dirs, scale = _axis_lines(arm)
    i, k, m = arm.dof - 3, arm.dof - 2, arm.dof - 1
    if abs(dirs[i] @ dirs[k]) > 1 - 1e-9 or abs(dirs[k] @ dirs[m]) > 1 - 1e-9:
        return None
    gap, point = _line_gap(pts[i], dirs[i], pts[k], dirs[k])
    off = point - pts[m]
    if max(gap, float(np.linalg.norm(off - dirs[m] * (dirs[m] @ off)))) > 1e-9 * scale:
        return None
    return point


def decoupled(arm: Arm) -> Decoupled | None:
    """The closed-form geometry of ``arm``, or None when the arm lacks it."""
    if arm.dof != 6 or not all(arm.joints[i].revolute for i in (0, 1, 3, 4, 5)):
        return None
    return _decoupled(arm)


@arm_cache(64)
def _decoupled(arm: Arm) -> Decoupled | None:
    wrist = wrist_point(arm)
    if wrist is None:
        return None
    pts, dirs, scale = _axis_lines(arm)
    if abs(dirs[0] @ dirs[1]) > 1 - 1e-9:
        return None
    gap12, o_base = _line_gap(pts[0], dirs[0], pts[1], dirs[1])
    if gap12 > 1e-9 * scale:
        return None
    w = link_frames(arm, np.zeros(6))
    js = arm.joints
    inv = np.linalg.inv
    wh = np.append(wrist, 1.0)
    oh = np.append(o_base, 1.0)
    b1_inv = inv(arm.base @ js[0].placement)
    o1 = (b1_inv @ oh)[:3]
    # W_2 · P3 places the joint-3 motion frame in the base at q = 0.
    p3_frame = w[2] @ js[2].placement
    o3 = (inv(p3_frame) @ oh)[:3]
    z3 = (inv(p3_frame) @ wh)[:3]
    return Decoupled(arm, b1_inv, js[0].after @ js[1].placement, js[1].after @ js[2].placement,
                     o1, o3, z3, (inv(w[6]) @ wh)[:3], inv(arm.tool))


def _q3_roots(d: Decoupled, dist2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ax3, z, o3 = d.axis(2), d.z3, d.o3
    if d.arm.joints[2].revolute:
        zpar = ax3 * (ax3 @ z)
        a = np.full_like(dist2, o3 @ (z - zpar))
        b = np.full_like(dist2, o3 @ cross(ax3, z))
        c = 0.5 * (z @ z + o3 @ o3 - dist2) - o3 @ zpar
        return _trig_roots(a, b, c)
    w0 = z - o3
    half_b = ax3 @ w0
    disc = half_b**2 - w0 @ w0 + dist2
    ok = disc >= -1e-12
    root = np.sqrt(np.maximum(disc, 0.0))
    return np.stack([-half_b + root, -half_b - root], -1), np.stack([ok, ok], -1)


def _wrist_point_3(d: Decoupled, q3: np.ndarray) -> np.ndarray:
    """W in the joint-2 motion frame for joint value q3, (..., 3)."""
    ax3 = d.axis(2)
    z = np.broadcast_to(d.z3, (*q3.shape, 3))
    s3 = rotate(ax3, q3, z) if d.arm.joints[2].revolute else z + q3[..., None] * ax3
    return s3 @ d.f2p3[:3, :3].T + d.f2p3[:3, 3]


def position_branches(d: Decoupled, w_base: np.ndarray, q1_near: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
    """q1..q3 for wrist points (m, 3): (m, 4, 3) values and (m, 4) validity."""
    t1 = w_base @ d.b1_inv[:3, :3].T + d.b1_inv[:3, 3]
    dist2 = np.sum((t1 - d.o1) ** 2, axis=-1)
    q3, ok3 = _q3_roots(d, dist2)  # (m, 2)
    y = _wrist_point_3(d, q3)  # (m, 2, 3)
    ax1, ax2 = d.axis(0), d.axis(1)
    rg, tg = d.g[:3, :3], d.g[:3, 3]
    n = rg.T @ ax1
    ypar = ax2 * (y @ ax2)[..., None]
    a, b = (y - ypar) @ n, cross(ax2, y) @ n
    c = (t1 @ ax1)[:, None] - ax1 @ tg - ypar @ n
    q2, ok2 = _trig_roots(a, b, c)  # (m, 2, 2)
    y4 = np.repeat(y[:, :, None, :], 2, axis=2)
    v = rotate(ax2, q2, y4) @ rg.T + tg  # (m, 2, 2, 3)
    q1, singular = angle_about(ax1, v, np.broadcast_to(t1[:, None, None, :], v.shape))
    q1 = np.where(singular, q1_near[:, None, None], q1)
    q = np.stack([q1, q2, np.repeat(q3[:, :, None], 2, axis=2)], axis=-1)
    ok = ok2 & ok3[:, :, None]
    return q.reshape(-1, 4, 3), ok.reshape(-1, 4)


def wrist_branches(d: Decoupled, r36: np.ndarray, q4_near: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """q4..q6 with R(A4 A5 A6) = r36 (..., 3, 3): values (..., 2, 3), validity (..., 2)."""
    js = d.arm.joints[3:]
    rp4, rf4, rp5, rf5, rp6, rf6 = (m[:3, :3] for j in js for m in (j.placement, j.after))
    k1, k2 = rf4 @ rp5, rf5 @ rp6
    a, b, c = js[0].axis, k1 @ js[1].axis, k1 @ k2 @ js[2].axis
    nmat = rp4.T @ r36 @ rf6.T @ (k1 @ k2).T  # = Rot(a,q4) Rot(b,q5) Rot(c,q6)
    target = nmat @ c  # Rot(a,q4) Rot(b,q5) c
    ab, bc = a @ b, b @ c
    at = target @ a
    den = ab * ab - 1.0
    alpha, beta = (ab * bc - at) / den, (ab * at - bc) / den
    axb = cross(a, b)
    g2 = (1.0 - alpha**2 - beta**2 - 2 * alpha * beta * ab) / (axb @ axb)
    ok = g2 >= -1e-9
    gamma = np.sqrt(np.maximum(g2, 0.0))
    sign = np.array([1.0, -1.0])
    z = (alpha[..., None, None] * a + beta[..., None, None] * b
         + (sign * gamma[..., None])[..., None] * axb)  # (..., 2, 3)
    tgt2 = np.broadcast_to(target[..., None, :], z.shape)
    q4, _ = angle_about(a, z, tgt2)
    # Axes 4 and 6 aligned (to rounding): only q4 + q6 matters; take q4 = near's.
    off_axis = np.linalg.norm(target - a * (target @ a)[..., None], axis=-1)
    singular = np.broadcast_to((off_axis < 1e-12)[..., None], q4.shape)
    q4 = np.where(singular, q4_near[..., None], q4)
    z = np.where(singular[..., None], rotate(a, -q4, tgt2), z)
    q5, _ = angle_about(b, np.broadcast_to(c, z.shape), z)
    rest = (np.swapaxes(rotation(b, q5), -1, -2) @ np.swapaxes(rotation(a, q4), -1, -2)
            @ nmat[..., None, :, :])
    skew = 0.5 * (rest - np.swapaxes(rest, -1, -2))
    sin6 = skew[..., 2, 1] * c[0] + skew[..., 0, 2] * c[1] + skew[..., 1, 0] * c[2]
    q6 = np.arctan2(sin6, 0.5 * (np.trace(rest, axis1=-2, axis2=-1) - 1.0))
    return np.stack([q4, q5, q6], axis=-1), np.stack([ok, ok], axis=-1)


def solve_closed(d: Decoupled, hand: np.ndarray, near: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Every branch for hand transforms (m, 4, 4): q (m, 8, 6) and validity (m, 8).
    ``near`` (m, 6) resolves the singular (free) joints."""
    w6 = hand @ d.tool_inv
    w_base = w6[:, :3, :3] @ d.w6 + w6[:, :3, 3]
    q13, ok13 = position_branches(d, w_base, near[:, 0])  # (m, 4, 3)
    m = hand.shape[0]
    q_full = np.zeros((m, 4, 6))
    q_full[..., :3] = q13
    w3 = link_frames(d.arm, q_full)[..., 3, :, :]  # (m, 4, 4, 4)
    r36 = np.swapaxes(w3[..., :3, :3], -1, -2) @ w6[:, None, :3, :3]
    q46, ok46 = wrist_branches(d, r36, np.broadcast_to(near[:, None, 3], (m, 4)))
    q = np.concatenate([np.repeat(q13[:, :, None, :], 2, axis=2), q46], axis=-1)
    ok = ok13[:, :, None] & ok46
    return q.reshape(m, 8, 6), ok.reshape(m, 8)
