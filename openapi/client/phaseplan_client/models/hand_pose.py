from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="HandPose")


@_attrs_define
class HandPose:
    """
    Attributes:
        angles (list[float]): (phi, theta, psi) rad, R = Rz(psi) Ry(theta) Rx(phi)
        position (list[float]):
    """

    angles: list[float]
    position: list[float]

    def to_dict(self) -> dict[str, Any]:
        angles = self.angles

        position = self.position

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "angles": angles,
                "position": position,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        angles = cast(list[float], d.pop("angles"))

        position = cast(list[float], d.pop("position"))

        hand_pose = cls(
            angles=angles,
            position=position,
        )

        return hand_pose
