"""One joint in the phase plane: closed-form cases, an independent LP check of
minimum time and of the infeasible-duration gap, profiles of duration T."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog

from planners.switching import profile as phase_scalar
from tests.reference import phase, scalar


def _random_cases(rng: np.random.Generator, n: int) -> tuple[np.ndarray, ...]:
    vmax = rng.uniform(0.5, 3, n)
    vmin = -vmax * rng.uniform(0.3, 1.5, n)
    amax = rng.uniform(0.5, 10, n)
    amin = -amax * rng.uniform(0.3, 1.5, n)
    v0, v1 = rng.uniform(vmin, vmax), rng.uniform(vmin, vmax)
    v0[::5] = 0
    v1[::7] = 0
    v0[::11] = vmax[::11]
    v1[::13] = vmin[::13]
    x1 = rng.normal(0, 1, n) * rng.choice([1e-9, 1e-3, 0.1, 1, 3], n)
    x1[::17] = 0
    return np.zeros(n), v0, x1, v1, vmin, vmax, amin, amax


def _fmt(case: tuple[np.ndarray, ...], i: int) -> str:
    names = ("x0", "v0", "x1", "v1", "vmin", "vmax", "amin", "amax")
    return ", ".join(f"{k}={float(np.asarray(c)[i])!r}" for k, c in zip(names, case, strict=True))


@pytest.mark.parametrize(("D", "a", "vmax", "expected"), [
    (1.0, 2.0, 10.0, 2 * np.sqrt(1.0 / 2.0)),  # triangle
    (4.0, 1.0, 1.0, 4.0 / 1.0 + 1.0 / 1.0),  # trapezoid: D/vmax + vmax/a
    (-4.0, 1.0, 1.0, 5.0),  # the same backwards
    (0.0, 1.0, 1.0, 0.0),  # zero-length move at rest
])
def test_rest_to_rest_closed_form(D: float, a: float, vmax: float, expected: float) -> None:
    t = phase.min_time(0.0, 0.0, D, 0.0, -vmax, vmax, -a, a)
    assert t == pytest.approx(expected, rel=1e-14, abs=1e-15)


def test_asymmetric_acceleration_closed_form() -> None:
    # accelerate at 2, brake at 0.5: D = vp²/4 + vp² = 1.25 vp²
    D = 5.0
    vp = np.sqrt(D / 1.25)
    t = phase.min_time(0.0, 0.0, D, 0.0, -100, 100, -0.5, 2.0)
    assert t == pytest.approx(vp / 2 + vp / 0.5, rel=1e-14)


def test_overshoot_and_come_back() -> None:
    # v0 = 2 towards a goal 0.1 ahead, a = 1: stop 2 ahead (2 s), come back 1.9 rest-to-rest
    t = phase.min_time(0.0, 2.0, 0.1, 0.0, -10, 10, -1, 1)
    assert t == pytest.approx(2.0 + 2 * np.sqrt(1.9), rel=1e-14)
    # mirrored: negative velocity, negative move
    t = phase.min_time(0.0, -2.0, -0.1, 0.0, -10, 10, -1, 1)
    assert t == pytest.approx(2.0 + 2 * np.sqrt(1.9), rel=1e-14)


def test_at_the_velocity_bound() -> None:
    assert phase.min_time(0.0, 1.5, 3.0, 1.5, -1.5, 1.5, -2, 2) == pytest.approx(2.0, rel=1e-14)
    # from the bound to rest: coast then brake (brake takes 0.75 s, 0.5625 m)
    t = phase.min_time(0.0, 1.5, 3.0, 0.0, -1.5, 1.5, -2, 2)
    assert t == pytest.approx((3.0 - 0.5625) / 1.5 + 0.75, rel=1e-14)


def test_zero_length_moves() -> None:
    # already there, moving at the wanted velocity: zero time
    assert phase.min_time(0.0, 1.0, 0.0, 1.0, -1, 1, -1, 1) == 0.0
    # at the goal but moving: brake (0.5 ahead, 1 s), come back rest-to-rest
    t = phase.min_time(0.0, 1.0, 0.0, 0.0, -1, 1, -1, 1)
    assert t == pytest.approx(1.0 + 2 * np.sqrt(0.5), rel=1e-14)


def test_closed_form_equals_piecewise_family() -> None:
    rng = np.random.default_rng(1)
    case = _random_cases(rng, 100_000)
    t_min, _, _ = phase.feasible_durations(phase.pieces(*case))
    closed = phase.min_time(*case)
    err = np.abs(t_min - closed) / (1 + closed)
    i = int(np.argmax(err))
    assert err[i] < 1e-12, _fmt(case, i)


def _lp_feasible(T: float, x0: float, v0: float, x1: float, v1: float, vmin: float,
                 vmax: float, amin: float, amax: float, *, steps: int = 240) -> bool:
    """Independent check: piecewise-constant accelerations on a uniform grid,
    linear constraints, HiGHS. Feasible here implies feasible in truth."""
    if T == 0:
        return x0 == x1 and v0 == v1
    h = T / steps
    # v_k = v0 + h sum_{i<k} a_i ;  x(T) = x0 + v0 T + h² sum_i (steps - i - 1/2) a_i
    lower = np.tril(np.ones((steps, steps))) * h
    a_eq = np.vstack([np.full(steps, h), h * h * (steps - np.arange(steps) - 0.5)])
    b_eq = np.array([v1 - v0, x1 - x0 - v0 * T])
    a_ub = np.vstack([lower, -lower])
    b_ub = np.concatenate([np.full(steps, vmax - v0), np.full(steps, v0 - vmin)])
    res = linprog(np.zeros(steps), A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq,
                  bounds=[(amin, amax)] * steps, method="highs")
    return bool(res.status == 0)


def test_minimum_time_against_lp() -> None:
    rng = np.random.default_rng(2)
    case = _random_cases(rng, 40)
    t_min = phase.min_time(*case)
    checked = 0
    for i in range(40):
        args = [float(c[i]) for c in case]
        if t_min[i] < 1e-3:
            continue
        checked += 1
        assert not _lp_feasible(float(t_min[i]) * (1 - 2e-3), *args), _fmt(case, i)
        lo, hi = phase.infeasible_interval(*args)
        above = float(t_min[i]) * (1 + 2e-2)
        if lo < above < hi:
            above = float(hi) * 1.02
        assert _lp_feasible(above, *args), _fmt(case, i)
    assert checked >= 30  # the loop must not skip (nearly) every case


def test_gap_exists_and_matches_lp() -> None:
    # v0 = v1 = 1, a tiny move: fast (pass at speed) or slow (reverse): in between, nothing
    args = (0.0, 1.0, 0.2, 1.0, -2.0, 2.0, -1.0, 1.0)
    lo, hi = phase.infeasible_interval(*args)
    t_min = phase.min_time(*args)
    assert t_min < lo < hi
    # forward branch ends at a bang-bang trough vt = sqrt(1 - 0.2) (t = 2 (1 - vt))
    vt = np.sqrt(0.8)
    assert lo == pytest.approx(2 * (1 - vt), rel=1e-12)
    assert hi == pytest.approx(2 * (1 + vt), rel=1e-12)  # through -vt
    assert not _lp_feasible(0.5 * (lo + hi), *args)
    assert _lp_feasible(float(lo) * 0.99, *args)
    assert _lp_feasible(float(hi) * 1.01, *args)


def test_random_gaps_against_lp() -> None:
    rng = np.random.default_rng(3)
    case = _random_cases(rng, 20_000)
    lo, hi = phase.infeasible_interval(*case)
    wide = np.flatnonzero((hi - lo) > 0.05 * (1 + hi))[:12]
    assert wide.size >= 5
    for i in wide:
        args = [float(c[i]) for c in case]
        assert not _lp_feasible(0.5 * (lo[i] + hi[i]), *args), _fmt(case, int(i))
        assert not _lp_feasible(lo[i] + 0.02 * (hi[i] - lo[i]), *args), _fmt(case, int(i))
        assert _lp_feasible(hi[i] + 0.02 * (hi[i] - lo[i]), *args), _fmt(case, int(i))


@pytest.mark.parametrize("factor", [0.0, 1e-9, 1e-3, 0.3, 2.0, 50.0])
def test_profiles_of_duration_t_are_exact(factor: float) -> None:
    rng = np.random.default_rng(4)
    case = _random_cases(rng, 100_000)
    x0, v0, x1, v1, vmin, vmax, amin, amax = case
    p = phase.pieces(*case)
    t_min, lo, hi = phase.feasible_durations(p)
    T = t_min * (1 + factor) + factor
    T = np.where((lo < T) & (hi > T), hi, T)
    prof = phase.profile_from(p, T)
    x, v = phase.end_state(x0, v0, prof)
    scale = 1 + np.abs(x1) + np.abs(v0) * T + amax * T * T
    err = np.maximum(np.abs(x - x1) / scale, np.abs(v - v1) / (vmax - vmin))
    err = np.maximum(err, np.abs(prof.duration - T) / (1 + T))
    i = int(np.argmax(err))
    assert err[i] < 1e-12, _fmt(case, i) + f", T={T[i]!r}"
    assert np.all((prof.t1 >= 0) & (prof.t2 >= 0) & (prof.t3 >= 0))
    assert np.all((prof.vc <= vmax) & (prof.vc >= vmin))
    assert np.all(np.isin(prof.a1, (amin, amax)) | (prof.t1 == 0))


def test_profile_prefers_the_straight_line_velocity() -> None:
    # rest to rest, long duration: the coast velocity is close to D/T
    prof = phase.profile(10.0, 0.0, 0.0, 1.0, 0.0, -1, 1, -5, 5)
    assert float(prof.vc) == pytest.approx(0.1, rel=0.01)
    assert float(prof.t2) > 9.9


def test_closed_form_gap_matches_the_family() -> None:
    rng = np.random.default_rng(6)
    case = _random_cases(rng, 300_000)
    lo, hi = phase.infeasible_interval(*case)
    _, glo, ghi = phase.feasible_durations(phase.pieces(*case))
    g1, g2 = hi > lo, ghi > glo
    assert np.array_equal(g1, g2)
    assert np.allclose(lo[g1], glo[g1], rtol=1e-12) and np.allclose(hi[g1], ghi[g1], rtol=1e-12)


@pytest.mark.parametrize("eps", [0.0, 1e-12, 1e-10, 1e-8])
def test_near_duplicate_states_are_consistent(eps: float) -> None:
    """Tiny moves at almost equal velocities (the forward branch shrinks to a
    point): every duration the closed forms call feasible has an exact profile."""
    rng = np.random.default_rng(7)
    n = 50_000
    x0, v0, _, _, vmin, vmax, amin, amax = _random_cases(rng, n)
    v1 = np.clip(v0 * (1 + rng.normal(0, 1, n) * eps), vmin, vmax)
    x1 = v0 * rng.normal(0, 1, n) * eps
    case = (x0, v0, x1, v1, vmin, vmax, amin, amax)
    t_min = phase.min_time(*case)
    lo, hi = phase.infeasible_interval(*case)
    p = phase.pieces(*case)
    for factor in (0.0, 1e-6, 0.5, 3.0):
        T = phase.common_duration((t_min * (1 + factor) + factor)[:, None], lo[:, None],
                                  hi[:, None])
        prof = phase.profile_from(p, T)
        x, v = phase.end_state(x0, v0, prof)
        err = np.maximum(np.abs(x - x1) / (1 + np.abs(v0) * T), np.abs(v - v1) / vmax)
        i = int(np.argmax(err))
        assert err[i] < 1e-12, _fmt(case, i) + f", T={T[i]!r}"


def test_one_phase_profiles_are_found_despite_rounding() -> None:
    """D is exactly what one full-acceleration phase covers from v0 to v1 (up to
    rounding): the peak equals v0 or v1; the minimum time must stay finite."""
    rng = np.random.default_rng(8)
    n = 200_000
    vmax = rng.uniform(0.5, 5, n)
    vmin = -vmax * rng.uniform(0.3, 1.5, n)
    amax = rng.uniform(0.5, 10, n)
    amin = -amax * rng.uniform(0.3, 1.5, n)
    v0, v1 = rng.uniform(vmin, vmax), rng.uniform(vmin, vmax)
    a = np.where(v1 >= v0, amax, amin)
    x1 = (v1 * v1 - v0 * v0) / (2 * a)
    case = (np.zeros(n), v0, x1, v1, vmin, vmax, amin, amax)
    t = phase.min_time(*case)
    i = int(np.argmax(np.abs(t - (v1 - v0) / a)))
    assert np.isfinite(t).all(), _fmt(case, i)
    assert abs(t[i] - (v1[i] - v0[i]) / a[i]) < 1e-6 * (1 + t[i]), _fmt(case, i)
    # the regression case from the soak
    assert np.isfinite(phase.min_time(-0.8230412757190705, 3.4314750613758536,
                                      1.2209550165692802, -1.3118042997671393,
                                      -4.779898145609557, 4.314093108279671,
                                      -2.4594444260710278, 2.7420397154134997))


def test_identical_moving_states_take_zero_time() -> None:
    """From a state to the same state (x0 == x1, v0 == v1, moving or not):
    duration exactly 0, outside the gap (the next profile reverses), on the
    array and the scalar path; joints all doing so synchronise at 0 (was
    ~1e-17 s inside a gap from 0 in 5 % of cases: the peak's square root
    rounded above v0)."""
    rng = np.random.default_rng(9)
    n = 120_000
    _, v0, _, _, vmin, vmax, amin, amax = _random_cases(rng, n)
    x0 = rng.uniform(-3, 3, n)
    case = (x0, v0, x0, v0, vmin, vmax, amin, amax)
    for t, lo, hi in ((phase.min_time(*case), *phase.infeasible_interval(*case)),
                      scalar.min_time_gap_arrays(*case)):
        i = int(np.argmax(np.abs(t)))
        assert t[i] == 0.0, _fmt(case, i)
        assert not np.any((lo < 0.0) & (hi > 0.0))
        T = phase.common_duration(t.reshape(-1, 6), lo.reshape(-1, 6), hi.reshape(-1, 6))
        assert np.all(T == 0.0)


@pytest.mark.parametrize("delta", [1e-6, 1e-5, 1e-3, 0.1])
def test_rigid_ramps_synchronise(delta: float) -> None:
    """Every joint on a full-acceleration ramp for delta s (the only profile
    of its move that short: its minimum time and, with a gap, the gap's lower
    end are both delta), six joints together: the common duration is delta up
    to rounding (not the far end of a gap because one joint's t_min rounds
    above another's gap_lo), and each joint's profile of it ends at its state."""
    rng = np.random.default_rng([10, round(-np.log10(delta))])
    n = 6 * 20_000
    vmax = rng.uniform(0.5, 5, n)
    vmin = -vmax * rng.uniform(0.3, 1.5, n)
    amax = rng.uniform(0.5, 10, n)
    amin = -amax * rng.uniform(0.3, 1.5, n)
    a = np.where(rng.random(n) < 0.5, amax, amin)
    dv = a * delta
    v0 = np.clip(rng.uniform(vmin, vmax), vmin - np.minimum(dv, 0), vmax - np.maximum(dv, 0))
    v0[::7] = np.where(a[::7] < 0, vmax[::7], vmin[::7])  # from a velocity bound
    x0 = np.zeros(n)  # (x1 - x0 then exact: from x0 != 0 the move can round short of the ramp)
    x1 = v0 * delta + 0.5 * a * delta * delta
    v1 = v0 + dv
    case = (x0, v0, x1, v1, vmin, vmax, amin, amax)
    t, lo, hi = phase.min_time(*case), *phase.infeasible_interval(*case)
    T = phase.common_duration(t.reshape(-1, 6), lo.reshape(-1, 6), hi.reshape(-1, 6))
    k = int(np.argmax(np.abs(T - delta)))
    assert abs(T[k] - delta) < 1e-12, (T[k], [_fmt(case, i) for i in range(6 * k, 6 * k + 6)])
    prof = phase.profile(np.repeat(T, 6), *case)
    x, v = phase.end_state(x0, v0, prof)
    err = np.maximum(np.abs(x - x1), np.abs(v - v1))
    i = int(np.argmax(err))
    assert err[i] < 1e-12, _fmt(case, i)


def test_profile_at_a_piece_boundary_is_exact() -> None:
    """Regression (soak [6, 130611]): the coast velocity equals v1, so two
    pieces contain T; the one whose root had to be clipped missed by 3e-9."""
    args = (-0.16683371737246677, 3.079131227447319, -0.16689043669370712,
            -3.0790172863579173, -4.721448932139203, 3.7625337784018758,
            -3.1109401322629586, 6.185424428724861)
    prof = phase.profile(1.9795687153691135, *args)
    x, v = phase.end_state(args[0], args[1], prof)
    assert abs(float(x) - args[2]) < 1e-14 and abs(float(v) - args[3]) < 1e-14


@pytest.mark.parametrize("seed", [21, 22])
def test_scalar_profiles_equal_the_array_path(seed: int) -> None:
    """phase_scalar (compiled floats, what sync and freevia call) gives
    the array path's profiles bit for bit: durations at t_min, just above it,
    at the end of a gap, and well above; nonzero start positions; near-equal
    states."""
    rng = np.random.default_rng(seed)
    n = 12_000
    x0, v0, x1, v1, vmin, vmax, amin, amax = _random_cases(rng, n)
    shift = rng.uniform(-3, 3, n) * (rng.random(n) < 0.5)
    x0, x1 = x0 + shift, x1 + shift
    near = rng.random(n) < 0.1  # near-duplicate states
    v1 = np.where(near, np.clip(v0 * (1 + 1e-12 * rng.normal(size=n)), vmin, vmax), v1)
    x1 = np.where(near, x0 + v0 * 1e-13 * rng.normal(size=n), x1)
    case = (x0, v0, x1, v1, vmin, vmax, amin, amax)
    t_min = phase.min_time(*case)
    lo, hi = phase.infeasible_interval(*case)
    dur = phase.common_duration(t_min[:, None], lo[:, None], hi[:, None])
    dur = dur * rng.choice([1.0, 1.0, 1.0 + 1e-12, 1.01, 1.3, 3.0], n)
    dur = np.where((lo < dur) & (dur < hi), rng.choice([0.0, 1.0], n) * (hi - lo) + lo, dur)
    dur = np.where((lo < dur) & (dur < hi), hi, dur)
    want = phase.profile(dur, *case)
    got = scalar.profiles(dur, *case)
    for name in ("a1", "a3", "vc", "t1", "t2", "t3"):
        a, b = getattr(want, name), getattr(got, name)
        bad = np.flatnonzero(~((a == b) | (np.isnan(a) & np.isnan(b))))
        assert bad.size == 0, (f"{name}: array {a[bad[0]]!r} scalar {b[bad[0]]!r} at "
                               f"T={dur[bad[0]]!r}, {_fmt(case, int(bad[0]))}")


def test_scalar_min_time_and_gap_equal_the_array_path() -> None:
    """phase_scalar.min_time_gap gives phase.min_time and
    phase.infeasible_interval bit for bit (nonzero start positions too)."""
    rng = np.random.default_rng(23)
    n = 30_000
    x0, v0, x1, v1, vmin, vmax, amin, amax = _random_cases(rng, n)
    shift = rng.uniform(-2, 2, n) * (rng.random(n) < 0.5)
    case = (x0 + shift, v0, x1 + shift, v1, vmin, vmax, amin, amax)
    want = (phase.min_time(*case), *phase.infeasible_interval(*case))
    got = scalar.min_time_gap_arrays(*case)
    assert np.any(want[2] > want[1])  # some cases have a gap
    for name, a, b in zip(("t_min", "gap_lo", "gap_hi"), want, got, strict=True):
        bad = np.flatnonzero(~((a == b) | (np.isnan(a) & np.isnan(b))))
        assert bad.size == 0, (f"{name}: array {a[bad[0]]!r} scalar {b[bad[0]]!r} at "
                               f"{_fmt(case, int(bad[0]))}")


def test_scalar_kernels_are_callable_from_compiled_code() -> None:
    """profile and min_time_gap compile inside other njit code (the free-via
    search calls them there) and agree with phase.py there too."""
    from planners.jit import ENABLED, njit

    @njit
    def both(x0: float, v0: float, x1: float, v1: float, vmin: float, vmax: float,
             amin: float, amax: float) -> tuple[float, float, float, float]:
        t, lo, hi = phase_scalar.min_time_gap(x0, v0, x1, v1, vmin, vmax, amin, amax)
        T = hi if lo < 1.3 * t < hi else 1.3 * t
        return T, phase_scalar.profile(T, x0, v0, x1, v1, vmin, vmax, amin, amax)[2], lo, hi

    args = (0.0, 1.0, 0.2, 1.0, -2.0, 2.0, -1.0, 1.0)  # a case with a gap
    T, vc, lo, hi = both(*args)
    assert hi > lo > 0.0  # the case has a gap, so the comparisons below mean something
    assert (lo, hi) == tuple(float(x) for x in phase.infeasible_interval(*args))
    assert vc == float(phase.profile(T, *args).vc)
    assert hasattr(phase_scalar.profile, "py_func") == ENABLED  # compiled when numba is on
