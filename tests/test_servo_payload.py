"""The payload experiment: identification tolerances and error recovery."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import robots
from dynamics.model import Body
from servo import payload as sp
from servo import switching_plans as sw
from servo.reference import sample

BLOCK = Body(2.0, np.array([0.0, 0.02, 0.1]), np.eye(3) * 2.0 * 0.1**2 / 6, name="block")
#: Observation noise on the accelerations (rad/s², Gaussian) and what it allows.
NOISE = 0.05
MASS_TOL = 0.1  # kg (5 % of 2 kg)
COM_TOL = 1e-2  # m


@pytest.mark.parametrize("name", robots.names())
def test_identification_is_exact_without_noise(name: str) -> None:
    arm = robots.get(name)
    mid = 0.5 * (arm.min_position + arm.max_position)
    got = sp.discover(arm, BLOCK, mid, noise=0.0)
    assert got.mass_error < 1e-8 and got.com_error < 1e-8, (name, got)


@pytest.mark.parametrize("name", ["puma560", "ur5", "panda"])
def test_identification_within_tolerance_under_noise(name: str) -> None:
    arm = robots.get(name)
    mid = 0.5 * (arm.min_position + arm.max_position)
    for seed in range(10):
        got = sp.discover(arm, BLOCK, mid, noise=NOISE, seed=seed)
        assert got.mass_error < MASS_TOL, (name, seed, got.mass_error)
        assert got.com_error < COM_TOL, (name, seed, got.com_error)


def test_error_grows_with_an_unknown_payload_and_recovers_after_update() -> None:
    arm = robots.get("puma560")
    # A 5-waypoint switching plan that stops at waypoint 1, the pick point.
    plan = sw.random_plan(arm, seed=2, rest_at=(1,))
    ref = sample(plan, hold=0.2)
    t_pick = plan.waypoint_times[1]
    light = Body(0.0027, np.array([0.0, 0.0, 0.05]), np.eye(3) * 1e-6, name="ball")
    out = sp.experiment(arm, ref, BLOCK, t_pick=t_pick, t_update=t_pick + 0.05,
                        longest_dimension=0.1, noise=NOISE, light=light)
    r = out["routes"]
    assert r["unknown"]["rms_before_pick"] < 1e-5
    assert r["unknown"]["rms_unknown"] > 1000 * r["unknown"]["rms_before_pick"]
    assert r["unknown"]["final"] > 0.1  # never recovers
    for route in ("identified", "from-dimensions"):
        assert r[route]["final"] < 1e-2 * r["unknown"]["final"], (route, r[route])
        assert r[route]["max_after_update"] < 0.1 * r["unknown"]["max_after_update"]
    assert r["told"]["max_after_update"] < 1e-5
    assert not out["negligible"]
    assert out["light"]["negligible"]
    assert out["light"]["ignored"]["final"] < 1e-2 * r["unknown"]["final"]
