"""Inverse kinematics round trips, branch counts, singularities, limits and
the two rate methods (Whitney's and the paper's finite difference)."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import ik, ik_closed, robots
from dynamics import kinematics as K
from dynamics.errors import InvalidRequest, SingularConfiguration, UnreachablePose
from dynamics.model import Arm
from tests.conftest import random_q


def _pose_err(arm: Arm, q: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Independent of ik.pose_error: max |T(q) − target| over the 4x4 entries."""
    return np.abs(K.hand_frame(arm, q) - target).max(axis=(-1, -2))


@pytest.mark.parametrize("name", ["puma560", "stanford"])
def test_closed_form_round_trip_10k(name: str, rng: np.random.Generator) -> None:
    arm = robots.get(name)
    qs = random_q(arm, rng, 10_000)
    hs = K.hand_state(arm, qs)
    sols = ik.solve_many(arm, hs.position, hs.angles)
    counts = np.array([len(s) for s in sols])
    assert counts.min() >= 1, qs[counts == 0][:3].tolist()
    flat = np.concatenate([np.array(s) for s in sols])
    owner = np.repeat(np.arange(len(qs)), counts)
    err = _pose_err(arm, flat, hs.transform[owner])
    assert err.max() <= 1e-9, (name, qs[owner[np.argmax(err)]].tolist(), err.max())
    inside = (flat >= arm.min_position) & (flat <= arm.max_position)
    assert inside.all(), qs[owner[~inside.all(-1)]][:3].tolist()
    diff = np.abs(ik.joint_difference(arm, flat, qs[owner])).max(axis=-1)
    best = np.full(len(qs), np.inf)
    np.minimum.at(best, owner, diff)
    assert best.max() < 1e-7, (name, qs[np.argmax(best)].tolist(), best.max())


@pytest.mark.parametrize("name", ["puma560", "stanford"])
def test_solve_nearest_first_returns_the_configuration(name: str,
                                                       rng: np.random.Generator) -> None:
    arm = robots.get(name)
    for q in random_q(arm, rng, 300):
        hs = K.hand_state(arm, q)
        sols = ik.solve(arm, hs.position, hs.angles, near=q)
        assert np.abs(sols[0] - q).max() < 1e-7, q.tolist()
        dist = [np.linalg.norm(s - q) for s in sols]
        assert dist == sorted(dist)


@pytest.mark.parametrize("name", ["puma560", "stanford"])
def test_closed_form_has_eight_distinct_branches(name: str, rng: np.random.Generator) -> None:
    """Without joint limits a generic pose has 8 solutions: shoulder, elbow, wrist flip."""
    arm = robots.get(name)
    geom = ik_closed.decoupled(arm)
    assert geom is not None
    qs = random_q(arm, rng, 500)
    target = K.hand_frame(arm, qs)
    q8, ok = ik_closed.solve_closed(geom, target, qs)
    assert ok.all()
    assert _pose_err(arm, q8, target[:, None]).max() < 1e-9
    for k in range(len(qs)):
        d = np.abs(ik.joint_difference(arm, q8[k, :, None], q8[k, None, :])).max(-1)
        assert np.sort(d, axis=None)[8] > 1e-6, qs[k].tolist()  # only the diagonal is ~0


def test_closed_form_is_used_only_where_it_applies() -> None:
    assert ik_closed.decoupled(robots.get("puma560")) is not None
    assert ik_closed.decoupled(robots.get("ur5")) is None  # no spherical wrist
    assert ik_closed.decoupled(robots.get("panda")) is None  # 7 joints
    assert ik_closed.wrist_point(robots.get("ur5")) is None


def test_wrist_singularity_gives_a_valid_solution() -> None:
    arm = robots.get("puma560")
    q = np.array([0.3, 0.5, -0.6, 0.7, 0.0, 0.2])
    hs = K.hand_state(arm, q)
    for near in (q, np.array([0.3, 0.5, -0.6, -1.2, 0.0, 0.2])):
        sols = ik.solve(arm, hs.position, hs.angles, near=near)
        assert np.all(np.isfinite(sols[0]))
        assert _pose_err(arm, np.array(sols), hs.transform).max() < 1e-9
        assert sols[0][3] == pytest.approx(near[3], abs=1e-9)  # q4 = near's
        assert sols[0][3] + sols[0][5] == pytest.approx(q[3] + q[5], abs=1e-9)


def test_solutions_are_shifted_by_two_pi_into_the_limits() -> None:
    arm = robots.get("puma560")  # joint 6 spans ±4.64 rad
    q = np.array([0.1, 0.6, -0.8, 0.3, 0.9, 2.0])
    hs = K.hand_state(arm, q)
    near = q.copy()
    near[5] -= 2 * np.pi
    sols = ik.solve(arm, hs.position, hs.angles, near=near)
    assert sols[0][5] == pytest.approx(2.0 - 2 * np.pi, abs=1e-9)
    assert np.abs(sols[0][:5] - q[:5]).max() < 1e-9


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_numeric_ik_round_trip(name: str, rng: np.random.Generator) -> None:
    arm = robots.get(name)
    qs = random_q(arm, rng, 100)
    hs = K.hand_state(arm, qs)
    for k, q in enumerate(qs):
        near = None if k % 2 else np.clip(q + rng.normal(0, 0.05, arm.dof), arm.min_position,
                                          arm.max_position)
        sols = np.array(ik.solve(arm, hs.position[k], hs.angles[k], near=near))
        assert np.all(_pose_err(arm, sols, hs.transform[k]) <= 1e-9), (name, q.tolist())
        assert np.all((sols >= arm.min_position) & (sols <= arm.max_position))
        if near is not None and name == "ur5":  # non-redundant: the nearest is q itself
            assert np.abs(sols[0] - q).max() < 1e-6, q.tolist()


