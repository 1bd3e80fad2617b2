from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TypicalSummary")


@_attrs_define
class TypicalSummary:
    """A stored typical trajectory: D, E and their partials at ``knots`` knots
    ``spacing`` s apart along one method's plan (docs/servo.md).

        Attributes:
            arm_hash (str): content hash of the arm the terms were computed for
            dof (int):
            duration (float): s, the plan's
            knots (int):
            method (str):
            plan_id (str):
            radius_q (float): 'nearby': every joint within this, rad or m
            radius_qd (float): 'nearby': every joint within this, rad/s or m/s
            robot (str):
            spacing (float): s between knots
            url (str):
    """

    arm_hash: str
    dof: int
    duration: float
    knots: int
    method: str
    plan_id: str
    radius_q: float
    radius_qd: float
    robot: str
    spacing: float
    url: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        arm_hash = self.arm_hash

        dof = self.dof

        duration = self.duration

        knots = self.knots

        method = self.method

        plan_id = self.plan_id

        radius_q = self.radius_q

        radius_qd = self.radius_qd

        robot = self.robot

        spacing = self.spacing

        url = self.url

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "arm_hash": arm_hash,
                "dof": dof,
                "duration": duration,
                "knots": knots,
                "method": method,
                "plan_id": plan_id,
                "radius_q": radius_q,
                "radius_qd": radius_qd,
                "robot": robot,
                "spacing": spacing,
                "url": url,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        arm_hash = d.pop("arm_hash")

        dof = d.pop("dof")

        duration = d.pop("duration")

        knots = d.pop("knots")

        method = d.pop("method")

        plan_id = d.pop("plan_id")

        radius_q = d.pop("radius_q")

        radius_qd = d.pop("radius_qd")

        robot = d.pop("robot")

        spacing = d.pop("spacing")

        url = d.pop("url")

        typical_summary = cls(
            arm_hash=arm_hash,
            dof=dof,
            duration=duration,
            knots=knots,
            method=method,
            plan_id=plan_id,
            radius_q=radius_q,
            radius_qd=radius_qd,
            robot=robot,
            spacing=spacing,
            url=url,
        )

        typical_summary.additional_properties = d
        return typical_summary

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
