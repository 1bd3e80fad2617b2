from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TorqueOut")


@_attrs_define
class TorqueOut:
    """
    Attributes:
        max_effort (list[float]):
        peak (list[float]):
        ratio (list[float]):
    """

    max_effort: list[float]
    peak: list[float]
    ratio: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        max_effort = self.max_effort

        peak = self.peak

        ratio = self.ratio

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "max_effort": max_effort,
                "peak": peak,
                "ratio": ratio,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        max_effort = cast(list[float], d.pop("max_effort"))

        peak = cast(list[float], d.pop("peak"))

        ratio = cast(list[float], d.pop("ratio"))

        torque_out = cls(
            max_effort=max_effort,
            peak=peak,
            ratio=ratio,
        )

        torque_out.additional_properties = d
        return torque_out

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
