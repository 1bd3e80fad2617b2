from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.job_out_status import JobOutStatus
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.job_out_error_type_0 import JobOutErrorType0


T = TypeVar("T", bound="JobOut")


@_attrs_define
class JobOut:
    """
    Attributes:
        created (float):
        id (str):
        status (JobOutStatus):
        updated (float):
        error (JobOutErrorType0 | None | Unset):
        plan_id (None | str | Unset):
    """

    created: float
    id: str
    status: JobOutStatus
    updated: float
    error: JobOutErrorType0 | None | Unset = UNSET
    plan_id: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.job_out_error_type_0 import JobOutErrorType0

        created = self.created

        id = self.id

        status = self.status.value

        updated = self.updated

        error: dict[str, Any] | None | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        elif isinstance(self.error, JobOutErrorType0):
            error = self.error.to_dict()
        else:
            error = self.error

        plan_id: None | str | Unset
        if isinstance(self.plan_id, Unset):
            plan_id = UNSET
        else:
            plan_id = self.plan_id

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "created": created,
                "id": id,
                "status": status,
                "updated": updated,
            }
        )
        if error is not UNSET:
            field_dict["error"] = error
        if plan_id is not UNSET:
            field_dict["plan_id"] = plan_id

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.job_out_error_type_0 import JobOutErrorType0

        d = dict(src_dict)
        created = d.pop("created")

        id = d.pop("id")

        status = JobOutStatus(d.pop("status"))

        updated = d.pop("updated")

        def _parse_error(data: object) -> JobOutErrorType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                error_type_0 = JobOutErrorType0.from_dict(data)

                return error_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobOutErrorType0 | None | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

        def _parse_plan_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        plan_id = _parse_plan_id(d.pop("plan_id", UNSET))

        job_out = cls(
            created=created,
            id=id,
            status=status,
            updated=updated,
            error=error,
            plan_id=plan_id,
        )

        job_out.additional_properties = d
        return job_out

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
