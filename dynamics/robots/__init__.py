"""The built-in arms and a registry by name.

``get(name)`` returns an immutable :class:`~dynamics.model.Arm`; built-in arms
are built once and cached. ``register(arm)`` adds a user-defined arm (from a
DH table or URDF) under its name for library users; the service does not use
it (it resolves stored robots by content hash, ``service.userarms``).
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import TYPE_CHECKING

from dynamics.errors import InvalidRequest, UnknownRobot
from dynamics.model import Arm

if TYPE_CHECKING:
    from dynamics.robots.urdf_chain import Chain

_BUILTIN: dict[str, Callable[[], Arm]] = {}
_USER: dict[str, Arm] = {}


def _builtin_builders() -> dict[str, Callable[[], Arm]]:
    if not _BUILTIN:
        from dynamics.robots import puma560, stanford

        _BUILTIN["puma560"] = puma560.build
        _BUILTIN["stanford"] = stanford.build
        try:
            from dynamics.robots import urdf

            _BUILTIN["ur5"] = urdf.build_ur5
            _BUILTIN["panda"] = urdf.build_panda
        except ImportError:  # pragma: no cover - URDF support not built yet
            pass
    return _BUILTIN


@cache
def _build(name: str) -> Arm:
    return _builtin_builders()[name]()


def builtin_names() -> list[str]:
    """Names of the built-in arms."""
    return list(_builtin_builders())


def builtin_named_like(name: str) -> str | None:
    """The built-in name equal to ``name`` ignoring case (reserved), else None."""
    return next((b for b in _builtin_builders() if b.lower() == name.lower()), None)


def builtin_chain(name: str) -> Chain | None:
    """The URDF chain (base link, tool link, locked joints) of a built-in URDF arm;
    None for the DH arms."""
    if name not in ("ur5", "panda") or name not in _builtin_builders():
        return None
    from dynamics.robots import urdf

    return urdf.builtin(name)[1]


def names() -> list[str]:
    """Names of every known arm, built-in first."""
    return list(_builtin_builders()) + sorted(_USER)


def get(name: str) -> Arm:
    """The arm called ``name``; raises UnknownRobot."""
    if name in _USER:
        return _USER[name]
    if name in _builtin_builders():
        return _build(name)
    raise UnknownRobot(f"unknown robot {name!r}; known: {', '.join(names())}",
                       pointer="/robot", robot=name, known=names())


def register(arm: Arm) -> Arm:
    """Add a user arm; a built-in name cannot be replaced."""
    if arm.name in _builtin_builders():
        raise InvalidRequest(f"{arm.name!r} is a built-in robot and cannot be replaced",
                             pointer="/name", name=arm.name)
    _USER[arm.name] = arm
    return arm
