from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.ready_job_workers import ReadyJobWorkers
from ..types import UNSET, Unset

T = TypeVar("T", bound="Ready")


@_attrs_define
class Ready:
    """Readiness: "ok" when this process can serve plans (the database answers and the
    planner's kernels are loaded). The job workers are reported beside it: jobs are
    accepted (queued) while a worker starts or restarts after a cancelled or timed-out
    job, so their state never makes the instance unready.

        Attributes:
            database (bool):
            queued (int):
            status (str):
            workers (int): job worker processes ready to take a job
            job_reason (str | Unset): why jobs may wait (empty when job_workers is ready or none) Default: ''.
            job_workers (ReadyJobWorkers | Unset): ready: every job worker takes jobs; starting: some are (re)starting (jobs
                wait in the queue); none: no job workers configured Default: ReadyJobWorkers.NONE.
            reason (str | Unset): why the process is not ready yet (empty when ready) Default: ''.
            workers_wanted (int | Unset): job worker processes configured Default: 0.
    """

    database: bool
    queued: int
    status: str
    workers: int
    job_reason: str | Unset = ""
    job_workers: ReadyJobWorkers | Unset = ReadyJobWorkers.NONE
    reason: str | Unset = ""
    workers_wanted: int | Unset = 0
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        database = self.database

        queued = self.queued

        status = self.status

        workers = self.workers

        job_reason = self.job_reason

        job_workers: str | Unset = UNSET
        if not isinstance(self.job_workers, Unset):
            job_workers = self.job_workers.value

        reason = self.reason

        workers_wanted = self.workers_wanted

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "database": database,
                "queued": queued,
                "status": status,
                "workers": workers,
            }
        )
        if job_reason is not UNSET:
            field_dict["job_reason"] = job_reason
        if job_workers is not UNSET:
            field_dict["job_workers"] = job_workers
        if reason is not UNSET:
            field_dict["reason"] = reason
        if workers_wanted is not UNSET:
            field_dict["workers_wanted"] = workers_wanted

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        database = d.pop("database")

        queued = d.pop("queued")

        status = d.pop("status")

        workers = d.pop("workers")

        job_reason = d.pop("job_reason", UNSET)

        _job_workers = d.pop("job_workers", UNSET)
        job_workers: ReadyJobWorkers | Unset
        if isinstance(_job_workers, Unset):
            job_workers = UNSET
        else:
            job_workers = ReadyJobWorkers(_job_workers)

        reason = d.pop("reason", UNSET)

        workers_wanted = d.pop("workers_wanted", UNSET)

        ready = cls(
            database=database,
            queued=queued,
            status=status,
            workers=workers,
            job_reason=job_reason,
            job_workers=job_workers,
            reason=reason,
            workers_wanted=workers_wanted,
        )

        ready.additional_properties = d
        return ready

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
