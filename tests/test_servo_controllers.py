"""The controllers on the product's switching plans (``planners.switching``,
D/E from ``planners.pipeline`` (options.dynamics)), measured on the Pinocchio plant.
One closed-form case (a hand-built trapezoid) checks the reference's
feed-forward across a switching point inside a control period."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import robots
from planners.motion import Plan
from servo import methods, plans, report, simulate
from servo import switching_plans as sw
from servo.plant import PlantOptions, Push
from servo.reference import sample

#: Exact computed torque on the perfect plant (1 kHz, ZOH compensated).
EXACT_TOLERANCE = 1e-5  # rad (or m)


@pytest.mark.parametrize("name", robots.names())
def test_exact_tracks_every_builtin_arm(name: str) -> None:
    arm = robots.get(name)
    plan = sw.random_plan(arm, seed=11, n_points=3)
    assert max(plan.info["torque"]["ratio"]) <= 1.0
    ref = sample(plan, hold=0.1)
    log = simulate.simulate(arm, methods.make("exact", arm, ref))
    err = np.abs(log.error).max()
    assert err < EXACT_TOLERANCE, f"{name}: max error {err:.3g} on seed 11"
    assert log.evaluations == ref.steps


@pytest.fixture(scope="module")
def puma_runs() -> dict[str, dict]:  # type: ignore[type-arg]
    arm = robots.get("puma560")
    plan = sw.random_plan(arm, seed=3)  # 5 waypoints, free via velocities
    assert all(s.dynamics is not None for s in plan.segments)
    ref = sample(plan, hold=0.1)
    out = {}
    for name in methods.names():
        if methods.available(name):
            out[name] = report.summarize(simulate.simulate(arm, methods.make(name, arm, ref)))
    # Segments shorter than a tick can fall between ticks: count those seen (and the hold).
    out["_steps"] = {"steps": ref.steps, "segments": len(np.unique(ref.segment))}
    return out


def test_costs_and_accuracy_order(puma_runs: dict[str, dict]) -> None:  # type: ignore[type-arg]
    r = puma_runs
    motion = r["exact"]["motion_seconds"]
    assert r["exact"]["evaluations_per_second"] == pytest.approx(r["_steps"]["steps"] / motion)
    for name in ("paul", "paul-interval", "open-loop"):
        assert r[name]["evaluations_per_second"] == 0
    # Predictor-corrector: one exact evaluation per segment, plus one per threshold
    # crossing (its D/E prediction along the path drifts past 2 mrad on this plan).
    pc = r["predictor-corrector"]
    assert pc["evaluations_per_second"] * motion == pytest.approx(
        r["_steps"]["segments"] + pc["recomputes"])
    assert pc["recomputes"] < 0.1 * r["_steps"]["steps"]
    exact = r["exact"]["max_error_overall"]
    assert exact < EXACT_TOLERANCE
    # Precomputation every 10 ms beats precomputation per segment.
    assert r["paul-interval"]["max_error_overall"] < r["paul"]["max_error_overall"]
    # Dropping the velocity terms costs accuracy; PD with gravity only costs more.
    assert r["linearised"]["max_error_overall"] > 10 * exact
    assert r["pd-gravity"]["max_error_overall"] > r["linearised"]["max_error_overall"]
    # Open loop: errors grow without feedback (84x Paul's on this plan since the free-via
    # search's local moves chose other vias; 100x before).
    assert r["open-loop"]["max_error_overall"] > 30 * r["paul"]["max_error_overall"]
    for row in r.values():
        if "max_error" in row:
            assert np.all(np.isfinite(row["max_error"])), row["controller"]


def test_fixed_point_and_compiled_match_exact(puma_runs: dict[str, dict]) -> None:  # type: ignore[type-arg]
    r = puma_runs
    # Q.16 resolves the wrist's ~1e-4 kg·m² pseudo-inertias coarsely: mrad-level error.
    assert EXACT_TOLERANCE < r["fixed-point"]["max_error_overall"] < 2e-2
    arm = robots.get("puma560")
    # The error is quantisation: 8 more fraction bits cut it ~2^8-fold (measured
    # 2.4e-3 -> 1.0e-5 rad on joint 6 of this time-optimal 2-point plan).
    ref = sample(sw.random_plan(arm, seed=3, n_points=2), hold=0.05)
    err = {bits: np.abs(simulate.simulate(arm, methods.make(
        "fixed-point", arm, ref, frac_bits=bits)).error).max() for bits in (16, 24)}
    assert err[24] < 2.0**-7 * err[16], err
    # The exported C kernels track like the exact controller (no overflow in the limits).
    for name in ("kernel-float32", "kernel-fixed"):
        if name in r:
            assert r[name]["max_error_overall"] < EXACT_TOLERANCE, name
            assert r[name]["overflows"] == 0, name
    # The default (compiled) exact controller and the interpreted reference agree.
    assert r["exact-interpreted"]["max_error"] == pytest.approx(r["exact"]["max_error"],
                                                               rel=1e-6)


def test_exact_is_compiled_and_the_old_name_still_works() -> None:
    arm = robots.get("puma560")
    ref = sample(sw.random_plan(arm, seed=3, n_points=2), hold=0.05)
    assert methods.make("exact", arm, ref).dyn.backend == "fast"
    assert methods.make("exact-interpreted", arm, ref).dyn.backend == "recurrence"
    assert type(methods.make("exact-fast", arm, ref)) is type(methods.make("exact", arm, ref))
    assert "exact-fast" not in methods.names()


def test_joint_locking_brakes_still_hand_joints() -> None:
    arm = robots.get("puma560")
    # Move 2 (waypoint 1 -> 2, both at rest) keeps the hand still.
    plan = sw.random_plan(arm, seed=5, n_points=3, rest_at=(1,), still_hand=(1,))
    ref = sample(plan, hold=0.05)
    ctl = methods.make("joint-locking", arm, ref)
    log = simulate.simulate(arm, ctl)
    assert ctl.locked_ticks > 0  # type: ignore[attr-defined]
    locks = ctl.locks  # type: ignore[attr-defined]
    second = np.array([len(locks[s]) == 3 for s in ref.segment])  # move 2 and the hold
    assert second.sum() > 0.3 * ref.steps
    assert np.all(np.isnan(log.tau[second][:, 3:]))
    hand = log.q[second][:, 3:]
    assert np.ptp(hand, axis=0).max() == 0.0  # held by the brakes
    assert np.abs(log.error).max() < 1e-4


def test_a_large_push_defeats_precomputation_and_predictor_corrector_recovers() -> None:
    arm = robots.get("puma560")
    ref = sample(sw.random_plan(arm, seed=1), hold=0.5)
    push = Push(0.5, 0.05, np.array([400.0, 400.0, 200.0, 0.0, 0.0, 0.0]))
    opts = PlantOptions(pushes=[push], saturate=True)
    peak, final, evals = {}, {}, {}
    for name in ("exact", "paul", "open-loop", "predictor-corrector"):
        log = simulate.simulate(arm, methods.make(name, arm, ref), opts)
        err = np.abs(log.error).max(axis=1)
        peak[name], final[name], evals[name] = err.max(), err[-1], log.evaluations
    # Open loop never comes back; Paul's stale D, E make the recovery overshoot.
    assert final["open-loop"] > 0.1, final
    assert peak["paul"] > 1.5 * peak["exact"], peak
    # Predictor-corrector re-evaluates where the arm is and recovers like exact...
    assert peak["predictor-corrector"] == pytest.approx(peak["exact"], rel=0.05), peak
    assert final["predictor-corrector"] < 1e-4, final
    # ... at a fraction of its evaluations.
    assert evals["predictor-corrector"] < 0.5 * evals["exact"], evals


def test_feedforward_is_the_period_average_across_a_switch() -> None:
    """Closed form: a trapezoid whose switches fall inside control periods.
    The tick containing the switch at t_acc gets the average a·(t_acc − t_k)/dt
    (then 0 while coasting); the exact controller tracks it."""
    arm = robots.get("puma560")
    q0 = np.array([0.0, 0.8, -1.6, 0.0, 0.6, 0.0])
    q1 = q0 + np.array([0.3, -0.2, 0.25, 0.4, -0.3, 0.5])
    t_acc, t_coast = 0.2004, 0.1003  # s: not multiples of the 1 ms period
    segs = plans.trapezoid(q0, q1, t_acc, t_coast)
    plan = Plan("hand-built", "ok", segs, [0.0, 2 * t_acc + t_coast])
    ref = sample(plan, hold=0.05)
    a = (q1 - q0) / (t_acc * (t_acc + t_coast))
    k = int(t_acc / ref.dt)  # the tick whose period holds the switch
    assert ref.qdd[k] == pytest.approx(a * (t_acc - k * ref.dt) / ref.dt, rel=1e-6)
    assert ref.qdd[k - 1] == pytest.approx(a, rel=1e-9)
    assert ref.qdd[k + 1] == pytest.approx(np.zeros(6), abs=1e-9)
    log = simulate.simulate(arm, methods.make("exact", arm, ref))
    assert np.abs(log.error).max() < EXACT_TOLERANCE


@pytest.mark.parametrize("name", robots.names())
def test_switching_plans_carry_d_e_and_stay_within_effort(name: str) -> None:
    """Against Pinocchio: every segment's D, E are M(q) and the nonlinear terms
    at its start, and the torques 20 points per segment stay within effort."""
    from dynamics import oracle

    arm = robots.get(name)
    pin = oracle.for_arm(arm)
    plan = sw.random_plan(arm, seed=7)
    for k, s in enumerate(plan.segments):
        assert s.dynamics is not None
        np.testing.assert_allclose(s.dynamics.D, pin.crba(s.q), atol=1e-9,
                                   err_msg=f"{name} seed 7 segment {k}")
        np.testing.assert_allclose(s.dynamics.E, pin.nle(s.q, s.qd), atol=1e-9,
                                   err_msg=f"{name} seed 7 segment {k}")
        for tau in np.linspace(0.0, s.duration, 20):
            q, qd = s.state_at(tau)
            assert np.all(np.abs(pin.rnea(q, qd, s.qdd)) <= arm.max_effort), (name, k, tau)
