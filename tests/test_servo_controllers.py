"""The controllers on hand-built plans, measured on the Pinocchio plant."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import robots
from servo import methods, plans, report, simulate
from servo.plant import PlantOptions, Push
from servo.reference import sample

#: Exact computed torque on the perfect plant (1 kHz, ZOH compensated).
EXACT_TOLERANCE = 1e-5  # rad (or m)


@pytest.mark.parametrize("name", robots.names())
def test_exact_tracks_every_builtin_arm(name: str) -> None:
    arm = robots.get(name)
    plan = plans.random_plan(arm, seed=11, n_moves=2)
    ref = sample(plan, hold=0.1)
    log = simulate.simulate(arm, methods.make("exact", arm, ref))
    err = np.abs(log.error).max()
    assert err < EXACT_TOLERANCE, f"{name}: max error {err:.3g} on seed 11"
    assert log.evaluations == ref.steps


@pytest.fixture(scope="module")
def puma_runs() -> dict[str, dict]:  # type: ignore[type-arg]
    arm = robots.get("puma560")
    ref = sample(plans.random_plan(arm, seed=3, n_moves=3), hold=0.1)
    out = {}
    for name in methods.names():
        if methods.available(name):
            out[name] = report.summarize(simulate.simulate(arm, methods.make(name, arm, ref)))
    out["_steps"] = {"steps": ref.steps, "segments": len(ref.plan.segments)}
    return out


def test_costs_and_accuracy_order(puma_runs: dict[str, dict]) -> None:  # type: ignore[type-arg]
    r = puma_runs
    motion = r["exact"]["motion_seconds"]
    assert r["exact"]["evaluations_per_second"] == pytest.approx(r["_steps"]["steps"] / motion)
    for name in ("paul", "paul-interval", "open-loop"):
        assert r[name]["evaluations_per_second"] == 0
    # Predictor-corrector: one exact evaluation per segment on an undisturbed run.
    pc = r["predictor-corrector"]
    assert pc["evaluations_per_second"] * motion == r["_steps"]["segments"] + 1
    assert pc["recomputes"] == 0
    exact = r["exact"]["max_error_overall"]
    assert exact < EXACT_TOLERANCE
    # Precomputation every 10 ms beats precomputation per segment.
    assert r["paul-interval"]["max_error_overall"] < r["paul"]["max_error_overall"]
    # Dropping the velocity terms costs accuracy; PD with gravity only costs more.
    assert r["linearised"]["max_error_overall"] > 10 * exact
    assert r["pd-gravity"]["max_error_overall"] > r["linearised"]["max_error_overall"]
    # Open loop: errors grow without feedback.
    assert r["open-loop"]["max_error_overall"] > 100 * r["paul"]["max_error_overall"]
    for row in r.values():
        if "max_error" in row:
            assert np.all(np.isfinite(row["max_error"])), row["controller"]


def test_fixed_point_and_compiled_match_exact(puma_runs: dict[str, dict]) -> None:  # type: ignore[type-arg]
    r = puma_runs
    # Q.16 resolves the wrist's ~1e-4 kg·m² pseudo-inertias coarsely: mrad-level error.
    assert EXACT_TOLERANCE < r["fixed-point"]["max_error_overall"] < 2e-2
    arm = robots.get("puma560")
    ref = sample(plans.random_plan(arm, seed=3, n_moves=1), hold=0.05)
    fine = simulate.simulate(arm, methods.make("fixed-point", arm, ref, frac_bits=24))
    assert np.abs(fine.error).max() < EXACT_TOLERANCE
    if "exact-fast" in r:
        assert r["exact-fast"]["max_error"] == pytest.approx(r["exact"]["max_error"], rel=1e-6)


def test_joint_locking_brakes_still_hand_joints() -> None:
    arm = robots.get("puma560")
    plan = plans.random_plan(arm, seed=5, n_moves=2, still_hand=True)  # move 2: hand still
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
    ref = sample(plans.random_plan(arm, seed=1, n_moves=3), hold=0.5)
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
