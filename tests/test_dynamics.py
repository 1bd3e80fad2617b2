"""The recurrence, Uicker/Kahn, the casadi Function and the compiled path
against Pinocchio (dynamics.oracle) and closed-form one-link arms."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from dynamics import fast, lagrange, oracle, recurrence, robots
from dynamics.errors import InvalidRequest
from dynamics.model import Arm, JointLimits
from dynamics.robots.dh import DHLink, arm_from_dh

BUILTIN = [n for n in robots.names() if n in ("puma560", "stanford", "ur5", "panda")]


def _arm(name: str, gravity: bool) -> Arm:
    arm = robots.get(name)
    return arm if gravity else dataclasses.replace(arm, gravity=np.zeros(3))


def states(arm: Arm, count: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seeded random states inside the position box, 1.5x the rate limits."""
    rng = np.random.default_rng(seed)
    lo = np.clip(arm.min_position, -np.pi, np.pi)
    hi = np.clip(arm.max_position, -np.pi, np.pi)
    q = rng.uniform(lo, hi, (count, arm.dof))
    qd = rng.uniform(-1.5, 1.5, (count, arm.dof)) * arm.max_velocity
    qdd = rng.uniform(-1.5, 1.5, (count, arm.dof)) * arm.max_acceleration
    return q, qd, qdd


