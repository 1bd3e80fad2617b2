from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.trajectory_header import TrajectoryHeader
    from ..models.trajectory_point import TrajectoryPoint


T = TypeVar("T", bound="TrajectoryResponse")


@_attrs_define
class TrajectoryResponse:
    """
    Attributes:
        header (TrajectoryHeader): Where the samples come from: the stored plan, its method, the time base.
        joint_names (list[str]):
        method (str):
        points (list[TrajectoryPoint]):
    """

    header: TrajectoryHeader
    joint_names: list[str]
    method: str
    points: list[TrajectoryPoint]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        header = self.header.to_dict()

        joint_names = self.joint_names

        method = self.method

        points = []
        for points_item_data in self.points:
            points_item = points_item_data.to_dict()
            points.append(points_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "header": header,
                "joint_names": joint_names,
                "method": method,
                "points": points,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.trajectory_header import TrajectoryHeader
        from ..models.trajectory_point import TrajectoryPoint

        d = dict(src_dict)
        header = TrajectoryHeader.from_dict(d.pop("header"))

        joint_names = cast(list[str], d.pop("joint_names"))

        method = d.pop("method")

        points = []
        _points = d.pop("points")
        for points_item_data in _points:
            points_item = TrajectoryPoint.from_dict(points_item_data)

            points.append(points_item)

        trajectory_response = cls(
            header=header,
            joint_names=joint_names,
            method=method,
            points=points,
        )

        trajectory_response.additional_properties = d
        return trajectory_response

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
