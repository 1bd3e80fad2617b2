"""The result shape: ``chain`` (exact constant-acceleration chaining) and
``Trajectory.at_time``/``sample`` against hand-integrated closed forms."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from planners.motion import Plan, Segment, Trajectory, chain

A, T, Q0 = 2.0, 0.75, 0.3  # one joint: +A for T s, then -A for T s, from rest at Q0


def _bang_bang(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed form of the rest-to-rest bang-bang motion, held outside [0, 2T]."""
    t = np.asarray(t, float)
    up, down = t <= T, (t > T) & (t <= 2 * T)
    r = 2 * T - t
    q = np.where(t < 0, Q0, np.where(up, Q0 + 0.5 * A * t * t,
                                     np.where(down, Q0 + A * T * T - 0.5 * A * r * r,
                                              Q0 + A * T * T)))
    qd = np.where(t < 0, 0.0, np.where(up, A * t, np.where(down, A * r, 0.0)))
    qdd = np.where((t >= 0) & (t < T), A, np.where((t >= T) & (t < 2 * T), -A, 0.0))
    return q, qd, qdd


def _bang_bang_trajectory() -> Trajectory:
    segs = chain(np.array([Q0]), np.array([0.0]), np.array([T, T]), np.array([[A], [-A]]))
    return Plan("test", "ok", segs, [0.0, 2 * T]).trajectory()


def test_chain_rest_to_rest_matches_the_closed_form() -> None:
    segs = chain(np.array([Q0]), np.array([0.0]), np.array([T, T]), np.array([[A], [-A]]))
    assert [s.t for s in segs] == [0.0, T]
    assert segs[1].q[0] == pytest.approx(Q0 + 0.5 * A * T * T, abs=1e-15)
    assert segs[1].qd[0] == pytest.approx(A * T, abs=1e-15)
    q_end, qd_end = segs[-1].end_state()
    assert q_end[0] == pytest.approx(Q0 + A * T * T, abs=1e-15)
    assert qd_end[0] == pytest.approx(0.0, abs=1e-15)


def test_at_time_matches_the_closed_form_inside_before_and_after() -> None:
    traj = _bang_bang_trajectory()
    t = np.concatenate([[-1.0, -1e-9], np.linspace(0.0, 2 * T, 41), [2 * T + 1e-9, 5.0]])
    q, qd, qdd = traj.at_time(t)
    eq, eqd, eqdd = _bang_bang(t)
    np.testing.assert_allclose(q[:, 0], eq, atol=1e-14, err_msg=str(t))
    np.testing.assert_allclose(qd[:, 0], eqd, atol=1e-14, err_msg=str(t))
    np.testing.assert_array_equal(qdd[:, 0], eqdd, err_msg=str(t))
    q1, qd1, qdd1 = traj.at_time(0.4)  # a scalar time gives (n,) arrays
    assert q1.shape == qd1.shape == qdd1.shape == (1,)
    assert q1[0] == pytest.approx(_bang_bang(np.array(0.4))[0], abs=1e-15)


def test_sample_includes_the_final_time_and_matches_the_closed_form() -> None:
    traj = _bang_bang_trajectory()
    times, q, qd, _ = traj.sample(0.1)
    assert times[0] == 0.0 and times[-1] == 2 * T
    np.testing.assert_allclose(np.diff(times)[:-1], 0.1, atol=1e-12)
    np.testing.assert_allclose(q[:, 0], _bang_bang(times)[0], atol=1e-14)
    np.testing.assert_allclose(qd[:, 0], _bang_bang(times)[1], atol=1e-14)
    for bad in (0.0, -0.1, float("nan"), float("inf")):
        with pytest.raises(ValueError):
            traj.sample(bad)


