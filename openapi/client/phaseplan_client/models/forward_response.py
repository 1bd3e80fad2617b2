from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.hand import Hand


T = TypeVar("T", bound="ForwardResponse")


@_attrs_define
class ForwardResponse:
    """
    Attributes:
        hand (Hand):
        transform (list[list[float]]):
    """

    hand: Hand
    transform: list[list[float]]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        hand = self.hand.to_dict()

        transform = []
        for transform_item_data in self.transform:
            transform_item = transform_item_data

            transform.append(transform_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "hand": hand,
                "transform": transform,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.hand import Hand

        d = dict(src_dict)
        hand = Hand.from_dict(d.pop("hand"))

        transform = []
        _transform = d.pop("transform")
        for transform_item_data in _transform:
            transform_item = cast(list[float], transform_item_data)

            transform.append(transform_item)

        forward_response = cls(
            hand=hand,
            transform=transform,
        )

        forward_response.additional_properties = d
        return forward_response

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
