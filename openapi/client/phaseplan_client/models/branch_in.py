from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.branch_in_arm_type_0 import BranchInArmType0
from ..models.branch_in_elbow_type_0 import BranchInElbowType0
from ..models.branch_in_wrist_type_0 import BranchInWristType0
from ..types import UNSET, Unset

T = TypeVar("T", bound="BranchIn")


@_attrs_define
class BranchIn:
    """The paper's arm/elbow/wrist choices of a closed-form inverse (Puma 560,
    Stanford, DH arms with a spherical wrist): each one or omitted (either).
    Geometric definitions: docs/service.md, dynamics/ik_branch.py.

        Attributes:
            arm (BranchInArmType0 | None | Unset):
            elbow (BranchInElbowType0 | None | Unset):
            wrist (BranchInWristType0 | None | Unset):
    """

    arm: BranchInArmType0 | None | Unset = UNSET
    elbow: BranchInElbowType0 | None | Unset = UNSET
    wrist: BranchInWristType0 | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        arm: None | str | Unset
        if isinstance(self.arm, Unset):
            arm = UNSET
        elif isinstance(self.arm, BranchInArmType0):
            arm = self.arm.value
        else:
            arm = self.arm

        elbow: None | str | Unset
        if isinstance(self.elbow, Unset):
            elbow = UNSET
        elif isinstance(self.elbow, BranchInElbowType0):
            elbow = self.elbow.value
        else:
            elbow = self.elbow

        wrist: None | str | Unset
        if isinstance(self.wrist, Unset):
            wrist = UNSET
        elif isinstance(self.wrist, BranchInWristType0):
            wrist = self.wrist.value
        else:
            wrist = self.wrist

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if arm is not UNSET:
            field_dict["arm"] = arm
        if elbow is not UNSET:
            field_dict["elbow"] = elbow
        if wrist is not UNSET:
            field_dict["wrist"] = wrist

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)

        def _parse_arm(data: object) -> BranchInArmType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                arm_type_0 = BranchInArmType0(data)

                return arm_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BranchInArmType0 | None | Unset, data)

        arm = _parse_arm(d.pop("arm", UNSET))

        def _parse_elbow(data: object) -> BranchInElbowType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                elbow_type_0 = BranchInElbowType0(data)

                return elbow_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BranchInElbowType0 | None | Unset, data)

        elbow = _parse_elbow(d.pop("elbow", UNSET))

        def _parse_wrist(data: object) -> BranchInWristType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                wrist_type_0 = BranchInWristType0(data)

                return wrist_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BranchInWristType0 | None | Unset, data)

        wrist = _parse_wrist(d.pop("wrist", UNSET))

        branch_in = cls(
            arm=arm,
            elbow=elbow,
            wrist=wrist,
        )

        return branch_in