@pytest.mark.parametrize("seed", range(5))
def test_chain_is_contiguous_and_exact(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, s = 3, 12
    q0, qd0 = rng.normal(size=n), rng.normal(size=n)
    h = rng.uniform(0.01, 0.5, s)
    h[[2, 7]] = 0.0  # dropped
    a = rng.normal(size=(s, n)) * 3
    a[5] = a[4]  # merged with the piece before
    t0 = 1.25
    segs = chain(q0, qd0, h, a, t0)
    where = f"seed {seed}: q0={q0.tolist()} qd0={qd0.tolist()} h={h.tolist()}"
    assert len(segs) == s - 3, where
    assert segs[0].t == t0 and all(sg.duration > 0 for sg in segs), where
    for prev, nxt in itertools.pairwise(segs):
        assert nxt.t == pytest.approx(prev.t + prev.duration, abs=1e-15), where
        q_end, qd_end = prev.end_state()
        np.testing.assert_allclose(nxt.q, q_end, atol=1e-15, err_msg=where)
        np.testing.assert_allclose(nxt.qd, qd_end, atol=1e-15, err_msg=where)
    # Independent closed form: q(T) = q0 + qd0 T + sum_i a_i (h_i^2 / 2 + h_i (T - t_{i+1})).
    ends = np.cumsum(h)
    total = ends[-1]
    q_exp = q0 + qd0 * total + ((0.5 * h * h + h * (total - ends))[:, None] * a).sum(axis=0)
    qd_exp = qd0 + (h[:, None] * a).sum(axis=0)
    q_end, qd_end = segs[-1].end_state()
    np.testing.assert_allclose(q_end, q_exp, rtol=1e-12, atol=1e-12, err_msg=where)
    np.testing.assert_allclose(qd_end, qd_exp, rtol=1e-12, atol=1e-12, err_msg=where)
    assert segs[-1].t + segs[-1].duration == pytest.approx(t0 + total, abs=1e-12), where


@pytest.mark.parametrize("dt", [0.1, 0.05, 0.01, 0.003])
def test_sample_times_increase_when_the_duration_is_a_multiple_of_dt(dt: float) -> None:
    """k·dt in floating point can exceed what arange(0, k·dt, dt) stops short of:
    the final time must then not be repeated (a zero-length last interval)."""
    for k in range(1, 400):
        h = k * dt
        segs = chain(np.array([0.0]), np.array([0.0]), np.array([h]), np.array([[1.0]]))
        times = Plan("test", "ok", segs, [0.0, h]).trajectory().sample(dt)[0]
        steps = np.diff(times)
        where = f"k={k} dt={dt} duration={h!r} last steps={steps[-3:].tolist()}"
        assert times[-1] == h and len(times) == k + 1, where
        assert np.all(steps > 0.5 * dt) and np.all(steps < dt * (1 + 1e-6)), where


def test_chain_of_nothing_and_a_trajectory_of_nothing() -> None:
    assert chain(np.zeros(2), np.zeros(2), np.zeros(3), np.ones((3, 2))) == []
    with pytest.raises(ValueError):
        Trajectory(Plan("test", "ok"))
    assert Plan.failed("test", "failed", "why").duration == 0.0


def test_segment_state_at_is_the_constant_acceleration_integral() -> None:
    seg = Segment(0.0, 2.0, np.array([1.0, -1.0]), np.array([0.5, 0.0]), np.array([-1.0, 3.0]))
    q, qd = seg.state_at(np.array([0.0, 1.0, 2.0]))
    np.testing.assert_allclose(q, [[1.0, -1.0], [1.0, 0.5], [0.0, 5.0]], atol=1e-15)
    np.testing.assert_allclose(qd, [[0.5, 0.0], [-0.5, 3.0], [-1.5, 6.0]], atol=1e-15)


def test_jsonable_gives_strict_json_with_the_values_kept() -> None:
    import json

    from service.codec import jsonable

    tree = {1: np.array([1.5, np.nan]), "b": (np.float32(2.5), np.int64(3), np.bool_(True)),
            "c": [float("inf"), -np.inf, None, "s", False], "d": {"e": object}}
    out = json.loads(json.dumps(jsonable(tree), allow_nan=False))
    assert out == {"1": [1.5, "nan"], "b": [2.5, 3, True], "c": ["inf", "-inf", None, "s", False],
                   "d": {"e": str(object)}}
    assert type(out["b"][1]) is int and type(out["b"][2]) is bool
