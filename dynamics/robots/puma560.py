"""PUMA 560 (Corke & Armstrong-Hélouvry 1994, as in the Robotics Toolbox).

Velocity and acceleration limits are NOMINAL test values chosen by phaseplan
(the DH tables give none), not vendor data. Effort limits are the commonly
quoted continuous joint torques (N·m)."""

from __future__ import annotations

import numpy as np

from dynamics.model import Arm, Drive, JointLimits
from dynamics.robots.dh import DHLink, arm_from_dh

D = np.deg2rad
MAX_VELOCITY = (2.0, 2.0, 2.5, 4.5, 4.5, 4.5)  # rad/s, nominal
MAX_ACCELERATION = (5.0, 5.0, 6.0, 10.0, 10.0, 10.0)  # rad/s², nominal
MAX_EFFORT = (97.6, 186.4, 89.4, 24.2, 20.1, 21.3)  # N·m

QZ = np.zeros(6)
QR = np.array([0, np.pi / 2, -np.pi / 2, 0, 0, 0])
QS = np.array([0, 0, -np.pi / 2, 0, 0, 0])
QN = np.array([0, np.pi / 4, np.pi, 0, np.pi / 4, 0])

_ROWS = [
    # d, a, alpha, m, r, I, qlim, Jm, G, B, Tc(+,-)
    (0.67183, 0.0, D(90), 0.0, (0, 0, 0), (0, 0.35, 0), (-2.79253, 2.79253),
     200e-6, -62.6111, 1.48e-3, (0.395, -0.435)),
    (0.0, 0.4318, 0.0, 17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539),
     (-0.7854, 3.92699), 200e-6, 107.815, 0.817e-3, (0.126, -0.071)),
    (0.15005, 0.0203, D(-90), 4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125),
     (-3.92699, 0.7854), 200e-6, -53.7063, 1.38e-3, (0.132, -0.105)),
    (0.4318, 0.0, D(90), 0.82, (0, 0.019, 0), (1.8e-3, 1.3e-3, 1.8e-3),
     (-1.91986, 2.96706), 33e-6, 76.0364, 71.2e-6, (11.2e-3, -16.9e-3)),
    (0.0, 0.0, D(-90), 0.34, (0, 0, 0), (0.3e-3, 0.4e-3, 0.3e-3), (-1.74533, 1.74533),
     33e-6, 71.923, 82.6e-6, (9.26e-3, -14.5e-3)),
    (0.0, 0.0, 0.0, 0.09, (0, 0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3), (-4.64258, 4.64258),
     33e-6, 76.686, 36.7e-6, (3.96e-3, -10.5e-3)),
]


def build() -> Arm:
    links = []
    for i, (d, a, alpha, m, r, inertia, qlim, jm, g, b, tc) in enumerate(_ROWS):
        limits = JointLimits(qlim[0], qlim[1], MAX_VELOCITY[i], MAX_ACCELERATION[i],
                             MAX_EFFORT[i])
        links.append(DHLink("revolute", a, d, alpha, 0.0, m, r, inertia, limits,
                            Drive(jm, g, b, tc[0], tc[1]), name=f"joint{i + 1}"))
    return arm_from_dh("puma560", links, spherical_wrist=True,
                       strict=False)
