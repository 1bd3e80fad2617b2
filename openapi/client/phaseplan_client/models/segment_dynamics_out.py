from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="SegmentDynamicsOut")


@_attrs_define
class SegmentDynamicsOut:
    """
    Attributes:
        d (list[list[float]]):
        e (list[float]):
    """

    d: list[list[float]]
    e: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        d = []
        for d_item_data in self.d:
            d_item = d_item_data

            d.append(d_item)

        e = self.e

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "D": d,
                "E": e,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        d = []
        _d = d.pop("D")
        for d_item_data in _d:
            d_item = cast(list[float], d_item_data)

            d.append(d_item)

        e = cast(list[float], d.pop("E"))

        segment_dynamics_out = cls(
            d=d,
            e=e,
        )

        segment_dynamics_out.additional_properties = d
        return segment_dynamics_out

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
