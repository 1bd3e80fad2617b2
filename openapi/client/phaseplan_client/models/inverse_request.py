from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.hand_pose import HandPose


T = TypeVar("T", bound="InverseRequest")


@_attrs_define
class InverseRequest:
    """
    Attributes:
        hand (HandPose):
        robot (str):
        near (list[float] | None | Unset):
    """

    hand: HandPose
    robot: str
    near: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        hand = self.hand.to_dict()

        robot = self.robot

        near: list[float] | None | Unset
        if isinstance(self.near, Unset):
            near = UNSET
        elif isinstance(self.near, list):
            near = self.near

        else:
            near = self.near

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "hand": hand,
                "robot": robot,
            }
        )
        if near is not UNSET:
            field_dict["near"] = near

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.hand_pose import HandPose

        d = dict(src_dict)
        hand = HandPose.from_dict(d.pop("hand"))

        robot = d.pop("robot")

        def _parse_near(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                near_type_0 = cast(list[float], data)

                return near_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        near = _parse_near(d.pop("near", UNSET))

        inverse_request = cls(
            hand=hand,
            robot=robot,
            near=near,
        )

        return inverse_request
