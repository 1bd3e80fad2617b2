"""The switching planner: exact time optimality on 2-point problems (checked
by an independent LP), lower bounds, free vias never worse than stopping and
close to a local polish, random problems through the independent verifier."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import minimize

from benchmarks.soak import hardware_for, random_request, run_request
from dynamics import kinematics, robots
from planners import optimal, request, switching
from planners import problem as pb
from planners.checks.verify import verify
from tests.reference import phase
from tests.reference import switching as ref_switching
from tests.test_phase import _lp_feasible

PUMA = robots.get("puma560")


def _two_point(rng: np.random.Generator) -> pb.Problem:
    lim = pb.Limits.from_arm(PUMA)
    wps = []
    for i in range(2):
        q = rng.uniform(lim.min_position, lim.max_position)
        lo, hi = pb.velocity_window(q, lim, backward=i > 0)
        wps.append({"q": q.tolist(), "qd": rng.uniform(lo, hi).tolist()})
    return request.build(PUMA, wps)


def test_two_point_is_exactly_time_optimal_against_lp() -> None:
    rng = np.random.default_rng(10)
    for trial in range(6):
        prob = _two_point(rng)
        plan = switching.plan(prob)
        assert verify(plan, prob).ok
        T = plan.duration
        a, b = prob.waypoints
        lim = prob.limits
        args = [(float(a.q[j]), float(a.qd[j]), float(b.q[j]), float(b.qd[j]),
                 float(lim.min_velocity[j]), float(lim.max_velocity[j]),
                 float(lim.min_acceleration[j]), float(lim.max_acceleration[j]))
                for j in range(prob.dof)]
        # slightly faster is impossible for at least one joint ...
        assert not all(_lp_feasible(T * (1 - 3e-3), *x) for x in args), f"trial {trial}"
        # ... and the plan's duration itself is possible for every joint (LP, a bit above)
        above = T * (1 + 3e-3)
        gaps = [phase.infeasible_interval(*x) for x in args]
        outside_gap = [x for x, (lo, hi) in zip(args, gaps, strict=True) if not lo < above < hi]
        assert len(outside_gap) >= prob.dof - 1, f"trial {trial}"  # no vacuous all(); 6/6 now
        assert all(_lp_feasible(above, *x) for x in outside_gap), f"trial {trial}"


def test_duration_never_below_per_joint_minimum() -> None:
    rng = np.random.default_rng(11)
    for _ in range(200):
        prob = _two_point(rng)
        plan = switching.plan(prob)
        a, b = prob.waypoints
        lim = prob.limits
        t = phase.min_time(a.q, a.qd, b.q, b.qd, lim.min_velocity, lim.max_velocity,
                           lim.min_acceleration, lim.max_acceleration)
        assert plan.duration >= t.max() * (1 - 1e-12)
        lo, hi = phase.infeasible_interval(a.q, a.qd, b.q, b.qd, lim.min_velocity,
                                           lim.max_velocity, lim.min_acceleration,
                                           lim.max_acceleration)
        assert not np.any((lo < plan.duration) & (plan.duration < hi))


def test_rest_to_rest_follows_the_straight_line() -> None:
    prob = request.build(PUMA, [{"q": [0, 0, 0, 0, 0, 0]}, {"q": [0.5, -0.3, 0.2, 1, -1, 0.1]}])
    plan = switching.plan(prob)
    assert plan.ok and verify(plan, prob).ok
    # every joint runs the critical joint's profile scaled: it switches with it
    assert len(plan.segments) in (2, 3)
    assert plan.info["path_deviation"]["max"] < 1e-12
    d = np.array([0.5, -0.3, 0.2, 1, -1, 0.1])
    for s in plan.segments:  # accelerations proportional to the displacement
        assert np.allclose(s.qdd / d, s.qdd[0] / d[0], rtol=1e-12)
    lim = prob.limits
    t_lead = phase.min_time(0.0, 0.0, d, 0.0, lim.min_velocity, lim.max_velocity,
                            lim.min_acceleration, lim.max_acceleration).max()
    assert plan.duration == pytest.approx(t_lead, rel=1e-14)


def test_nonproportional_velocities_use_full_ramps() -> None:
    prob = request.build(PUMA, [{"q": [0.0] * 6, "qd": [0.5, 0, 0, 0, 0, 0]},
                           {"q": [0.5, -0.3, 0.2, 1, -1, 0.1]}])
    plan = switching.plan(prob)
    assert verify(plan, prob).ok
    lim = prob.limits
    bounds = np.concatenate([lim.min_acceleration, lim.max_acceleration, [0.0]])
    assert all(np.all(np.isin(s.qdd[:1], bounds)) for s in plan.segments)
    assert plan.info["path_deviation"]["max"] > 1e-6


def _free_problem(seed: int) -> pb.Problem:
    rng = np.random.default_rng(seed)
    lim = pb.Limits.from_arm(PUMA)
    wps = [{"q": rng.uniform(lim.min_position, lim.max_position).tolist()} for _ in range(4)]
    return request.build(PUMA, wps)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_free_vias_beat_stopping_and_a_local_polish(seed: int) -> None:
    prob = _free_problem(seed)
    plan = switching.plan(prob)
    assert verify(plan, prob).ok
    stop = plan.info["search"]["stop_duration"]
    assert plan.duration < stop
    # independent local polish: Nelder–Mead on the via velocities from our answer
    q = np.stack([w.q for w in prob.waypoints])
    v = np.array([plan.trajectory().at_time(t)[1] for t in plan.waypoint_times])
    lim = prob.limits

    def total(x: np.ndarray) -> float:
        vv = v.copy()
        vv[1:-1] = np.clip(x.reshape(-1, prob.dof), lim.min_velocity, lim.max_velocity)
        lo, hi = pb.velocity_window(q[1:-1], lim)
        if np.any(vv[1:-1] < lo) or np.any(vv[1:-1] > hi):
            return 1e9
        return float(ref_switching.segment_times(q, vv, lim).sum())

    res = minimize(total, v[1:-1].ravel(), method="Nelder-Mead",
                   options={"maxfev": 3000, "xatol": 1e-6, "fatol": 1e-9})
    assert plan.duration <= res.fun * 1.01, (plan.duration, res.fun)


def test_free_positions_stay_within_limits_and_help() -> None:
    rng = np.random.default_rng(5)
    lim = pb.Limits.from_arm(PUMA)
    qs = [rng.uniform(lim.min_position, lim.max_position) for _ in range(3)]
    fixed = request.build(PUMA, [{"q": q.tolist()} for q in qs])
    via = [None, *qs[1][1:].tolist()]
    free = request.build(PUMA, [{"q": qs[0].tolist()}, {"q": via}, {"q": qs[2].tolist()}])
    p_fixed, p_free = switching.plan(fixed), switching.plan(free)
    assert verify(p_free, free).ok
    assert p_free.duration <= p_fixed.duration * (1 + 1e-12)


def test_hand_waypoint_plan() -> None:
    q_mid = np.array([0.3, 0.5, -0.8, 0.2, 0.6, -0.4])
    hand = kinematics.hand_state(PUMA, q_mid)
    prob = request.build(PUMA, [{"q": [0.0] * 6},
                           {"hand": {"position": hand.position.tolist(),
                                     "angles": hand.angles.tolist()}},
                           {"q": [0.1] * 6}])
    plan = switching.plan(prob)
    assert verify(plan, prob).ok
    q_at = plan.trajectory().at_time(plan.waypoint_times[1])[0]
    assert np.allclose(kinematics.hand_state(PUMA, q_at).position, hand.position, atol=1e-9)


def test_path_deviation_is_reported_and_measured() -> None:
    prob = _free_problem(3)
    plan = switching.plan(prob)
    dev = plan.info["path_deviation"]
    # an independent fine sampling of the plan finds at least the reported deviation
    q = np.stack([w.q for w in prob.waypoints])
    times, pts, _, _ = plan.trajectory().sample(plan.duration / 4000)
    worst = 0.0
    for k in range(len(q) - 1):
        sel = (times >= plan.waypoint_times[k]) & (times <= plan.waypoint_times[k + 1])
        d = q[k + 1] - q[k]
        s = np.clip((pts[sel] - q[k]) @ d / (d @ d), 0, 1)
        worst = max(worst, float(np.max(np.linalg.norm(pts[sel] - q[k] - s[:, None] * d,
                                                       axis=1))))
    assert 0.0 < dev["max"] <= worst * (1 + 1e-9)
    assert dev["max"] >= 0.8 * worst


def test_random_problems_verify() -> None:
    """Seeded random problems (mixed velocities, asymmetric limits, tiny moves,
    near-duplicates, free joints, hand waypoints) all verify at 1e-9."""
    failures = []
    for k in range(1000):
        req = random_request(np.random.default_rng([12345, k]))
        ok, msg, _ = run_request(req)
        if not ok:
            failures.append(f"[12345, {k}]: {msg}\n{json.dumps(req)}")
    assert not failures, "\n".join(failures[:3])


@pytest.mark.parametrize("seed", [21, 22])
def test_within_one_percent_of_ipopt(seed: int) -> None:
    """Five waypoints, free via velocities: IPOPT (warm-started from our plan, so
    at most our duration) improves on it by less than 1%."""
    rng = np.random.default_rng(seed)
    lim = pb.Limits.from_arm(PUMA)
    prob = request.build(PUMA, [{"q": rng.uniform(lim.min_position, lim.max_position).tolist()}
                           for _ in range(5)])
    ours = switching.plan(prob)
    best = optimal.plan(prob, warm_start=ours, time_limit=60.0)
    assert best.ok, best.reason
    assert verify(best, prob, tol=1e-6).ok
    assert ours.duration <= best.duration * 1.01, (ours.duration, best.duration)


@pytest.mark.parametrize("wps", [
    [{"q": [0.1] * 6}, {"q": [0.1] * 6}],
    [{"q": [0.1] * 6}, {"q": [None] * 6}, {"q": [0.1] * 6}],
    [{"q": [0.1] * 6, "qd": [0.5] * 6}, {"q": [0.1] * 6, "qd": [0.5] * 6}],
    [{"q": [0.1] * 6}, {"q": [0.1] * 6, "qd": [1, 0, 0, 0, 0, 0]}, {"q": [0.1] * 6}],
    [{"q": [0.1] * 6}, {"q": [None] * 6, "qd": [1.5] * 6}, {"q": [0.1] * 6}],
])
def test_zero_length_and_duplicate_waypoints(wps: list[dict[str, object]]) -> None:
    prob = request.build(PUMA, wps)
    plan = switching.plan(prob)
    rep = verify(plan, prob)
    assert plan.ok and rep.ok, (plan.reason, rep.violations)
    assert len(plan.waypoint_times) == len(wps)


@pytest.mark.parametrize("seed", [[3, 4905], [6, 130611], [777, 9], [0, 7]])
def test_soak_regressions(seed: list[int]) -> None:
    """Requests that once failed the soak (a dropped sliver segment broke
    continuity at 1e-9; a one-phase profile lost to rounding; a profile clipped
    to the wrong piece missed its position by 3e-9)."""
    req = random_request(np.random.default_rng(seed))
    ok, msg, _ = run_request(req)
    assert ok, msg


def _random_segments(rng: np.random.Generator, K: int, n: int
                     ) -> tuple[tuple[np.ndarray, ...], pb.Limits]:
    """K random segments (K, n): nonzero and zero boundary velocities,
    asymmetric limits, tiny and zero moves, velocities proportional to the
    move (the follow-the-lead case), equal same-sign velocities (gaps)."""
    vmax = rng.uniform(0.5, 3, n)
    vmin = -vmax * rng.uniform(0.3, 1.5, n)
    amax = rng.uniform(0.5, 10, n)
    amin = -amax * rng.uniform(0.3, 1.5, n)
    lim = pb.Limits(np.full(n, -10.0), np.full(n, 10.0), vmin, vmax, amin, amax, np.ones(n))
    q0 = rng.uniform(-2, 2, (K, n))
    D = rng.normal(0, 1, (K, n)) * rng.choice([0.0, 1e-9, 1e-3, 0.1, 1, 3], (K, 1))
    v0 = 0.9 * rng.uniform(vmin, vmax, (K, n))
    v1 = 0.9 * rng.uniform(vmin, vmax, (K, n))
    kind = rng.integers(0, 6, K)[:, None]
    v0 = np.where(kind == 1, 0.0, v0)  # rest to rest
    v1 = np.where(kind == 1, 0.0, v1)
    scale = 0.5 * np.min(np.minimum(vmax, -vmin)) / (np.abs(D).max(axis=1, keepdims=True)
                                                    + 1e-300)
    prop = (kind == 2) | (kind == 5)
    v0 = np.where(prop, D * scale * rng.uniform(0, 1, (K, 1)), v0)  # proportional
    v1 = np.where(prop, D * scale * rng.uniform(0, 1, (K, 1)), v1)
    near = 1 + rng.normal(0, 1, (K, n)) * rng.choice([1e-15, 1e-12, 1e-10, 1e-8], (K, 1))
    v0 = np.where(kind == 5, v0 * near, v0)  # nearly proportional: the tolerance decides
    v1 = np.where(kind == 3, v0, v1)  # equal velocities: gaps for tiny moves
    D = np.where(kind == 3, D * 1e-3, D)
    return (q0, v0, q0 + D, v1), lim


def _numpy_synchronize(q0: np.ndarray, v0: np.ndarray, q1: np.ndarray, v1: np.ndarray,
                       lim: pb.Limits) -> tuple[np.ndarray, phase.Profile]:
    """The vectorised reference: phase.py's numpy closed forms and profiles,
    then switching.follow_lead (numpy)."""
    args = (q0, v0, q1, v1, lim.min_velocity, lim.max_velocity, lim.min_acceleration,
            lim.max_acceleration)
    t_min, (lo, hi) = phase.min_time(*args), phase.infeasible_interval(*args)
    T = phase.common_duration(t_min, lo, hi)
    prof = phase.profile_from(phase.pieces(*args), np.broadcast_to(T[:, None], t_min.shape))
    return T, ref_switching.follow_lead(prof, q0, v0, q1, v1, t_min, lim)


@pytest.mark.parametrize("seed", [31, 32, 33])
def test_compiled_synchronize_equals_numpy_reference(seed: int) -> None:
    """switching.synchronize (compiled: sync.synchronize_arrays) gives the
    numpy reference's durations and profiles bit for bit on 3000 random
    6-joint segments per seed."""
    rng = np.random.default_rng(seed)
    (q0, v0, q1, v1), lim = _random_segments(rng, 3000, 6)
    dur_ref, ref = _numpy_synchronize(q0, v0, q1, v1, lim)
    dur, got = ref_switching.synchronize(q0, v0, q1, v1, lim)

    def where(k: int) -> str:
        return (f"segment {k}: q0={q0[k].tolist()}, v0={v0[k].tolist()}, q1={q1[k].tolist()}, "
                f"v1={v1[k].tolist()}, vmin={lim.min_velocity.tolist()}, "
                f"vmax={lim.max_velocity.tolist()}, amin={lim.min_acceleration.tolist()}, "
                f"amax={lim.max_acceleration.tolist()}")

    bad = np.flatnonzero(dur != dur_ref)
    assert bad.size == 0, f"T {dur[bad[0]]!r} vs {dur_ref[bad[0]]!r}, {where(int(bad[0]))}"
    for name in ("a1", "a3", "vc", "t1", "t2", "t3"):
        a, b = getattr(ref, name), getattr(got, name)
        rows = np.flatnonzero(np.any(~((a == b) | (np.isnan(a) & np.isnan(b))), axis=1))
        assert rows.size == 0, (f"{name}: numpy {a[rows[0]].tolist()} compiled "
                                f"{b[rows[0]].tolist()}, {where(int(rows[0]))}")
    lim_a = (lim.min_acceleration, lim.max_acceleration)
    scaled = ~np.isin(got.a1, lim_a) & (got.t1 > 0)
    assert scaled.sum() > 100  # follow_lead scaled many joints' profiles
    assert np.any(dur > np.max(phase.min_time(q0, v0, q1, v1, lim.min_velocity, lim.max_velocity,
                                            *lim_a), axis=1))  # some durations skip a gap



def _merged(sw: np.ndarray, T: float) -> np.ndarray:
    """Segment starts from sorted switching times sw (starting at 0) of a waypoint
    segment of T s: 0 stays (when T > 0); a later switch within 1e-15 T of the next
    one or of the last kept one is dropped."""
    tol = 1e-15 * T
    if T <= 0:
        return sw[:1]
    ends = np.append(sw, T)
    keep = [0.0]
    for i in range(1, sw.size):
        if ends[i + 1] - ends[i] > tol and ends[i] - keep[-1] > tol:
            keep.append(float(ends[i]))
    return np.array(keep)

def test_two_point_plans_verify_and_switch_where_the_profiles_do() -> None:
    """2000 seeded 2-point problems (nonzero boundary velocities, random
    limits, four arms): every plan verifies at 1e-9, its segments start at
    the union of the joints' switching times (from the numpy reference) and
    its duration is the reference's common duration."""
    failures = []
    for k in range(2000):
        rng = np.random.default_rng([4242, k])
        req = random_request(rng)
        req["waypoints"] = [req["waypoints"][0], req["waypoints"][-1]]
        arm = hardware_for(robots.get(req["robot"]), req["limits"])
        prob = request.build(arm, req["waypoints"], req["limits"],
                        velocity_scaling=req["velocity_scaling"],
                        acceleration_scaling=req["acceleration_scaling"])
        plan = switching.plan(prob)
        rep = verify(plan, prob, 1e-9)
        a, b = prob.waypoints
        T, prof = _numpy_synchronize(a.q[None], a.qd[None], b.q[None], b.qd[None], prob.limits)
        want = np.unique(np.clip(np.concatenate(([0.0], prof.t1[0], prof.t1[0] + prof.t2[0])),
                                 0.0, T[0]))
        want = _merged(want, T[0])
        starts = np.array([s.t for s in plan.segments])
        if not (rep.ok and plan.duration == pytest.approx(T[0], rel=1e-15, abs=1e-300)
                and starts.shape == want.shape and np.allclose(starts, want, rtol=1e-15,
                                                               atol=0)):
            failures.append(f"[4242, {k}]: {rep.violations} duration {plan.duration!r} vs "
                            f"{T[0]!r}, starts {starts.tolist()} vs {want.tolist()}\n"
                            f"{json.dumps(req)}")
    assert not failures, "\n".join(failures[:3])


