"""Operation counts: produced by running the code on the counting backend."""

from __future__ import annotations

import numpy as np
import pytest

from dynamics import lagrange, opcount, oracle, recurrence, robots
from dynamics.counting import Counting
from dynamics.errors import InvalidRequest
from dynamics.model import Arm, JointLimits
from dynamics.robots.dh import DHLink, arm_from_dh


def chain(n: int, seed: int = 0) -> Arm:
    """n revolute DH links with random geometry and mass on every link."""
    rng = np.random.default_rng(seed)
    links = [DHLink("revolute", float(rng.uniform(0.1, 0.5)), float(rng.uniform(0, 0.3)),
                    float(rng.choice([0.0, np.pi / 2, -np.pi / 2])), 0.0,
                    float(rng.uniform(0.5, 3.0)), tuple(rng.uniform(-0.1, 0.1, 3)),
                    (0.02, 0.03, 0.04), JointLimits(-3, 3, 2, 5, 100)) for _ in range(n)]
    return arm_from_dh(f"chain{n}", links)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 6, 7])
def test_recurrence_products_follow_the_hand_count(n: int) -> None:
    """Hand count (module doc of opcount): for n >= 2, U_jj n-1, U_ji n(n-1)/2,
    P n-1, L 2(n-1), W n-2, V n-2, N_j = M_j J_j n; for n = 1 only N_1."""
    arm = chain(n)
    expected = 1 if n == 1 else (n - 1) * 4 + n * (n - 1) // 2 + 2 * (n - 2) + n
    assert opcount.counts(arm)["recurrence"]["matrix_products"] == expected


def test_lagrange_products_follow_the_hand_count() -> None:
    """U_jk chains Σ j(j-1), U_jkm chains Σ j²(j-1), one product U J per term
    (Σ_j j·j for the q̈ terms and Σ_j j·j² for the q̇ q̇ terms), j = 1..n."""
    for n in (1, 2, 3, 6):
        j = np.arange(1, n + 1)
        expected = int(np.sum(j * (j - 1) + j * j * (j - 1) + j * j + j ** 3))
        assert opcount.counts(chain(n))["lagrange"]["matrix_products"] == expected


def test_six_link_counts_against_the_paper() -> None:
    for name in ("puma560", "stanford"):
        table = opcount.counts(robots.get(name))
        rec, lag = table["recurrence"], table["lagrange"]
        # Paper: 51 products for the recurrence, "about 2000" for Uicker/Kahn.
        assert 45 <= rec["matrix_products"] <= 56
        assert 900 <= lag["matrix_products"] <= 2100
        assert rec["traces"] == 21
        assert lag["matrix_products"] / rec["matrix_products"] > 15
        assert table["newton_euler"] == {"scalar_multiplications": 852,
                                         "scalar_additions": 738}
    naive = opcount.counts(robots.get("puma560"), shuffle_as_product=True,
                           triple_products=True)
    assert 1500 <= naive["lagrange"]["matrix_products"] <= 2100


def test_locking_the_hand_reduces_both_counts() -> None:
    arm = robots.get("puma560")
    free, locked = opcount.counts(arm), opcount.counts(arm, locked=(3, 4, 5))
    for method in ("recurrence", "lagrange"):
        for key in ("matrix_products", "traces", "scalar_multiplications"):
            assert locked[method][key] < free[method][key], (method, key)
    assert locked["locked"] == [3, 4, 5]


@pytest.mark.parametrize("locked", [(6,), (-1,), (2, 9)])
def test_locked_joint_outside_the_arm_is_a_clear_error(locked: tuple[int, ...]) -> None:
    with pytest.raises(InvalidRequest) as info:
        opcount.counts(robots.get("puma560"), locked=locked)
    assert info.value.pointer == "/locked" and info.value.values["dof"] == 6, info.value


def test_counting_backend_computes_the_same_torques() -> None:
    arm = robots.get("stanford")
    orc = oracle.for_arm(arm)
    q, qd, qdd = np.array([0.3, -0.4, 0.6, 1.0, -0.2, 0.5]), np.full(6, 0.7), np.full(6, -1.1)
    ref = orc.rnea(q, qd, qdd)
    np.testing.assert_allclose(recurrence.torques(arm, q, qd, qdd, ops=Counting()), ref,
                               atol=1e-9)
    np.testing.assert_allclose(lagrange.torques(arm, q, qd, qdd, ops=Counting()), ref,
                               atol=1e-9)


def test_format_table() -> None:
    text = opcount.format_table(opcount.counts(robots.get("puma560")))
    assert "| matrix_products | 49 | 952 |" in text
    assert "Newton–Euler" in text
