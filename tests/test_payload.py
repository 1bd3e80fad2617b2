"""Payload models, the negligibility rule and identification (section IV)."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import oracle, payload, recurrence, robots
from dynamics.errors import InvalidRequest
from dynamics.model import Arm, Body

TRUE = payload.from_inertia(1.2, [0.01, -0.02, 0.08],
                            [[0.004, 0.0003, 0.0], [0.0003, 0.005, 0.0001],
                             [0.0, 0.0001, 0.002]])


def _oracle_delta(arm: Arm, body: Body, q: np.ndarray, qd: np.ndarray,
                  qdd: np.ndarray) -> np.ndarray:
    with_p, without = oracle.for_arm(arm.with_payload(body)), oracle.for_arm(arm)
    return np.array([with_p.rnea(a, b, c) - without.rnea(a, b, c)
                     for a, b, c in zip(q, qd, qdd, strict=True)])


@pytest.mark.parametrize("name", ["puma560", "stanford"])
def test_regressor_matches_pinocchio_difference(name: str) -> None:
    arm = robots.get(name)
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.uniform(-1.5, 1.5, (3, 200, arm.dof))
    q[:, 2] = np.clip(q[:, 2], arm.min_position[2], arm.max_position[2])
    got = payload.regressor(arm, q, qd, qdd) @ payload.parameters(TRUE)
    ref = _oracle_delta(arm, TRUE, q, qd, qdd)
    np.testing.assert_allclose(got, ref, atol=1e-9, err_msg=f"q[0]={q[0].tolist()}")


def test_shape_models() -> None:
    point = payload.from_dimensions(0.5, 0.3, "point")
    np.testing.assert_array_equal(point.inertia, np.zeros((3, 3)))
    rod = payload.from_dimensions(0.6, 0.5, "rod", axis=(1, 0, 0))
    np.testing.assert_allclose(np.diag(rod.inertia), [0, 0.6 * 0.25 / 12, 0.6 * 0.25 / 12])
    block = payload.from_dimensions(2.0, 0.1, "block", com=(0, 0, 0.05))
    np.testing.assert_allclose(block.inertia, 2.0 * 0.01 / 6 * np.eye(3))
    np.testing.assert_allclose(block.com, [0, 0, 0.05])
    with pytest.raises(InvalidRequest):
        payload.from_dimensions(1.0, 0.1, "sphere")
    with pytest.raises(InvalidRequest):
        payload.from_dimensions(1.0, -0.1, "rod")


def test_negligible_rule() -> None:
    arm = robots.get("puma560")
    ball = payload.from_dimensions(0.0027, 0.04, "point", com=(0, 0, 0.05))  # ping-pong ball
    heavy = payload.from_dimensions(1.0, 0.2, "block", com=(0, 0, 0.05))
    assert payload.negligible(arm, ball)
    assert not payload.negligible(arm, heavy)
    # torque_change equals the Pinocchio difference at the same states.
    rng = np.random.default_rng(0)
    lo, hi = np.clip(arm.min_position, -np.pi, np.pi), np.clip(arm.max_position, -np.pi, np.pi)
    q = rng.uniform(lo, hi, (64, 6))
    qdd = rng.choice([-1.0, 1.0], (64, 6)) * arm.max_acceleration
    ref = np.max(np.abs(_oracle_delta(arm, heavy, q, 0 * q, qdd)) / arm.max_effort)
    assert payload.torque_change(arm, heavy) == pytest.approx(ref, rel=1e-9)


def _samples(poses: int, seed: int = 1) -> tuple[payload.Samples, Arm]:
    arm = robots.get("puma560")
    q0 = np.random.default_rng(seed).uniform(-1.5, 1.5, (poses, 6))
    return payload.excitation(arm, q0, oracle.for_arm(arm.with_payload(TRUE)).aba), arm


def test_identification_exact_without_noise() -> None:
    s, arm = _samples(3)
    pi, rank = payload.identify_parameters(arm, s)
    assert rank == 10
    np.testing.assert_allclose(pi, payload.parameters(TRUE), atol=1e-10)
    body = payload.identify(arm, s.q, s.qd, s.qdd, s.tau)
    assert body.mass == pytest.approx(TRUE.mass, abs=1e-10)
    np.testing.assert_allclose(body.com, TRUE.com, atol=1e-10)
    np.testing.assert_allclose(body.inertia, TRUE.inertia, atol=1e-10)


def test_identification_with_torque_noise() -> None:
    """σ = 1 mN·m on every applied force, 10 poses x 7 kicks: measured errors
    7e-5 kg, 7e-6 m, 3e-6 kg·m²; asserted with a margin of ~5."""
    s, arm = _samples(10)
    noisy = s.tau + np.random.default_rng(2).normal(0.0, 1e-3, s.tau.shape)
    body = payload.identify(arm, s.q, s.qd, s.qdd, noisy)
    assert abs(body.mass - TRUE.mass) < 5e-4
    assert np.max(np.abs(body.com - TRUE.com)) < 5e-5
    assert np.max(np.abs(body.inertia - TRUE.inertia)) < 2e-5


def test_too_few_samples_raise() -> None:
    s, arm = _samples(1)
    with pytest.raises(InvalidRequest):
        payload.identify(arm, s.q[:1], s.qd[:1], s.qdd[:1], s.tau[:1])


def test_identified_payload_predicts_torques() -> None:
    s, arm = _samples(2)
    body = payload.identify(arm, s.q, s.qd, s.qdd, s.tau)
    rng = np.random.default_rng(9)
    q, qd, qdd = rng.uniform(-1, 1, (3, 20, 6))
    full = robots.get("puma560").with_payload(TRUE)
    np.testing.assert_allclose(recurrence.torques(arm.with_payload(body), q, qd, qdd),
                               recurrence.torques(full, q, qd, qdd), atol=1e-8)
