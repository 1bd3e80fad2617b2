"""User robots (POST /robots): a stored definition -> a registered Arm.

A definition is the POST /robots body as a dict: ``{"name", "dh": {...}}`` or
``{"name", "urdf": "<robot ...>"}``. Job worker processes re-register the
definition before solving, so user robots work everywhere a built-in does.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics import robots
from dynamics.model import Arm
from dynamics.robots import urdf, user


def build(definition: dict[str, Any]) -> Arm:
    """The Arm a definition describes (validated by the library: InvalidModel)."""
    name = str(definition["name"])
    if definition.get("urdf") is not None:
        return urdf.arm_from_urdf_string(name, str(definition["urdf"]))
    dh = definition["dh"]
    tool = dh.get("tool")
    return user.arm_from_dh_table(name, list(dh["rows"]),
                                  gravity=tuple(dh.get("gravity", (0.0, 0.0, -9.81))),
                                  tool=None if tool is None else np.asarray(tool, dtype=float),
                                  pointer_prefix="/dh/rows")


def register(definition: dict[str, Any]) -> Arm:
    return robots.register(build(definition))


def resolve(name: str, definition: dict[str, Any] | None) -> Arm:
    """The arm called ``name``, registering ``definition`` first if given."""
    if definition is not None:
        try:
            return robots.get(name)
        except Exception:
            return register(definition)
    return robots.get(name)
