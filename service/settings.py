"""Service settings, read from the environment with the prefix ``PHASEPLAN_``.

Every field below is one variable: ``PHASEPLAN_HOST``, ``PHASEPLAN_PORT``,
``PHASEPLAN_DB_PATH``, ... (case-insensitive). A ``.env`` file is not read.
Times in seconds, sizes in bytes.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field, SecretStr, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict


class Settings(BaseSettings):
    """Configuration of one service instance."""

    model_config = SettingsConfigDict(env_prefix="PHASEPLAN_", extra="ignore")

    host: str = Field(default="127.0.0.1", description="Bind address (loopback by default).")
    port: int = Field(default=8000, ge=0, le=65535, description="TCP port.")
    db_path: Path = Field(default=Path("phaseplan.sqlite3"),
                          description="SQLite file holding plans, jobs and user robots.")
    api_key: SecretStr | None = Field(
        default=None,
        description="If set, every route but /health needs 'Authorization: Bearer KEY'.")
    job_workers: int = Field(default=1, ge=1, le=32,
                             description="Worker processes solving optimal/topp jobs.")
    job_nice: int = Field(
        default=10, ge=0, le=19,
        description="Niceness added to the job worker processes: when the cores are busy "
                    "the service's own requests (/health, switching plans) run before IPOPT "
                    "and toppra jobs, which only then take longer. 0: same priority.")
    job_queue_size: int = Field(default=16, ge=1, le=10_000,
                                description="Jobs waiting beyond this answer 503 + Retry-After.")
    solve_time_limit: float = Field(
        default=120.0, gt=0, le=3600,
        description="Hard wall-clock limit (s) of one job; its worker process is killed past it.")
    sync_solves: int = Field(default=1, ge=1, le=64,
                             description="Switching-only plans solved at once in the request "
                                         "(per process; more wait, then 503). 1: the solve is "
                                         "CPU-bound (compiled kernels and small Python "
                                         "steps), so more threads in one process only "
                                         "contend for the GIL; use more uvicorn processes "
                                         "(PHASEPLAN_WORKERS) for more cores.")
    sync_large_solves: int = Field(
        default=1, ge=1, le=64,
        description="Large switching-only plans (estimated above sync_large_cost s) solved "
                    "at once in the request, per process, in their own lane: they never "
                    "take the sync_solves slots, so short plans are not starved by them.")
    sync_large_cost: float = Field(
        default=0.05, gt=0, le=600,
        description="Estimated solve time (s; from the number of waypoints, joints, free "
                    "components and torque limits: service/lanes.py) above which a "
                    "switching plan is 'large' (default 0.05 s: a 6-joint arm's plans of more "
                    "than ~125 waypoints, ~21-32 and ~63 with torque limits).")
    sync_wait: float = Field(default=5.0, ge=0, le=60,
                             description="How long a switching plan waits for a slot of "
                                         "its lane (sync_solves or sync_large_solves) "
                                         "before 503.")
    max_wait: float = Field(default=30.0, ge=0, le=600,
                            description="Largest ?wait= a POST /plans may ask for.")
    max_body_bytes: int = Field(default=8_388_608, ge=1024,  # 10 000 waypoints of 12 joints
                                description="Largest request body; larger answers 413.")
    retry_after: int = Field(default=1, ge=1, description="Retry-After (s) on 202 and 503 answers.")
    prebuild: str = Field(
        default="",
        description="Torque-limited IPOPT solvers each job worker builds when it starts, "
                    "before it takes a job, as 'robot:waypoints' pairs separated by commas "
                    "(e.g. 'puma560:5'; built-in robots; for the default "
                    "allowed_planning_time). Such a build takes ~10 s on this machine, "
                    "beyond a job's default time limit if it happens in the job. Empty: "
                    "none (solvers are built by the first job that needs them).")
    workers: int | None = Field(
        default=None, ge=1, le=64,
        description="uvicorn worker processes of 'phaseplan serve' (and 'make serve') "
                    "when --workers is not given; unset: one per CPU core. Each process "
                    "has its own job workers.")
    cache: Path | None = Field(
        default=None,
        description="PHASEPLAN_CACHE: where compiled code is kept (the planner's numba "
                    "kernels, the compiled recurrence); read by the library when it is "
                    "imported (dynamics.config), so set it in the environment. Default: "
                    "$XDG_CACHE_HOME/phaseplan, else ~/.cache/phaseplan.")
    no_jit: bool = Field(
        default=False,
        description="PHASEPLAN_NO_JIT=1 runs the planner's kernels interpreted (the "
                    "reference, ~25x slower); read by the library when it is imported.")
    plan_max_age: float = Field(
        default=30 * 86400.0, ge=0,
        description="Stored plans (and finished jobs) older than this many seconds are "
                    "deleted by the retention sweep (default 30 days); 0: kept forever.")
    plan_max_count: int = Field(
        default=10_000, ge=0,
        description="At most this many stored plans are kept, the newest (each takes "
                    "~2-10 KB compressed); 0: no limit.")
    retention_interval: float = Field(
        default=60.0, gt=0, le=86400,
        description="Seconds between retention sweeps (each service process sweeps).")
    metrics_dir: Path | None = Field(
        default=None,
        description="Folder where every service process writes its Prometheus values "
                    "(prometheus-client multiprocess mode; /metrics sums them). Default: "
                    "PROMETHEUS_MULTIPROC_DIR if set, else '<db_path>.metrics'. 'phaseplan "
                    "serve' empties it at start.")
    start_workers: bool = Field(
        default=True,
        description="Start the job worker processes at startup (otherwise on the first job).")

    @field_validator("prebuild")
    @classmethod
    def _shapes(cls, value: str) -> str:
        cls._parse(value)
        return value

    @staticmethod
    def _parse(value: str) -> tuple[tuple[str, int], ...]:
        out = []
        for item in filter(None, (p.strip() for p in value.split(","))):
            name, sep, count = item.rpartition(":")
            if not sep or not name or not count.isdigit() or int(count) < 2:
                raise ValueError(f"{item!r} is not 'robot:waypoints' (waypoints >= 2)")
            out.append((name, int(count)))
        return tuple(out)

    def prebuild_shapes(self) -> tuple[tuple[str, int], ...]:
        """``prebuild`` as (robot name, number of waypoints) pairs."""
        return self._parse(self.prebuild)
