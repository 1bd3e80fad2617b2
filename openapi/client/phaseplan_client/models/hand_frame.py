from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="HandFrame")


@_attrs_define
class HandFrame:
    """
    Attributes:
        link (None | str): the URDF tool link (null for DH arms)
        transform (list[list[float]]): 4x4: the hand frame in the last joint's link frame (m)
    """

    link: None | str
    transform: list[list[float]]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        link: None | str
        link = self.link

        transform = []
        for transform_item_data in self.transform:
            transform_item = transform_item_data

            transform.append(transform_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "link": link,
                "transform": transform,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)

        def _parse_link(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        link = _parse_link(d.pop("link"))

        transform = []
        _transform = d.pop("transform")
        for transform_item_data in _transform:
            transform_item = cast(list[float], transform_item_data)

            transform.append(transform_item)

        hand_frame = cls(
            link=link,
            transform=transform,
        )

        hand_frame.additional_properties = d
        return hand_frame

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
