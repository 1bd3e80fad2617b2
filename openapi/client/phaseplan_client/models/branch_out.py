from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.branch_out_arm import BranchOutArm
from ..models.branch_out_elbow_type_0 import BranchOutElbowType0
from ..models.branch_out_wrist import BranchOutWrist

T = TypeVar("T", bound="BranchOut")


@_attrs_define
class BranchOut:
    """The IK branch of a solution; ``elbow`` null for an arm without that choice
    (joint 3 prismatic: the Stanford arm).

        Attributes:
            arm (BranchOutArm):
            elbow (BranchOutElbowType0 | None):
            wrist (BranchOutWrist):
    """

    arm: BranchOutArm
    elbow: BranchOutElbowType0 | None
    wrist: BranchOutWrist
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        arm = self.arm.value

        elbow: None | str
        if isinstance(self.elbow, BranchOutElbowType0):
            elbow = self.elbow.value
        else:
            elbow = self.elbow

        wrist = self.wrist.value

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "arm": arm,
                "elbow": elbow,
                "wrist": wrist,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        arm = BranchOutArm(d.pop("arm"))

        def _parse_elbow(data: object) -> BranchOutElbowType0 | None:
            if data is None:
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                elbow_type_0 = BranchOutElbowType0(data)

                return elbow_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BranchOutElbowType0 | None, data)

        elbow = _parse_elbow(d.pop("elbow"))

        wrist = BranchOutWrist(d.pop("wrist"))

        branch_out = cls(
            arm=arm,
            elbow=elbow,
            wrist=wrist,
        )

        branch_out.additional_properties = d
        return branch_out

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