def rnea(arm: Arm, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    orc = oracle.for_arm(arm)
    return np.array([orc.rnea(a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)])


def assert_close(got: np.ndarray, ref: np.ndarray, q: np.ndarray, what: str,
                 tol: float = 1e-9) -> None:
    """|got - ref| <= tol * max(1, |ref|) elementwise; prints the worst state."""
    err = np.abs(got - ref) / np.maximum(1.0, np.abs(ref))
    if not np.all(err <= tol):
        k = np.unravel_index(np.argmax(err), err.shape)[0]
        pytest.fail(f"{what}: relative error {err.max():.3g} at state {k}: q={q[k].tolist()} "
                    f"got={np.asarray(got)[k].tolist()} ref={np.asarray(ref)[k].tolist()}")


@pytest.mark.parametrize("gravity", [True, False])
@pytest.mark.parametrize("name", BUILTIN)
def test_inverse_dynamics_all_methods_match_pinocchio(name: str, gravity: bool) -> None:
    arm = _arm(name, gravity)
    q, qd, qdd = states(arm, 2000, seed=11)
    ref = rnea(arm, q, qd, qdd)
    assert_close(recurrence.torques(arm, q, qd, qdd), ref, q, "recurrence batch")
    single = np.array([recurrence.torques(arm, q[k], qd[k], qdd[k]) for k in range(20)])
    assert_close(single, ref[:20], q, "recurrence single")
    assert_close(lagrange.torques(arm, q[:300], qd[:300], qdd[:300]), ref[:300], q,
                 "Uicker/Kahn batch")
    assert_close(np.asarray(lagrange.torques(arm, q[0], qd[0], qdd[0]))[None], ref[:1], q,
                 "Uicker/Kahn single")
    f = recurrence.casadi_function(arm).map(200)
    got = np.asarray(f(q[:200].T, qd[:200].T, qdd[:200].T)).T
    assert_close(got, ref[:200], q, "casadi Function")
    comp = fast.compiled(arm)
    assert comp.backend == "c", comp.reason
    assert_close(comp.torques(q, qd, qdd), ref, q, "compiled batch")
    assert_close(np.array([comp.torques(q[k], qd[k], qdd[k]) for k in range(20)]),
                 ref[:20], q, "compiled single")


@pytest.mark.parametrize("name", BUILTIN)
def test_terms_match_crba_and_nle(name: str) -> None:
    arm = robots.get(name)
    orc = oracle.for_arm(arm)
    q, qd, _ = states(arm, 300, seed=12)
    d, e = recurrence.terms(arm, q, qd)
    d_ref = np.array([orc.crba(x) for x in q])
    e_ref = np.array([orc.nle(x, y) for x, y in zip(q, qd, strict=True)])
    assert_close(d.reshape(len(q), -1), d_ref.reshape(len(q), -1), q, "D vs crba")
    assert_close(e, e_ref, q, "E vs nle")
    dc, ec = fast.compiled(arm).terms(q, qd)
    assert_close(dc.reshape(len(q), -1), d_ref.reshape(len(q), -1), q, "compiled D")
    assert_close(ec, e_ref, q, "compiled E")
    d1, e1 = recurrence.terms(arm, q[3], qd[3])
    assert_close(d1[None], d_ref[3:4], q[3:4], "D single")
    assert_close(e1[None], e_ref[3:4], q[3:4], "E single")


@pytest.mark.parametrize("name", BUILTIN)
def test_forward_inverts_inverse_and_matches_aba(name: str) -> None:
    arm = robots.get(name)
    orc = oracle.for_arm(arm)
    q, qd, qdd = states(arm, 200, seed=13)
    tau = recurrence.torques(arm, q, qd, qdd)
    back = recurrence.forward(arm, q, qd, tau)
    assert_close(back, qdd, q, "forward(torques(qdd))", tol=1e-8)
    aba = np.array([orc.aba(a, b, c) for a, b, c in zip(q, qd, tau, strict=True)])
    assert_close(back, aba, q, "forward vs aba", tol=1e-8)


def _one_link(kind: str, gravity: tuple[float, float, float], **kw: float) -> Arm:
    lim = JointLimits(-np.pi, np.pi, 2.0, 5.0, 100.0) if kind == "revolute" else \
        JointLimits(-1.0, 1.0, 2.0, 5.0, 100.0)
    link = DHLink(kind, kw.get("a", 0.0), 0.0, 0.0, 0.0, kw["m"], (0, 0, 0),
                  (kw.get("i", 0.0),) * 3, lim)
    return arm_from_dh("one", [link], gravity=gravity)


def test_one_rotary_link_closed_form() -> None:
    """Joint axis z0 horizontal (gravity along −y0); a point mass m with its
    own moment I at the link tip, l = a along x1: τ = m g l cos q + (I + m l²) q̈."""
    m, length, i, g = 2.5, 0.7, 0.03, 9.81
    arm = _one_link("revolute", (0.0, -g, 0.0), a=length, m=m, i=i)
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.uniform(-3, 3, (3, 50, 1))
    expected = m * g * length * np.cos(q) + (i + m * length * length) * qdd
    assert_close(recurrence.torques(arm, q, qd, qdd), expected, q, "one link recurrence")
    assert_close(lagrange.torques(arm, q, qd, qdd), expected, q, "one link Uicker/Kahn")


def test_prismatic_joint_against_gravity() -> None:
    """A vertical slide (z0 up, gravity −z0) carrying m: τ = m (q̈ + g)."""
    m, g = 4.0, 9.81
    arm = _one_link("prismatic", (0.0, 0.0, -g), m=m)
    rng = np.random.default_rng(4)
    q, qd, qdd = rng.uniform(-1, 1, (3, 50, 1))
    expected = m * (qdd + g)
    assert_close(recurrence.torques(arm, q, qd, qdd), expected, q, "slide recurrence")
    assert_close(lagrange.torques(arm, q, qd, qdd), expected, q, "slide Uicker/Kahn")


@pytest.mark.parametrize("name", ["puma560", "stanford"])
def test_locked_joints(name: str) -> None:
    arm = robots.get(name)
    q, qd, qdd = states(arm, 100, seed=14)
    qd[:, 3:] = qdd[:, 3:] = 0.0
    ref = rnea(arm, q, qd, qdd)
    got = recurrence.torques(arm, q, qd * 1.0, qdd, locked=(3, 4, 5))
    assert np.all(np.isnan(got[:, 3:]))
    assert_close(got[:, :3], ref[:, :3], q, "recurrence locked")
    got_l = lagrange.torques(arm, q[:10], qd[:10], qdd[:10], locked=(3, 4, 5))
    assert_close(got_l[:, :3], ref[:10, :3], q, "Uicker/Kahn locked")
    # A locked joint in the middle: later joints still move.
    qd2, qdd2 = qd.copy(), qdd.copy()
    qd2[:, 3:], qdd2[:, 3:] = 1.0, -0.5
    qd2[:, 1] = qdd2[:, 1] = 0.0
    ref2 = rnea(arm, q, qd2, qdd2)
    got2 = recurrence.torques(arm, q, qd2, qdd2, locked=(1,))
    keep = [0, 2, 3, 4, 5]
    assert_close(got2[:, keep], ref2[:, keep], q, "recurrence locked joint 2")


def test_bad_input_raises_invalid_request() -> None:
    arm = robots.get("puma560")
    with pytest.raises(InvalidRequest) as exc:
        recurrence.torques(arm, np.zeros(5), np.zeros(6), np.zeros(6))
    assert exc.value.pointer == "/q"
    with pytest.raises(InvalidRequest):
        recurrence.torques(arm, np.zeros(6), np.full(6, np.nan), np.zeros(6))
    with pytest.raises(InvalidRequest) as exc:
        recurrence.torques(arm, np.zeros(6), np.zeros(6), np.zeros(6), locked=(6,))
    assert exc.value.pointer == "/locked"
    with pytest.raises(InvalidRequest):
        fast.compiled(arm).torques(np.zeros((3, 5)), np.zeros((3, 5)), np.zeros((3, 5)))


def test_compiled_falls_back_to_numpy_without_compiler(monkeypatch: pytest.MonkeyPatch,
                                                        tmp_path: object) -> None:
    arm = robots.get("puma560")
    monkeypatch.setattr(fast, "compiler", lambda: None)
    with pytest.warns(RuntimeWarning, match="numpy"):
        comp = fast.Compiled(arm, cache=Path(str(tmp_path)))
    assert comp.backend == "numpy" and "compiler" in comp.reason
    with pytest.warns(RuntimeWarning, match="compilation failed"):  # an empty cache: it compiles
        broken = fast.Compiled(arm, cc="false", cache=Path(str(tmp_path)))  # "false" always fails
    assert broken.backend == "numpy"
    q, qd, qdd = states(arm, 50, seed=15)
    ref = rnea(arm, q, qd, qdd)
    assert_close(comp.torques(q, qd, qdd), ref, q, "fallback torques")
    assert_close(broken.torques(q[0], qd[0], qdd[0])[None], ref[:1], q, "fallback single")


def test_compiled_cache_key_depends_on_the_model_not_the_payload() -> None:
    """The library's key follows the model (a changed link changes it) but not the last
    link's inertia, which is an input: a payload runs the bare arm's library, and its
    torques and D, E are the payload arm's (Pinocchio, built from the payload arm)."""
    puma = robots.get("puma560")
    heavier = puma.with_payload(robots.get("stanford").bodies[-1])
    assert fast.arm_key(puma) == fast.arm_key(heavier)
    assert fast.arm_key(puma) == fast.arm_key(dataclasses.replace(puma))
    moved = dataclasses.replace(puma, bodies=(*puma.bodies[:2],
                                              puma.bodies[2].combined(puma.bodies[-1]),
                                              *puma.bodies[3:]))
    assert fast.arm_key(moved) != fast.arm_key(puma)
    comp = fast.compiled(heavier)
    assert comp.backend == "c" and comp.path == fast.compiled(puma).path
    q, qd, qdd = states(heavier, 60, seed=17)
    assert_close(comp.torques(q, qd, qdd), rnea(heavier, q, qd, qdd), q, "payload torques")
    d, e = comp.terms(q, qd)
    orc = oracle.for_arm(heavier)
    for k in range(5):
        np.testing.assert_allclose(d[k], orc.crba(q[k]), rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(e[k], orc.nle(q[k], qd[k]), rtol=1e-9, atol=1e-9)
    bare = fast.compiled(puma).torques(q, qd, qdd)
    assert np.max(np.abs(bare - comp.torques(q, qd, qdd))) > 1e-3  # the payload counts


def test_uicker_kahn_on_casadi_symbols() -> None:
    import casadi as ca

    from dynamics import ops

    arm = robots.get("stanford")
    q, qd, qdd = (ca.SX.sym(s, arm.dof) for s in ("q", "qd", "qdd"))
    f = ca.Function("f", [q, qd, qdd], [lagrange.torques(arm, q, qd, qdd, ops=ops.casadi_ops())])
    x, v, a = states(arm, 3, seed=16)
    ref = rnea(arm, x, v, a)
    got = np.array([np.asarray(f(x[k], v[k], a[k])).ravel() for k in range(3)])
    assert_close(got, ref, x, "Uicker/Kahn on casadi")
