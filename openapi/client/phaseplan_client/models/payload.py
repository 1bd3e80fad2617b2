from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="Payload")


@_attrs_define
class Payload:
    """A rigid payload in the last link frame: mass kg, com m, inertia about
    the com kg·m² (3 principal moments, or 6 = xx, yy, zz, xy, yz, xz).

        Attributes:
            mass (float):
            com (list[float] | Unset):
            inertia (list[float] | Unset):
    """

    mass: float
    com: list[float] | Unset = UNSET
    inertia: list[float] | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        mass = self.mass

        com: list[float] | Unset = UNSET
        if not isinstance(self.com, Unset):
            com = self.com

        inertia: list[float] | Unset
        if isinstance(self.inertia, Unset):
            inertia = UNSET
        else:
            inertia = self.inertia

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mass": mass,
            }
        )
        if com is not UNSET:
            field_dict["com"] = com
        if inertia is not UNSET:
            field_dict["inertia"] = inertia

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        mass = d.pop("mass")

        com = cast(list[float], d.pop("com", UNSET))

        def _parse_inertia(data: object) -> list[float] | Unset:
            if isinstance(data, Unset):
                return data
            if not isinstance(data, list):
                raise TypeError()
            inertia_type_0 = cast(list[float], data)

            return inertia_type_0

        inertia = _parse_inertia(d.pop("inertia", UNSET))

        payload = cls(
            mass=mass,
            com=com,
            inertia=inertia,
        )

        return payload
