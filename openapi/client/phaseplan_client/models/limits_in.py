from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="LimitsIn")


@_attrs_define
class LimitsIn:
    """Limits tightening the robot's (per joint, SI); magnitudes within
    ``planners.problem.LIMIT_RANGES``.

        Attributes:
            max_acceleration (list[float] | None | Unset):
            max_effort (list[float] | None | Unset):
            max_position (list[float] | None | Unset):
            max_velocity (list[float] | None | Unset):
            min_acceleration (list[float] | None | Unset):
            min_position (list[float] | None | Unset):
            min_velocity (list[float] | None | Unset):
    """

    max_acceleration: list[float] | None | Unset = UNSET
    max_effort: list[float] | None | Unset = UNSET
    max_position: list[float] | None | Unset = UNSET
    max_velocity: list[float] | None | Unset = UNSET
    min_acceleration: list[float] | None | Unset = UNSET
    min_position: list[float] | None | Unset = UNSET
    min_velocity: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        max_acceleration: list[float] | None | Unset
        if isinstance(self.max_acceleration, Unset):
            max_acceleration = UNSET
        elif isinstance(self.max_acceleration, list):
            max_acceleration = self.max_acceleration

        else:
            max_acceleration = self.max_acceleration

        max_effort: list[float] | None | Unset
        if isinstance(self.max_effort, Unset):
            max_effort = UNSET
        elif isinstance(self.max_effort, list):
            max_effort = self.max_effort

        else:
            max_effort = self.max_effort

        max_position: list[float] | None | Unset
        if isinstance(self.max_position, Unset):
            max_position = UNSET
        elif isinstance(self.max_position, list):
            max_position = self.max_position

        else:
            max_position = self.max_position

        max_velocity: list[float] | None | Unset
        if isinstance(self.max_velocity, Unset):
            max_velocity = UNSET
        elif isinstance(self.max_velocity, list):
            max_velocity = self.max_velocity

        else:
            max_velocity = self.max_velocity

        min_acceleration: list[float] | None | Unset
        if isinstance(self.min_acceleration, Unset):
            min_acceleration = UNSET
        elif isinstance(self.min_acceleration, list):
            min_acceleration = self.min_acceleration

        else:
            min_acceleration = self.min_acceleration

        min_position: list[float] | None | Unset
        if isinstance(self.min_position, Unset):
            min_position = UNSET
        elif isinstance(self.min_position, list):
            min_position = self.min_position

        else:
            min_position = self.min_position

        min_velocity: list[float] | None | Unset
        if isinstance(self.min_velocity, Unset):
            min_velocity = UNSET
        elif isinstance(self.min_velocity, list):
            min_velocity = self.min_velocity

        else:
            min_velocity = self.min_velocity

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if max_acceleration is not UNSET:
            field_dict["max_acceleration"] = max_acceleration
        if max_effort is not UNSET:
            field_dict["max_effort"] = max_effort
        if max_position is not UNSET:
            field_dict["max_position"] = max_position
        if max_velocity is not UNSET:
            field_dict["max_velocity"] = max_velocity
        if min_acceleration is not UNSET:
            field_dict["min_acceleration"] = min_acceleration
        if min_position is not UNSET:
            field_dict["min_position"] = min_position
        if min_velocity is not UNSET:
            field_dict["min_velocity"] = min_velocity

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)

        def _parse_max_acceleration(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                max_acceleration_type_0 = cast(list[float], data)

                return max_acceleration_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        max_acceleration = _parse_max_acceleration(d.pop("max_acceleration", UNSET))

        def _parse_max_effort(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                max_effort_type_0 = cast(list[float], data)

                return max_effort_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        max_effort = _parse_max_effort(d.pop("max_effort", UNSET))

        def _parse_max_position(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                max_position_type_0 = cast(list[float], data)

                return max_position_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        max_position = _parse_max_position(d.pop("max_position", UNSET))

        def _parse_max_velocity(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                max_velocity_type_0 = cast(list[float], data)

                return max_velocity_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        max_velocity = _parse_max_velocity(d.pop("max_velocity", UNSET))

        def _parse_min_acceleration(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                min_acceleration_type_0 = cast(list[float], data)

                return min_acceleration_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        min_acceleration = _parse_min_acceleration(d.pop("min_acceleration", UNSET))

        def _parse_min_position(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                min_position_type_0 = cast(list[float], data)

                return min_position_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        min_position = _parse_min_position(d.pop("min_position", UNSET))

        def _parse_min_velocity(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                min_velocity_type_0 = cast(list[float], data)

                return min_velocity_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        min_velocity = _parse_min_velocity(d.pop("min_velocity", UNSET))

        limits_in = cls(
            max_acceleration=max_acceleration,
            max_effort=max_effort,
            max_position=max_position,
            max_velocity=max_velocity,
            min_acceleration=min_acceleration,
            min_position=min_position,
            min_velocity=min_velocity,
        )

        return limits_in
