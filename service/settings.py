"""Service settings, read from the environment with the prefix ``PHASEPLAN_``.

Every field below is one variable: ``PHASEPLAN_HOST``, ``PHASEPLAN_PORT``,
``PHASEPLAN_DB_PATH``, ... (case-insensitive). A ``.env`` file is not read.
Times in seconds, sizes in bytes.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field, SecretStr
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
    job_queue_size: int = Field(default=16, ge=1, le=10_000,
                                description="Jobs waiting beyond this answer 503 + Retry-After.")
    solve_time_limit: float = Field(
        default=120.0, gt=0, le=3600,
        description="Hard wall-clock limit (s) of one job; its worker process is killed past it.")
    sync_solves: int = Field(default=1, ge=1, le=64,
                             description="Switching-only plans solved at once in the request "
                                         "(per process; more wait, then 503). 1: the solve is "
                                         "CPU-bound Python + small numpy calls, so threads only "
                                         "contend for the GIL (4 at once cost 2-3x CPU per "
                                         "plan); use uvicorn --workers for more cores.")
    sync_wait: float = Field(default=5.0, ge=0, le=60,
                             description="How long a switching plan waits for one of the "
                                         "sync_solves slots before 503.")
    max_wait: float = Field(default=30.0, ge=0, le=600,
                            description="Largest ?wait= a POST /plans may ask for.")
    max_body_bytes: int = Field(default=1_048_576, ge=1024,
                                description="Largest request body; larger answers 413.")
    retry_after: int = Field(default=1, ge=1, description="Retry-After (s) on 202 and 503 answers.")
    start_workers: bool = Field(
        default=True,
        description="Start the job worker processes at startup (otherwise on the first job).")
