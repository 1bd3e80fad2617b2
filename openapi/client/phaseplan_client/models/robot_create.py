from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.dh_table import DHTable


T = TypeVar("T", bound="RobotCreate")


@_attrs_define
class RobotCreate:
    """A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text).

    Attributes:
        name (str):
        dh (DHTable | None | Unset):
        urdf (None | str | Unset):
    """

    name: str
    dh: DHTable | None | Unset = UNSET
    urdf: None | str | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.dh_table import DHTable

        name = self.name

        dh: dict[str, Any] | None | Unset
        if isinstance(self.dh, Unset):
            dh = UNSET
        elif isinstance(self.dh, DHTable):
            dh = self.dh.to_dict()
        else:
            dh = self.dh

        urdf: None | str | Unset
        if isinstance(self.urdf, Unset):
            urdf = UNSET
        else:
            urdf = self.urdf

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
            }
        )
        if dh is not UNSET:
            field_dict["dh"] = dh
        if urdf is not UNSET:
            field_dict["urdf"] = urdf

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.dh_table import DHTable

        d = dict(src_dict)
        name = d.pop("name")

        def _parse_dh(data: object) -> DHTable | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dh_type_0 = DHTable.from_dict(data)

                return dh_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(DHTable | None | Unset, data)

        dh = _parse_dh(d.pop("dh", UNSET))

        def _parse_urdf(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        urdf = _parse_urdf(d.pop("urdf", UNSET))

        robot_create = cls(
            name=name,
            dh=dh,
            urdf=urdf,
        )

        return robot_create
