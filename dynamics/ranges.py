"""Physically plausible magnitudes of the numbers that describe an arm (SI units).

Every robot source (DH tables, URDF, payloads) is checked against these, so no
number near the edge of float (1e308 lengths, masses or limits; 1e-200 limits)
reaches the kinematics, the dynamics or a planner, where it would overflow (an
operation count's OverflowError, non-finite segment durations) or plan motions
that take 1e300 s. The bounds are generous on purpose: they refuse only what no
real arm has. A value outside answers :class:`InvalidModel` at its field, with the
value and the bound. The ranges of a plan request's limits,
``planners.problem.LIMIT_RANGES``, are built from these.
"""

from __future__ import annotations

import numpy as np

from dynamics.errors import InvalidModel

LENGTH = 100.0        #: m: |DH a, d|, |URDF origins|, |centre of mass|, |tool offset|
ANGLE = 1e3           #: rad: |DH alpha, theta|, |URDF rpy|
MASS = 1e4            #: kg: a link's or a payload's mass
INERTIA = 1e4         #: kg·m²: |inertia tensor entry|
POSITION = 1e3        #: rad or m: |joint position limit|
GRAVITY = 1e3         #: m/s²: |gravity|
#: (least, largest) magnitude of a joint's velocity (rad/s, m/s), acceleration
#: (rad/s², m/s²) and effort (N·m, N) limit.
VELOCITY = (1e-3, 1e3)
ACCELERATION = (1e-3, 1e6)
EFFORT = (1e-3, 1e6)
LIMITS = {"velocity": VELOCITY, "acceleration": ACCELERATION, "effort": EFFORT}


def within(value: object, largest: float, pointer: str, what: str, unit: str) -> None:
    """Raise InvalidModel at ``pointer`` if any component of ``value`` has a magnitude
    above ``largest`` (``what``/``unit`` name it in the message)."""
    arr = np.abs(np.asarray(value, dtype=float))
    if arr.size and float(np.max(arr)) > largest:
        worst = float(np.asarray(value, dtype=float).ravel()[int(np.argmax(arr))])
        raise InvalidModel(f"{what} {worst:g} {unit} is beyond the plausible magnitude "
                           f"{largest:g} {unit}", pointer=pointer, field=_field(pointer),
                           value=worst, limit=largest)


def between(value: float, bounds: tuple[float, float], pointer: str, what: str,
            unit: str) -> None:
    """Raise InvalidModel at ``pointer`` unless ``bounds[0] <= |value| <= bounds[1]``
    (an infinite value passes: it means "unknown", a soft limit, where the caller
    allows it)."""
    lo, hi = bounds
    size = abs(float(value))
    if np.isfinite(size) and not lo <= size <= hi:
        raise InvalidModel(f"{what} {value:g} {unit} is outside the plausible magnitudes "
                           f"[{lo:g}, {hi:g}] {unit}", pointer=pointer, field=_field(pointer),
                           value=float(value), limit=[lo, hi])


def _field(pointer: str) -> str:
    return pointer.rsplit("/", 1)[-1]
