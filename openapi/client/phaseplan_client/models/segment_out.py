from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.segment_dynamics_out import SegmentDynamicsOut


T = TypeVar("T", bound="SegmentOut")


@_attrs_define
class SegmentOut:
    """
    Attributes:
        duration (float):
        q (list[float]):
        qd (list[float]):
        qdd (list[float]):
        t (float):
        dynamics (None | SegmentDynamicsOut | Unset):
    """

    duration: float
    q: list[float]
    qd: list[float]
    qdd: list[float]
    t: float
    dynamics: None | SegmentDynamicsOut | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.segment_dynamics_out import SegmentDynamicsOut

        duration = self.duration

        q = self.q

        qd = self.qd

        qdd = self.qdd

        t = self.t

        dynamics: dict[str, Any] | None | Unset
        if isinstance(self.dynamics, Unset):
            dynamics = UNSET
        elif isinstance(self.dynamics, SegmentDynamicsOut):
            dynamics = self.dynamics.to_dict()
        else:
            dynamics = self.dynamics

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "duration": duration,
                "q": q,
                "qd": qd,
                "qdd": qdd,
                "t": t,
            }
        )
        if dynamics is not UNSET:
            field_dict["dynamics"] = dynamics

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.segment_dynamics_out import SegmentDynamicsOut

        d = dict(src_dict)
        duration = d.pop("duration")

        q = cast(list[float], d.pop("q"))

        qd = cast(list[float], d.pop("qd"))

        qdd = cast(list[float], d.pop("qdd"))

        t = d.pop("t")

        def _parse_dynamics(data: object) -> None | SegmentDynamicsOut | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                dynamics_type_0 = SegmentDynamicsOut.from_dict(data)

                return dynamics_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SegmentDynamicsOut | Unset, data)

        dynamics = _parse_dynamics(d.pop("dynamics", UNSET))

        segment_out = cls(
            duration=duration,
            q=q,
            qd=qd,
            qdd=qdd,
            t=t,
            dynamics=dynamics,
        )

        segment_out.additional_properties = d
        return segment_out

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