@pytest.mark.parametrize("name", ["puma560", "stanford", "ur5"])
def test_unreachable_pose_raises(name: str) -> None:
    arm = robots.get(name)
    with pytest.raises(UnreachablePose) as err:
        ik.solve(arm, np.array([5.0, 0.0, 0.0]), np.zeros(3))
    assert err.value.values["position"] == [5.0, 0.0, 0.0]
    assert err.value.values["angles"] == [0.0, 0.0, 0.0]


def test_pose_reachable_only_outside_limits_is_unreachable() -> None:
    arm = robots.get("puma560")
    q = np.array([0.0, 0.5, -0.5, 0.0, 0.5, 0.0])
    q[1] = -1.2  # below joint 2's lower limit (−0.7854)
    hs = K.hand_state(arm, q)
    sols = ik.solve_many(arm, hs.position, hs.angles)[0]
    assert all(np.all((s >= arm.min_position) & (s <= arm.max_position)) for s in sols)
    assert all(np.abs(ik.joint_difference(arm, s, q)).max() > 1e-6 for s in sols)


def test_bad_inputs() -> None:
    arm = robots.get("puma560")
    with pytest.raises(InvalidRequest):
        ik.solve(arm, np.array([np.nan, 0, 0]), np.zeros(3))
    with pytest.raises(InvalidRequest):
        ik.solve(arm, np.zeros(2), np.zeros(3))
    with pytest.raises(InvalidRequest):
        ik.solve(arm, np.array([0.5, 0, 0.5]), np.zeros(3), near=np.zeros(5))
    with pytest.raises(InvalidRequest):
        ik.finite_difference_rate(arm, np.zeros(6), np.zeros(3), np.zeros(3), dt=0.0)


@pytest.mark.parametrize("name", ["puma560", "stanford", "ur5", "panda"])
def test_resolved_rate_against_finite_differences_of_fk(name: str,
                                                        rng: np.random.Generator) -> None:
    arm = robots.get(name)
    h = 1e-6
    checked = 0
    for q in random_q(arm, rng, 30):
        v, rates = rng.normal(0, 0.1, 3), rng.normal(0, 0.1, 3)
        try:
            qd = ik.resolved_rate(arm, q, v, rates)
        except SingularConfiguration:
            continue
        checked += 1
        plus, minus = K.hand_state(arm, q + h * qd), K.hand_state(arm, q - h * qd)
        dang = plus.angles - minus.angles
        dang -= 2 * np.pi * np.round(dang / (2 * np.pi))
        sdot = np.concatenate([plus.position - minus.position, dang]) / (2 * h)
        scale = 1 + np.abs(qd).max()
        assert np.abs(sdot - np.concatenate([v, rates])).max() < 1e-6 * scale, q.tolist()
        if arm.dof > 6:  # minimum norm: no component in the null space of J
            jac = K.hand_coordinates_jacobian(arm, q)
            null = np.linalg.svd(jac)[2][-1]
            assert abs(null @ qd) < 1e-9 * scale
    # random configurations are almost never singular: most must have been checked
    assert checked >= 25, f"{name}: only {checked} of 30 random configurations checked"


def test_resolved_rate_singularity_policy() -> None:
    arm = robots.get("puma560")
    q = np.array([0.3, 0.5, -0.6, 0.7, 0.0, 0.2])  # q5 = 0: axes 4 and 6 aligned
    with pytest.raises(SingularConfiguration) as err:
        ik.resolved_rate(arm, q, np.array([0.1, 0, 0]), np.zeros(3))
    assert err.value.values["sigma_min"] < 1e-9 * err.value.values["sigma_max"]
    qd = ik.resolved_rate(arm, q, np.array([0.1, 0, 0]), np.zeros(3), damping=1e-3)
    assert np.all(np.isfinite(qd))
    # theta = ±π/2 (hand x axis along −z0) makes the angle representation singular.
    q0 = np.array([0.1, 0.6, -0.8, 0.3, 0.9, 0.2])
    q_up = ik.solve(arm, K.hand_state(arm, q0).position, np.array([0.0, np.pi / 2, 0.0]),
                    near=q0)[0]
    with pytest.raises(SingularConfiguration, match="theta"):
        ik.resolved_rate(arm, q_up, np.zeros(3), np.zeros(3))


@pytest.mark.parametrize("name", ["puma560", "stanford", "ur5"])
def test_finite_difference_rate_converges_to_whitney(name: str,
                                                     rng: np.random.Generator) -> None:
    arm = robots.get(name)
    lo, hi = arm.min_position, arm.max_position
    q = lo + (hi - lo) * rng.uniform(0.3, 0.7, arm.dof)
    v, rates = np.array([0.05, -0.03, 0.02]), np.array([0.1, -0.05, 0.08])
    whitney = ik.resolved_rate(arm, q, v, rates)
    errs = [np.abs(ik.finite_difference_rate(arm, q, v, rates, dt) - whitney).max()
            for dt in (1e-2, 1e-3, 1e-4)]
    assert errs[2] < errs[1] < errs[0], errs
    assert 3 < errs[0] / errs[1] < 30 and 3 < errs[1] / errs[2] < 30, errs  # O(dt)
    assert errs[2] < 1e-3 * (1 + np.abs(whitney).max()), errs