def test_warm_up_is_registered_and_plans() -> None:
    """jit.warm_up() (called by the service at start) runs the 2-point path."""
    from planners import jit

    assert switching.warm_up in jit._WARM
    switching.warm_up()  # raises if its tiny plan fails


def test_a_first_sliver_keeps_the_plan_starting_at_zero() -> None:
    """A start velocity 2 ulp under its bound gives a first switching interval of
    ~1e-17 s: the first segment still starts at t = 0 in the start state, and every
    segment starts where the one before ends."""
    arm = robots.get("puma560")
    lim = pb.Limits.from_arm(arm)
    v0 = np.zeros(6)
    v0[0] = np.nextafter(np.nextafter(lim.max_velocity[0], 0), 0)
    q0, q1 = np.zeros(6), np.zeros(6)
    q0[0], q1[0] = 0.9 * lim.min_position[0], 0.9 * lim.max_position[0]
    prob = request.build(arm, [{"q": q0.tolist(), "qd": v0.tolist()}, {"q": q1.tolist()}])
    plan = switching.plan(prob)
    assert plan.status == "ok" and verify(plan, prob, 1e-9).ok
    first = plan.segments[0]
    assert first.t == 0.0 and np.array_equal(first.q, q0) and np.array_equal(first.qd, v0)
    for a, b in zip(plan.segments[:-1], plan.segments[1:], strict=True):
        assert b.t == pytest.approx(a.t + a.duration, rel=1e-15, abs=0)
