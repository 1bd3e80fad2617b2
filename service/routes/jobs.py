"""GET /jobs/{id}, DELETE /jobs/{id}."""

from __future__ import annotations

from fastapi import APIRouter, Request, Response

from service.errors import ServiceError
from service.routes.common import not_found, problems, state
from service.schemas import JobOut

router = APIRouter(tags=["jobs"])


@router.get("/jobs/{job_id}", response_model=JobOut, responses=problems("not_found"))
def get_job(job_id: str, request: Request, response: Response) -> JobOut:
    """A job's state; ``plan_id`` once it has succeeded, ``error`` (a problem) if failed."""
    job = state(request).store.get_job(job_id)
    if job is None:
        raise not_found("job", job_id)
    if job["status"] in ("queued", "running"):
        response.headers["Retry-After"] = str(state(request).settings.retry_after)
    elif job["plan_id"]:
        response.headers["Location"] = f"/plans/{job['plan_id']}"
    return JobOut(**job)


@router.delete("/jobs/{job_id}", response_model=JobOut,
               responses=problems("not_found", "job_finished"))
def cancel_job(job_id: str, request: Request) -> JobOut:
    """Cancel a queued or running job (its worker process is killed)."""
    job = state(request).jobs.cancel(job_id)
    if job is None:
        raise not_found("job", job_id)
    if job["status"] in ("succeeded", "failed"):
        raise ServiceError("job_finished", f"job {job_id} has already {job['status']}",
                           status=job["status"])
    return JobOut(**job)
