"""User arms from DH tables (the request's rows), validated field by field.

Each row (one joint and the link it moves), standard DH
``A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)``; the joint value is added to
``theta`` (revolute) or ``d`` (prismatic). Keys and defaults:

=================  ==========================================================
``type``           ``"revolute"`` (default) or ``"prismatic"``
``a, d``           m, default 0
``alpha, theta``   rad, default 0
``mass``           kg, default 0 (must be >= 0)
``com``            [x, y, z] m in the link frame, default [0, 0, 0]
``inertia``        [Ixx, Iyy, Izz] or a 3x3 matrix about the centre of mass,
                   kg·m², default zeros; must be symmetric, positive
                   semi-definite and satisfy the triangle inequality
``min_position``   rad / m, default −π (revolute) or 0 (prismatic)
``max_position``   rad / m, default +π (revolute) or 1 m (prismatic)
``max_velocity``   rad/s or m/s, default 2 / 0.5 (nominal)
``max_acceleration`` rad/s² or m/s², default 5 / 2 (nominal)
``max_effort``     N·m or N, default 100 / 500 (nominal, for reports only: the
                   joint's effort is then unknown and torque-limited plans need
                   the request's ``limits.max_effort``)
``name``           joint name, default ``joint<i+1>``
=================  ==========================================================

Every invalid value raises :class:`InvalidModel` whose pointer names the
row and field, e.g. ``/links/2/mass`` (the prefix is ``pointer_prefix``).
The arm is marked ``spherical_wrist`` when its last three axes meet in one
point; with a1 = 0 as well, ``dynamics.ik`` then uses the closed form.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from dynamics import ranges
from dynamics.errors import InvalidModel
from dynamics.ik_closed import wrist_point
from dynamics.model import Arm, JointLimits
from dynamics.robots.dh import DHLink, arm_from_dh, trans

KINDS = ("revolute", "prismatic")
DEFAULTS: dict[str, dict[str, float]] = {
    "revolute": {"min_position": -math.pi, "max_position": math.pi, "max_velocity": 2.0,
                 "max_acceleration": 5.0, "max_effort": 100.0},
    "prismatic": {"min_position": 0.0, "max_position": 1.0, "max_velocity": 0.5,
                  "max_acceleration": 2.0, "max_effort": 500.0},
}
SCALARS = ("a", "d", "alpha", "theta", "mass", "min_position", "max_position", "max_velocity",
           "max_acceleration", "max_effort")
KEYS = frozenset((*SCALARS, "type", "com", "inertia", "name"))
MAX_LINKS = 32
#: The row's geometry and its plausible magnitudes (``dynamics.ranges``).
GEOMETRY = {"a": (ranges.LENGTH, "m"), "d": (ranges.LENGTH, "m"),
            "alpha": (ranges.ANGLE, "rad"), "theta": (ranges.ANGLE, "rad")}


def _number(value: object, ptr: str, fld: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InvalidModel(f"{fld} must be a finite number, got {value!r}", pointer=ptr,
                           field=fld, value=repr(value))
    return float(value)


def _array(value: object, shapes: tuple[tuple[int, ...], ...], ptr: str, fld: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        arr = np.full(1, np.nan)
    if isinstance(value, str | bytes) or arr.shape not in shapes or not np.all(np.isfinite(arr)):
        raise InvalidModel(f"{fld} must be finite numbers of shape {' or '.join(map(str, shapes))}"
                           f", got {value!r}", pointer=ptr, field=fld, value=repr(value))
    return arr


def _row(raw: object, i: int, prefix: str) -> DHLink:
    ptr = f"{prefix}/{i}"
    if not isinstance(raw, Mapping):
        raise InvalidModel(f"row {i} must be an object", pointer=ptr)
    for key in raw:
        if key not in KEYS:
            raise InvalidModel(f"unknown key {key!r} in row {i} (known: {sorted(KEYS)})",
                               pointer=f"{ptr}/{key}", field=str(key))
    kind = raw.get("type", "revolute")
    if kind not in KINDS:
        raise InvalidModel(f"unknown joint type {kind!r} (expected one of {KINDS})",
                           pointer=f"{ptr}/type", field="type", value=repr(kind))
    vals = {**{"a": 0.0, "d": 0.0, "alpha": 0.0, "theta": 0.0, "mass": 0.0}, **DEFAULTS[kind]}
    for fld in SCALARS:
        if fld in raw:
            vals[fld] = _number(raw[fld], f"{ptr}/{fld}", fld)
    for fld, (largest, unit) in GEOMETRY.items():  # limits and the body check their own
        ranges.within(vals[fld], largest, f"{ptr}/{fld}", fld, unit)
    com = _array(raw.get("com", [0.0, 0.0, 0.0]), ((3,),), f"{ptr}/com", "com")
    inertia = _array(raw.get("inertia", [0.0, 0.0, 0.0]), ((3,), (3, 3)), f"{ptr}/inertia",
                     "inertia")
    name = raw.get("name", f"joint{i + 1}")
    if not isinstance(name, str) or not name or len(name) > 100:
        raise InvalidModel("name must be a non-empty string (<= 100 chars)",
                           pointer=f"{ptr}/name", field="name")
    limits = JointLimits(vals["min_position"], vals["max_position"], vals["max_velocity"],
                         vals["max_acceleration"], vals["max_effort"],
                         effort_known="max_effort" in raw)
    return DHLink(kind, vals["a"], vals["d"], vals["alpha"], vals["theta"], vals["mass"],
                  tuple(com.tolist()), tuple(inertia.ravel().tolist()), limits, name=name)


def _tool(tool: object) -> np.ndarray:
    if tool is None:
        return np.eye(4)
    arr = _array(tool, ((3,), (4, 4)), "/tool", "tool")
    ranges.within(arr[:3] if arr.shape == (3,) else arr[:3, 3], ranges.LENGTH, "/tool",
                  "tool offset", "m")
    if arr.shape == (3,):
        return trans(*arr)
    rot = arr[:3, :3]
    if (not np.allclose(rot.T @ rot, np.eye(3), atol=1e-9) or np.linalg.det(rot) < 0
            or not np.allclose(arr[3], [0, 0, 0, 1])):
        raise InvalidModel("tool must be a rigid homogeneous transform", pointer="/tool",
                           field="tool")
    return arr


def _repoint(exc: InvalidModel, names: list[str], prefix: str) -> InvalidModel:
    """Move a model error ('joints/<name>/f' or 'links/link<k>/f') onto its row."""
    parts = exc.pointer.strip("/").split("/")
    row = None
    if len(parts) >= 2 and parts[0] == "joints" and parts[1] in names:
        row = names.index(parts[1])
    elif len(parts) >= 2 and parts[0] == "links" and parts[1].startswith("link"):
        row = int(parts[1][4:]) - 1
    if row is None:
        return exc
    fld = parts[2] if len(parts) > 2 else ""
    return InvalidModel(exc.message.split(": ", 1)[-1], pointer=f"{prefix}/{row}/{fld}",
                        **exc.values)


def arm_from_dh_table(name: str, rows: Sequence[Any], *,
                      gravity: Sequence[float] = (0.0, 0.0, -9.81),
                      tool: object = None, pointer_prefix: str = "/links") -> Arm:
    """A validated :class:`Arm` from DH rows (see the module doc for the keys);
    ``gravity`` (3,) m/s² in the base frame; ``tool`` None, a hand-point
    offset (3,) m or a 4x4 transform in the last link frame."""
    if not isinstance(rows, Sequence) or isinstance(rows, str | bytes) or not rows:
        raise InvalidModel("a DH table needs at least one row", pointer=pointer_prefix)
    if len(rows) > MAX_LINKS:
        raise InvalidModel(f"{len(rows)} rows, more than {MAX_LINKS}", pointer=pointer_prefix,
                           rows=len(rows), limit=MAX_LINKS)
    links = [_row(raw, i, pointer_prefix) for i, raw in enumerate(rows)]
    names = [link.name for link in links]
    dup = [i for i, n in enumerate(names) if n in names[:i]]
    if dup:
        raise InvalidModel(f"joint names must be unique, got {names}",
                           pointer=f"{pointer_prefix}/{dup[0]}/name", name=names[dup[0]])
    grav = tuple(_array(gravity, ((3,),), "/gravity", "gravity").tolist())
    ranges.within(grav, ranges.GRAVITY, "/gravity", "gravity", "m/s²")
    tool_t = _tool(tool)
    try:
        arm = arm_from_dh(name, links, gravity=grav, tool=tool_t, strict=True)
    except InvalidModel as exc:
        raise _repoint(exc, names, pointer_prefix) from None
    if wrist_point(arm) is None:
        return arm
    return arm_from_dh(name, links, gravity=grav, tool=tool_t, spherical_wrist=True, strict=True)
