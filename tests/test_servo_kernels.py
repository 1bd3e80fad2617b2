"""The servo's compiled per-tick kernels (servo.jit) equal the numpy expressions
they replace bit for bit: the plant's RK4 stages and the controllers' command and
mid-period prediction, on seeded random states."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import oracle, robots
from servo import jit, methods, rk4
from servo import switching_plans as sw
from servo.controllers import _mid_period
from servo.reference import sample


def test_kernels_are_compiled_here() -> None:
    assert jit.enabled()  # numba is a dependency: the fast path is the tested one
    assert jit.compiled(rk4._stage_py) is not rk4._stage_py


@pytest.mark.parametrize("name", ["puma560", "panda"])
def test_rk4_step_equals_the_numpy_reference(name: str) -> None:
    arm = robots.get(name)
    pin = oracle.for_arm(arm)
    rng = np.random.default_rng(21)
    for _ in range(50):
        q = rng.uniform(arm.min_position, arm.max_position)
        qd = rng.uniform(-1, 1, arm.dof) * arm.max_velocity
        tau = rng.uniform(-1, 1, arm.dof) * arm.max_effort * 0.1
        h = float(rng.uniform(1e-4, 1e-3))

        def acc(x: np.ndarray, v: np.ndarray, tau: np.ndarray = tau) -> np.ndarray:
            return pin.aba_raw(x, v, tau)

        got, want = rk4.step(acc, q, qd, h), rk4.step_numpy(acc, q, qd, h)
        for g, w in zip(got, want, strict=True):
            assert np.array_equal(g, w), f"q={q!r}, qd={qd!r}, tau={tau!r}, h={h!r}"


def test_mid_period_kernel_equals_the_numpy_reference() -> None:
    arm = robots.get("puma560")
    ref = sample(sw.random_plan(arm, seed=8, n_points=3))
    ctl = methods.make("exact", arm, ref)
    rng = np.random.default_rng(5)
    out = np.empty((3, arm.dof))
    for k in rng.integers(0, ref.steps, 50):
        q = ref.q[k] + rng.normal(0, 1e-3, arm.dof)
        qd = ref.qd[k] + rng.normal(0, 1e-2, arm.dof)
        jit.compiled(_mid_period)(ref.q, ref.qd, ref.qdd, int(k), ctl.gains.kp, ctl.gains.kv,
                                  q, qd, 0.5 * ref.dt, out)
        for got, want in zip(out, ctl.mid_period(int(k), q, qd), strict=True):
            assert np.array_equal(got, want), f"k={k}, q={q!r}, qd={qd!r}"
