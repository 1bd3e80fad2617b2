"""Stored typical trajectories: the partials (CasADi AD of the recurrence)
against central finite differences of Pinocchio's M(q) and nonlinear effects,
the first-order correction's order of accuracy, and the ``typical`` controller
following a different, nearby plan on the Pinocchio plant."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import oracle, robots, typical
from dynamics.errors import InvalidRequest
from dynamics.model import Arm
from servo import audit, methods, simulate
from servo import switching_plans as sw
from servo import typical as st
from servo.reference import sample
from tests.conftest import BUILTIN

H = 1e-6  # central difference step (rad or m)


def _fd(f: object, x: np.ndarray) -> np.ndarray:
    """Central differences of f (array-valued) along each coordinate of x: (..., n)."""
    cols = [(f(x + H * e) - f(x - H * e)) / (2 * H) for e in np.eye(len(x))]  # type: ignore[operator]
    return np.stack(cols, axis=-1)


@pytest.mark.parametrize("name", BUILTIN)
def test_partials_match_finite_differences_of_pinocchio(name: str) -> None:
    arm = robots.get(name)
    pin = oracle.for_arm(arm)
    rng = np.random.default_rng(16)
    q = rng.uniform(arm.min_position, arm.max_position, (4, arm.dof))
    qd = rng.uniform(-1, 1, (4, arm.dof)) * arm.max_velocity
    d, e, dd, de_q, de_qd = typical.partials(arm, q, qd)
    for k in range(4):
        ctx = f"{name}: q={q[k]!r}, qd={qd[k]!r}"
        np.testing.assert_allclose(d[k], pin.crba(q[k]), atol=1e-10, err_msg=ctx)
        np.testing.assert_allclose(e[k], pin.nle(q[k], qd[k]), atol=1e-9, err_msg=ctx)
        checks = [(dd[k], _fd(pin.crba, q[k])),
                  (de_q[k], _fd(lambda x, k=k: pin.nle(x, qd[k]), q[k])),
                  (de_qd[k], _fd(lambda v, k=k: pin.nle(q[k], v), qd[k]))]
        for got, want in checks:
            scale = max(float(np.abs(want).max()), 1e-3)
            assert float(np.abs(got - want).max()) <= 1e-6 * scale, ctx


def test_first_order_correction_is_exact_at_the_knot_and_second_order_off_it() -> None:
    arm = robots.get("puma560")
    pin = oracle.for_arm(arm)
    rng = np.random.default_rng(3)
    q0 = rng.uniform(-1, 1, 6)
    qd0 = rng.uniform(-1, 1, 6)
    terms = typical.build(arm, np.array([0.0]), q0[None], qd0[None])
    qdd = rng.uniform(-3, 3, 6)
    np.testing.assert_allclose(terms.torque(0, q0, qd0, qdd), pin.rnea(q0, qd0, qdd), atol=1e-9)
    direction = rng.uniform(-1, 1, 12)
    errors = []
    for step in (0.04, 0.02, 0.01):
        q, qd = q0 + step * direction[:6], qd0 + 10 * step * direction[6:]
        errors.append(np.abs(terms.torque(0, q, qd, qdd) - pin.rnea(q, qd, qdd)).max())
        zeroth = np.abs(terms.torque(0, q, qd, qdd, order=0) - pin.rnea(q, qd, qdd)).max()
        assert errors[-1] < 0.2 * zeroth, (step, errors[-1], zeroth)
    # halving the distance quarters the error (second order), within 20 %
    assert 3.2 < errors[0] / errors[1] < 4.8 and 3.2 < errors[1] / errors[2] < 4.8, errors


def test_terms_round_trip_and_shapes_are_checked() -> None:
    arm = robots.get("stanford")
    plan = sw.random_plan(arm, seed=2, n_points=2)
    terms = st.terms_for_plan(arm, plan)
    assert terms.knots == len(typical.knot_times(plan.duration))
    assert np.diff(terms.times).max() <= typical.SPACING + 1e-12
    back = typical.from_arrays(terms.to_arrays())
    for f in typical.FIELDS:
        np.testing.assert_array_equal(getattr(back, f), getattr(terms, f))
    bad = {**terms.to_arrays(), "bias_dq": [[0.0]]}
    with pytest.raises(InvalidRequest) as exc:
        typical.from_arrays(bad)
    assert exc.value.pointer == "/bias_dq"
    with pytest.raises(InvalidRequest):
        typical.knot_times(100.0, 1e-4)


def _nearby(arm: Arm, seed: int, delta: float) -> tuple[list[np.ndarray], list[np.ndarray]]:
    points = sw.random_points(arm, seed, 4)
    rng = np.random.default_rng(seed + 100)
    moved = [np.clip(p + delta * rng.uniform(-1, 1, arm.dof), arm.min_position,
                     arm.max_position) for p in points]
    return points, moved


def test_typical_controller_follows_a_nearby_plan() -> None:
    arm = robots.get("puma560")
    points, moved = _nearby(arm, 4, 0.02)
    terms = st.terms_for_plan(arm, sw.within_effort(arm, points, rest_at=(1,)))
    ref = sample(sw.within_effort(arm, moved, rest_at=(1,)), hold=0.1)
    errors = {}
    for order in (1, 0):
        ctl = methods.make("typical", arm, ref, typical=terms, order=order)
        rec = audit.audited(ctl)
        log = simulate.simulate(arm, ctl)
        errors[order] = max(audit.torque_error(ctl, rec)["torque_error_max"])
        assert log.evaluations == ctl.fallbacks == 0  # type: ignore[attr-defined]
        assert log.precomputed == 0  # the terms came with the typical trajectory
        assert np.abs(log.error).max() < 2e-2, order
    assert errors[1] < 0.3 * errors[0], errors  # the correction pays


def test_far_from_the_typical_it_falls_back_to_full_evaluations() -> None:
    arm = robots.get("puma560")
    points, moved = _nearby(arm, 4, 0.5)
    terms = st.terms_for_plan(arm, sw.within_effort(arm, points))
    ref = sample(sw.within_effort(arm, moved), hold=0.1)
    ctl = methods.make("typical", arm, ref, typical=terms)
    log = simulate.simulate(arm, ctl)
    assert ctl.fallbacks > 0.5 * ref.steps  # type: ignore[attr-defined]
    assert log.evaluations == ctl.fallbacks  # type: ignore[attr-defined]
    assert np.abs(log.error).max() < 1e-3
    assert log.extra["distance_max"] > 1.0


def test_typical_of_another_arm_is_refused() -> None:
    puma, stanford = robots.get("puma560"), robots.get("stanford")
    terms = st.terms_for_plan(stanford, sw.random_plan(stanford, seed=1, n_points=2))
    ref = sample(sw.random_plan(puma, seed=1, n_points=2))
    with pytest.raises(InvalidRequest) as exc:
        methods.make("typical", puma, ref, typical=terms)
    assert exc.value.pointer == "/typical"


def test_compiled_search_and_correction_equal_the_references() -> None:
    from servo import jit
    from servo.typical import _correct, _nearest

    arm = robots.get("ur5")
    terms = st.terms_for_plan(arm, sw.random_plan(arm, seed=4, n_points=3))
    rng = np.random.default_rng(9)
    out = np.empty(arm.dof)
    for _ in range(40):
        k0 = int(rng.integers(terms.knots))
        q = terms.q[k0] + rng.normal(0, 0.05, arm.dof)
        qd = terms.qd[k0] + rng.normal(0, 0.5, arm.dof)
        qdd = rng.uniform(-3, 3, arm.dof)
        ctx = f"q={q!r}, qd={qd!r}"
        dist = terms.distance(q, qd)
        k, d = jit.compiled(_nearest)(terms.q, terms.qd, terms.radius_q, terms.radius_qd, 0,
                                      terms.knots, q, qd)
        assert k == int(np.argmin(dist)) and d == pytest.approx(dist.min(), rel=1e-15), ctx
        jit.compiled(_correct)(terms.q, terms.qd, terms.D, terms.E, terms.dD_dq, terms.dE_dq,
                               terms.dE_dqd, k, q, qd, qdd, out)
        want = terms.torque(k, q, qd, qdd)
        np.testing.assert_allclose(out, want, rtol=1e-12, atol=1e-12 * np.abs(want).max(),
                                   err_msg=ctx)
