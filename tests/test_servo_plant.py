"""The simulated plant against closed-form answers on a one-link pendulum.

A point mass m at distance L on a revolute joint whose axis is horizontal
(gravity along -y, the link swinging in the x-y plane):
    (m L² + G² Jm) θ̈ = τ − m g L cos θ − G² B θ̇.
Small oscillations about θ = −π/2 have ω = sqrt(m g L / I); viscous friction
decays the amplitude as exp(−G² B t / (2 I)).
"""

from __future__ import annotations

import numpy as np
import pytest

from dynamics.model import Drive, JointLimits
from dynamics.robots.dh import DHLink, arm_from_dh
from servo.plant import Encoder, Plant, PlantOptions, Push

M, L, G_ACC = 2.0, 0.5, 9.81


def pendulum(drive: Drive | None = None, effort: float = 100.0):  # type: ignore[no-untyped-def]
    lim = JointLimits(-10.0, 10.0, 10.0, 50.0, effort)
    link = DHLink("revolute", L, 0.0, 0.0, mass=M, com=(0.0, 0.0, 0.0),
                  inertia=(0.0, 0.0, 0.0), limits=lim, drive=drive or Drive())
    return arm_from_dh("pendulum", [link], gravity=(0.0, -G_ACC, 0.0), strict=False)


def swing(plant: Plant, seconds: float, dt: float = 1e-3) -> np.ndarray:
    out = []
    for _ in range(round(seconds / dt)):
        out.append(plant.q[0])
        plant.step(np.zeros(1), dt)
    return np.array(out)


def test_small_oscillation_matches_closed_form() -> None:
    amp = 0.01
    plant = Plant(pendulum(), np.array([-np.pi / 2 + amp]))
    theta = swing(plant, 1.0)
    t = np.arange(theta.size) * 1e-3
    omega = np.sqrt(G_ACC / L)
    expected = -np.pi / 2 + amp * np.cos(omega * t)
    # Nonlinearity shifts the frequency by amp²/16 (~6e-6 relative): < 1e-6 rad here.
    assert np.max(np.abs(theta - expected)) < 1e-6


def test_drive_reflects_motor_inertia_and_viscous_friction() -> None:
    jm, gear, b = 1e-3, 10.0, 2e-3
    arm = pendulum(Drive(motor_inertia=jm, gear_ratio=gear, viscous=b))
    amp = 0.01
    plant = Plant(arm, np.array([-np.pi / 2 + amp]), options=PlantOptions(drive=True))
    theta = swing(plant, 2.0)
    t = np.arange(theta.size) * 1e-3
    inertia = M * L * L + gear**2 * jm
    sigma = gear**2 * b / (2 * inertia)
    omega = np.sqrt(np.sqrt(M * G_ACC * L / inertia) ** 2 - sigma**2)
    expected = -np.pi / 2 + amp * np.exp(-sigma * t) * (np.cos(omega * t)
                                                        + sigma / omega * np.sin(omega * t))
    assert np.max(np.abs(theta - expected)) < 2e-6


def test_saturation_clips_and_flags() -> None:
    plant = Plant(pendulum(effort=5.0), np.array([0.0]), options=PlantOptions(saturate=True))
    plant.step(np.array([50.0]), 1e-3)
    assert plant.saturated[0]
    # Starting horizontal at rest: θ̈ = (τ_applied − m g L) / (m L²) with τ_applied = 5.
    a = (5.0 - M * G_ACC * L) / (M * L * L)
    assert plant.qd[0] == pytest.approx(a * 1e-3, rel=1e-4)


def test_push_delivers_its_impulse() -> None:
    # At the bottom, at rest, a 1 ms push of 10 N·m gives Δθ̇ = 10·1e-3 / (m L²).
    plant = Plant(pendulum(), np.array([-np.pi / 2]),
                  options=PlantOptions(pushes=[Push(0.0, 1e-3, np.array([10.0]))]))
    plant.step(np.zeros(1), 1e-3)
    assert plant.qd[0] == pytest.approx(10.0 * 1e-3 / (M * L * L), rel=1e-4)
    before = plant.qd[0]
    plant.step(np.zeros(1), 1e-6)  # the push is over: only gravity (≈0 at the bottom)
    assert plant.qd[0] == pytest.approx(before, abs=1e-6)


def test_brake_holds_a_joint_still() -> None:
    plant = Plant(pendulum(), np.array([0.3]), np.array([1.0]))
    plant.step(np.array([np.nan]), 1e-3)
    assert plant.q[0] == 0.3 and plant.qd[0] == 0.0


def test_encoder_quantizes_and_adds_seeded_noise() -> None:
    res = 2 * np.pi / 4096
    enc = Encoder(resolution=res, position_noise=1e-4, velocity_noise=1e-3, seed=7)
    plant = Plant(pendulum(), np.array([0.123456]), options=PlantOptions(encoder=enc))
    q, qd = plant.measure()
    assert np.allclose(q / res, np.round(q / res), atol=1e-9)
    assert abs(q[0] - 0.123456) < res + 5e-4
    again = Plant(pendulum(), np.array([0.123456]), options=PlantOptions(encoder=enc)).measure()
    assert q[0] == again[0][0] and qd[0] == again[1][0]


def test_payload_changes_the_true_dynamics_from_its_time() -> None:
    from dynamics.model import Body

    arm = pendulum()
    load = Body(1.0, np.zeros(3), np.zeros((3, 3)), strict=False)
    plant = Plant(arm, np.array([0.0]),
                  options=PlantOptions(payload=load, payload_time=1e-3))
    plant.step(np.zeros(1), 1e-3)  # unloaded: θ̈ = −g/L
    assert plant.qd[0] == pytest.approx(-G_ACC / L * 1e-3, rel=1e-3)
    v = plant.qd[0]
    plant.step(np.zeros(1), 1e-3)  # loaded at the tip: the same −g/L for a point mass
    assert plant.qd[0] - v == pytest.approx(-G_ACC / L * 1e-3, rel=1e-3)
    # A point load m2 half way along the link: θ̈ = −g (M L + m2 L/2) / (M L² + m2 L²/4).
    m2 = 2.0
    mid_load = Body(m2, np.array([-L / 2, 0.0, 0.0]), np.zeros((3, 3)), strict=False)
    p2 = Plant(arm, np.array([0.0]), options=PlantOptions(payload=mid_load))
    p2.step(np.zeros(1), 1e-3)
    expected = -G_ACC * (M * L + m2 * L / 2) / (M * L * L + m2 * L * L / 4)
    assert p2.qd[0] == pytest.approx(expected * 1e-3, rel=1e-3)
