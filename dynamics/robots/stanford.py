"""Stanford (Scheinman) arm — the paper's example (Paul 1972/1981, as in the
Robotics Toolbox). Joint 3 is prismatic (theta fixed at −90°, q3 = d3).

CAUTION: the centre-of-mass offsets of links 2, 3 and 6 (−1.054, −6.447,
1.554 m) are physically implausible — probably a unit slip in the source
tables. They are kept as given so that results stay comparable with other
tools. Velocity, acceleration and effort limits are NOMINAL test values
chosen by phaseplan (the sources give none); the effort limits are sized so
that gravity alone (which these offsets make large) stays within them.

``tool_length`` places the paper's hand point H (midway between the
fingertips) along z6."""

from __future__ import annotations

import numpy as np

from dynamics.model import Arm, Drive, JointLimits
from dynamics.robots.dh import DHLink, arm_from_dh, trans

D = np.deg2rad
MAX_VELOCITY = (1.5, 1.5, 0.5, 3.0, 3.0, 3.0)  # rad/s, m/s for joint 3; nominal
MAX_ACCELERATION = (4.0, 4.0, 2.0, 8.0, 8.0, 8.0)  # rad/s², m/s² for joint 3; nominal
MAX_EFFORT = (800.0, 800.0, 400.0, 100.0, 100.0, 100.0)  # N·m, N for joint 3; nominal

_ROWS = [
    # kind, theta, d, a, alpha, m, r, I, qlim, Jm
    ("revolute", 0.0, 0.412, 0.0, D(-90), 9.29, (0, 0.0175, -0.1105), (0.276, 0.255, 0.071),
     (D(-170), D(170)), 0.953),
    ("revolute", 0.0, 0.154, 0.0, D(90), 5.01, (0, -1.054, 0), (0.108, 0.018, 0.100),
     (D(-170), D(170)), 2.193),
    ("prismatic", D(-90), 0.0, 0.0203, 0.0, 4.25, (0, 0, -6.447), (2.51, 2.51, 0.006),
     (0.3048, 1.27), 0.782),
    ("revolute", 0.0, 0.0, 0.0, D(-90), 1.08, (0, 0.092, -0.054), (0.002, 0.001, 0.001),
     (D(-170), D(170)), 0.106),
    ("revolute", 0.0, 0.0, 0.0, D(90), 0.63, (0, 0.566, 0.003), (0.003, 0.0004, 0.0),
     (D(-90), D(90)), 0.097),
    ("revolute", 0.0, 0.0, 0.0, 0.0, 0.51, (0, 0, 1.554), (0.013, 0.013, 0.0003),
     (D(-170), D(170)), 0.020),
]


def build(tool_length: float = 0.0) -> Arm:
    links = []
    for i, (kind, theta, d, a, alpha, m, r, inertia, qlim, jm) in enumerate(_ROWS):
        limits = JointLimits(qlim[0], qlim[1], MAX_VELOCITY[i], MAX_ACCELERATION[i],
                             MAX_EFFORT[i])
        links.append(DHLink(kind, a, d, alpha, theta, m, r, inertia, limits,
                            Drive(jm, 1.0), name=f"joint{i + 1}"))
    return arm_from_dh("stanford", links, tool=trans(0, 0, tool_length), spherical_wrist=True,
                       strict=False)
