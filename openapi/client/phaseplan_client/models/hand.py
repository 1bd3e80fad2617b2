from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Hand")


@_attrs_define
class Hand:
    """
    Attributes:
        angles (list[float]): (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi)
        position (list[float]):
        angle_rates (list[float] | None | Unset):
        angular_velocity (list[float] | None | Unset):
        velocity (list[float] | None | Unset):
    """

    angles: list[float]
    position: list[float]
    angle_rates: list[float] | None | Unset = UNSET
    angular_velocity: list[float] | None | Unset = UNSET
    velocity: list[float] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        angles = self.angles

        position = self.position

        angle_rates: list[float] | None | Unset
        if isinstance(self.angle_rates, Unset):
            angle_rates = UNSET
        elif isinstance(self.angle_rates, list):
            angle_rates = self.angle_rates

        else:
            angle_rates = self.angle_rates

        angular_velocity: list[float] | None | Unset
        if isinstance(self.angular_velocity, Unset):
            angular_velocity = UNSET
        elif isinstance(self.angular_velocity, list):
            angular_velocity = self.angular_velocity

        else:
            angular_velocity = self.angular_velocity

        velocity: list[float] | None | Unset
        if isinstance(self.velocity, Unset):
            velocity = UNSET
        elif isinstance(self.velocity, list):
            velocity = self.velocity

        else:
            velocity = self.velocity

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "angles": angles,
                "position": position,
            }
        )
        if angle_rates is not UNSET:
            field_dict["angle_rates"] = angle_rates
        if angular_velocity is not UNSET:
            field_dict["angular_velocity"] = angular_velocity
        if velocity is not UNSET:
            field_dict["velocity"] = velocity

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        angles = cast(list[float], d.pop("angles"))

        position = cast(list[float], d.pop("position"))

        def _parse_angle_rates(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                angle_rates_type_0 = cast(list[float], data)

                return angle_rates_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        angle_rates = _parse_angle_rates(d.pop("angle_rates", UNSET))

        def _parse_angular_velocity(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                angular_velocity_type_0 = cast(list[float], data)

                return angular_velocity_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        angular_velocity = _parse_angular_velocity(d.pop("angular_velocity", UNSET))

        def _parse_velocity(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                velocity_type_0 = cast(list[float], data)

                return velocity_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        velocity = _parse_velocity(d.pop("velocity", UNSET))

        hand = cls(
            angles=angles,
            position=position,
            angle_rates=angle_rates,
            angular_velocity=angular_velocity,
            velocity=velocity,
        )

        hand.additional_properties = d
        return hand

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
