"""The arm model: pseudo-inertias against direct integrals of hand-checkable
bodies, the joint constants against a matrix exponential, and validation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from dynamics.errors import InvalidModel, InvalidRequest
from dynamics.model import Arm, Body, Joint, JointLimits, skew
from dynamics.robots import puma560

LIM = JointLimits(-1.0, 1.0, 1.0, 1.0, 1.0)


def test_point_mass_pseudo_inertia() -> None:
    c = np.array([0.3, -0.2, 0.5])
    j = Body(2.0, c, np.zeros(3)).pseudo_inertia()
    r = np.append(c, 1.0)
    assert np.allclose(j, 2.0 * np.outer(r, r), atol=1e-15)


def test_uniform_rod_pseudo_inertia() -> None:
    """A thin rod of mass m along x from 0 to L: ∫x² dm = mL²/3, ∫x dm = mL/2."""
    m, length = 3.0, 0.8
    body = Body(m, np.array([length / 2, 0, 0]), np.diag([0, m * length**2 / 12,
                                                              m * length**2 / 12]))
    expect = np.zeros((4, 4))
    expect[0, 0] = m * length**2 / 3
    expect[0, 3] = expect[3, 0] = m * length / 2
    expect[3, 3] = m
    assert np.allclose(body.pseudo_inertia(), expect, atol=1e-15)


def test_rotated_offset_box_against_numerical_integral() -> None:
    """∫ r rᵀ dm over a grid of a solid box, rotated and moved, against the
    pseudo-inertia of its (mass, centre, rotated inertia tensor)."""
    m, (a, b, c) = 2.5, (0.3, 0.2, 0.1)
    k = 40
    u = (np.arange(k) + 0.5) / k - 0.5
    pts = np.stack(np.meshgrid(a * u, b * u, c * u, indexing="ij"), -1).reshape(-1, 3)
    rot = expm(skew(np.array([0.4, -0.7, 0.2])))
    centre = np.array([0.1, 0.25, -0.3])
    world = pts @ rot.T + centre
    r = np.column_stack([world, np.ones(len(world))])
    direct = (m / len(r)) * r.T @ r
    # Midpoint rule: ∫x² over a cell is off by h²/12 per axis, so use the grid's own moments.
    box = np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2]) * m / 12
    grid_fix = m * (1 - 1 / k**2) / 12
    box_grid = np.diag([(b**2 + c**2), (a**2 + c**2), (a**2 + b**2)]) * grid_fix
    body = Body(m, centre, rot @ box_grid @ rot.T)
    assert np.abs(body.pseudo_inertia() - direct).max() < 1e-12
    assert not np.allclose(box, box_grid)  # the correction matters at this grid


def test_pseudo_inertia_round_trip_and_combination(rng: np.random.Generator) -> None:
    b1 = Body(1.5, rng.normal(size=3), np.diag([0.2, 0.3, 0.4]))
    b2 = Body(0.5, rng.normal(size=3), np.diag([0.1, 0.1, 0.15]))
    back = Body.from_pseudo_inertia(b1.pseudo_inertia())
    assert back.mass == pytest.approx(1.5) and np.allclose(back.com, b1.com)
    assert np.allclose(back.inertia, b1.inertia, atol=1e-12)
    both = b1.combined(b2)
    assert both.mass == pytest.approx(2.0)
    assert np.allclose(both.com, (1.5 * b1.com + 0.5 * b2.com) / 2.0)
    assert np.allclose(both.pseudo_inertia(), b1.pseudo_inertia() + b2.pseudo_inertia())


@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
def test_joint_constants_against_exponential(kind: str, rng: np.random.Generator) -> None:
    placement, after = np.eye(4), np.eye(4)
    placement[:3, :3], placement[:3, 3] = expm(skew(rng.normal(size=3))), rng.normal(size=3)
    after[:3, :3], after[:3, 3] = expm(skew(rng.normal(size=3))), rng.normal(size=3)
    axis = rng.normal(size=3)
    joint = Joint("j", kind, placement, axis, after, LIM)  # type: ignore[arg-type]
    unit = axis / np.linalg.norm(axis)
    gen = np.zeros((4, 4))
    if kind == "revolute":
        gen[:3, :3] = skew(unit)
    else:
        gen[:3, 3] = unit
    for q in rng.uniform(-3, 3, size=20):
        expect = placement @ expm(q * gen) @ after
        assert np.abs(joint.transform(q) - expect).max() < 1e-12
        d = (joint.transform(q + 1e-6) - joint.transform(q - 1e-6)) / 2e-6
        assert np.abs(d - joint.Q @ joint.transform(q)).max() < 1e-8


@pytest.mark.parametrize(("kwargs", "pointer"), [
    ({"mass": float("nan")}, "links/b/mass"),
    ({"mass": -0.1}, "links/b/mass"),
    ({"com": [0, np.inf, 0]}, "links/b/com"),
    ({"inertia": [1.0, -0.1, 1.0]}, "links/b/inertia"),  # not PSD
    ({"inertia": [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]}, "links/b/inertia"),  # not symmetric
    ({"inertia": [1.0, 0.1, 0.1]}, "links/b/inertia"),  # triangle inequality (strict)
])
def test_invalid_bodies(kwargs: dict[str, object], pointer: str) -> None:
    args: dict[str, object] = {"mass": 1.0, "com": [0, 0, 0], "inertia": [0.1, 0.1, 0.1]}
    args.update(kwargs)
    with pytest.raises(InvalidModel) as err:
        Body(args["mass"], np.asarray(args["com"]), np.asarray(args["inertia"]),  # type: ignore[arg-type]
             name="b")
    assert err.value.pointer == pointer


def test_triangle_inequality_only_when_strict() -> None:
    Body(1.0, np.zeros(3), np.array([1.0, 0.1, 0.1]), strict=False)  # allowed
    puma560.build()  # the published Puma table needs strict=False (link 1)


@pytest.mark.parametrize(("kwargs", "pointer"), [
    ({"kind": "spherical"}, "joints/j/type"),
    ({"axis": [0, 0, 0]}, "joints/j/axis"),
    ({"placement": np.full((4, 4), np.nan)}, "joints/j/placement"),
    ({"limits": JointLimits(1.0, -1.0, 1.0, 1.0, 1.0)}, "joints/j/min_position"),
    ({"limits": JointLimits(-1.0, 1.0, 0.0, 1.0, 1.0)}, "joints/j/max_velocity"),
    ({"limits": JointLimits(-1.0, 1.0, 1.0, np.inf, 1.0)}, "joints/j/max_acceleration"),
    ({"limits": JointLimits(np.nan, 1.0, 1.0, 1.0, 1.0)}, "joints/j/min_position"),
])
def test_invalid_joints(kwargs: dict[str, object], pointer: str) -> None:
    args: dict[str, object] = {"kind": "revolute", "placement": np.eye(4), "axis": [0, 0, 1],
                               "after": np.eye(4), "limits": LIM}
    args.update(kwargs)
    with pytest.raises(InvalidModel) as err:
        Joint("j", args["kind"], np.asarray(args["placement"]), np.asarray(args["axis"]),  # type: ignore[arg-type]
              np.asarray(args["after"]), args["limits"])  # type: ignore[arg-type]
    assert err.value.pointer == pointer


def test_invalid_arms_and_joint_vectors() -> None:
    joint = Joint("j", "revolute", np.eye(4), np.array([0, 0, 1.0]), np.eye(4), LIM)
    body = Body(1.0, np.zeros(3), np.array([0.1, 0.1, 0.1]))
    with pytest.raises(InvalidModel):
        Arm("a", (), ())
    with pytest.raises(InvalidModel) as err:
        Arm("a", (joint,), (body, body))
    assert err.value.pointer == "links"
    with pytest.raises(InvalidModel):
        Arm("a", (joint,), (body,), gravity=np.array([0, np.nan, 0]))
    arm = Arm("a", (joint,), (body,))
    with pytest.raises(InvalidRequest) as rerr:
        arm.check_q([0.0, 1.0])
    assert rerr.value.pointer == "/q"
    with pytest.raises(InvalidRequest):
        arm.check_q([np.nan])
    heavier = arm.with_payload(Body(0.5, np.array([0, 0, 0.1]), np.zeros(3)))
    assert heavier.bodies[0].mass == pytest.approx(1.5)
    assert np.allclose(arm.gravity_h(), [0, 0, -9.81, 0])
