from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.plan_summary_methods import PlanSummaryMethods


T = TypeVar("T", bound="PlanSummary")


@_attrs_define
class PlanSummary:
    """One stored plan: GET /plans/{id} has the whole answer.

    Attributes:
        created (float): s since the epoch (UTC)
        id (str):
        methods (PlanSummaryMethods):
        robot (str):
        robot_hash (None | str):
        stored_bytes (int): bytes the stored (compressed) answer takes
    """

    created: float
    id: str
    methods: PlanSummaryMethods
    robot: str
    robot_hash: None | str
    stored_bytes: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        created = self.created

        id = self.id

        methods = self.methods.to_dict()

        robot = self.robot

        robot_hash: None | str
        robot_hash = self.robot_hash

        stored_bytes = self.stored_bytes

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "created": created,
                "id": id,
                "methods": methods,
                "robot": robot,
                "robot_hash": robot_hash,
                "stored_bytes": stored_bytes,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.plan_summary_methods import PlanSummaryMethods

        d = dict(src_dict)
        created = d.pop("created")

        id = d.pop("id")

        methods = PlanSummaryMethods.from_dict(d.pop("methods"))

        robot = d.pop("robot")

        def _parse_robot_hash(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        robot_hash = _parse_robot_hash(d.pop("robot_hash"))

        stored_bytes = d.pop("stored_bytes")

        plan_summary = cls(
            created=created,
            id=id,
            methods=methods,
            robot=robot,
            robot_hash=robot_hash,
            stored_bytes=stored_bytes,
        )

        plan_summary.additional_properties = d
        return plan_summary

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
