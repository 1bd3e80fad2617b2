"""Forward kinematics against Pinocchio (dynamics.oracle), and every partial
derivative against central finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import kinematics as K
from dynamics import oracle, robots
from dynamics.model import Arm
from tests.conftest import BUILTIN, random_q

H = 1e-6  # central-difference step (rad or m): truncation ~1e-12, rounding ~1e-10


def _fd(fun, arm: Arm, q: np.ndarray, j: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    e = np.zeros(arm.dof)
    e[j] = H
    return (fun(q + e) - fun(q - e)) / (2 * H)


@pytest.mark.parametrize("name", BUILTIN)
def test_forward_kinematics_matches_pinocchio(name: str, rng: np.random.Generator) -> None:
    arm = robots.get(name)
    orc = oracle.for_arm(arm)
    qs = random_q(arm, rng, 2000)
    frames = K.link_frames(arm, qs)
    hands = K.hand_frame(arm, qs)
    for k, q in enumerate(qs):
        err = max(np.abs(orc.link_frames(q) - frames[k, 1:]).max(),
                  np.abs(orc.hand_transform(q) - hands[k]).max())
        assert err <= 1e-12, (name, q.tolist(), err)


@pytest.mark.parametrize("name", BUILTIN)
def test_geometric_jacobian_matches_pinocchio(name: str, rng: np.random.Generator) -> None:
    arm = robots.get(name)
    orc = oracle.for_arm(arm)
    qs = random_q(arm, rng, 300)
    jac = K.geometric_jacobian(arm, qs)
    for k, q in enumerate(qs):
        assert np.abs(orc.hand_jacobian(q) - jac[k]).max() <= 1e-12, (name, q.tolist())


@pytest.mark.parametrize("name", BUILTIN)
def test_partials_match_finite_differences(name: str, rng: np.random.Generator) -> None:
    arm = robots.get(name)
    q = random_q(arm, rng, 64)
    u = K.partials(arm, q)
    u3 = K.second_partials(arm, q)
    for j in range(arm.dof):
        dw = _fd(lambda x: K.link_frames(arm, x)[..., 1:, :, :], arm, q, j)  # (m, n, 4, 4)
        du = _fd(lambda x: K.partials(arm, x), arm, q, j)  # (m, n, n, 4, 4)
        assert np.abs(u[:, :, j] - dw).max() < 1e-8, (name, j)
        assert np.abs(u3[:, :, :, j] - du).max() < 1e-7, (name, j)
    # U_ij = 0 for j > i, and U_ijk is symmetric in j, k.
    assert np.all(u[:, np.triu_indices(arm.dof, 1)[0], np.triu_indices(arm.dof, 1)[1]] == 0)
    assert np.abs(u3 - np.swapaxes(u3, 2, 3)).max() < 1e-12


@pytest.mark.parametrize("name", BUILTIN)
def test_jacobians_and_velocities_match_finite_differences(name: str,
                                                           rng: np.random.Generator) -> None:
    arm = robots.get(name)
    q = random_q(arm, rng, 64)
    # Stay away from theta = ±π/2 where the angle representation breaks down.
    q = q[np.abs(np.cos(K.hand_state(arm, q).angles[:, 1])) > 0.05]
    jac = K.geometric_jacobian(arm, q)
    hj = K.hand_coordinates_jacobian(arm, q)
    for j in range(arm.dof):
        dt = _fd(lambda x: K.hand_frame(arm, x), arm, q, j)
        rot = K.hand_frame(arm, q)[:, :3, :3]
        omega = dt[:, :3, :3] @ np.swapaxes(rot, -1, -2)
        assert np.abs(jac[:, :3, j] - dt[:, :3, 3]).max() < 1e-8
        assert np.abs(jac[:, 3:, j] - np.stack([omega[:, 2, 1], omega[:, 0, 2],
                                                omega[:, 1, 0]], -1)).max() < 1e-8
        e = np.zeros(arm.dof)
        e[j] = H
        plus, minus = K.hand_state(arm, q + e), K.hand_state(arm, q - e)
        dang = plus.angles - minus.angles
        dang -= 2 * np.pi * np.round(dang / (2 * np.pi))  # phi, psi wrap at ±π
        ds = np.concatenate([plus.position - minus.position, dang], -1) / (2 * H)
        assert np.abs(hj[:, :, j] - ds).max() < 1e-6, (name, j)
    qd = rng.normal(size=q.shape)
    v = K.frame_velocities(arm, q, qd)
    dv = (K.link_frames(arm, q + H * qd) - K.link_frames(arm, q - H * qd))[:, 1:] / (2 * H)
    assert np.abs(v - dv).max() < 1e-8
    state = K.hand_state(arm, q, qd)
    assert np.abs(state.velocity - np.einsum("mij,mj->mi", jac[:, :3], qd)).max() < 1e-12
    assert np.abs(state.angle_rates - np.einsum("mij,mj->mi", hj[:, 3:], qd)).max() < 1e-10


def test_angle_convention_round_trip(rng: np.random.Generator) -> None:
    angles = np.column_stack([rng.uniform(-np.pi, np.pi, 1000), rng.uniform(-1.5, 1.5, 1000),
                              rng.uniform(-np.pi, np.pi, 1000)])
    r = K.rotation_from_rpy(angles)
    assert np.abs(K.rpy_from_rotation(r) - angles).max() < 1e-12
    # R = Rz(psi) Ry(theta) Rx(phi), about the fixed base axes.
    phi, theta, psi = 0.3, -0.4, 1.1
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(phi), -s(phi)], [0, s(phi), c(phi)]])
    ry = np.array([[c(theta), 0, s(theta)], [0, 1, 0], [-s(theta), 0, c(theta)]])
    rz = np.array([[c(psi), -s(psi), 0], [s(psi), c(psi), 0], [0, 0, 1]])
    assert np.abs(K.rotation_from_rpy(np.array([phi, theta, psi])) - rz @ ry @ rx).max() < 1e-15
    # ω = E(angles) · angle rates, checked by differentiating R along a path.
    rates = rng.normal(size=(1000, 3))
    rot = K.rotation_from_rpy
    dr = (rot(angles + H * rates) - rot(angles - H * rates)) / (2 * H)
    w = dr @ np.swapaxes(r, -1, -2)
    omega = np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], -1)
    expect = np.einsum("mij,mj->mi", K.angle_rate_matrix(angles), rates)
    assert np.abs(omega - expect).max() < 1e-8
