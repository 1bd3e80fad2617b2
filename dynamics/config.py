"""The library's configuration, read once from the environment at import.

The library (dynamics, planners, servo) takes explicit arguments everywhere
except for the three settings that must be known before any code compiles;
they are read here, once, into :data:`CONFIG` (the service's Settings
document the same variables):

- ``PHASEPLAN_CACHE``: where compiled code is kept (default
  ``$XDG_CACHE_HOME/phaseplan``, else ``~/.cache/phaseplan``; a temporary folder
  if that cannot be created);
- ``PHASEPLAN_NO_JIT``: ``1`` runs the planner's numba kernels interpreted (the
  reference; ~25x slower);
- ``CC``: the C compiler for the compiled recurrence (default ``cc``, then
  ``gcc``).
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Config:
    cache_dir: Path
    jit: bool
    compiler: str | None

    @staticmethod
    def from_environment(env: dict[str, str] | None = None) -> Config:
        env = dict(os.environ) if env is None else env
        if env.get("PHASEPLAN_CACHE"):
            base = Path(env["PHASEPLAN_CACHE"])
        else:
            xdg = env.get("XDG_CACHE_HOME")
            base = (Path(xdg) if xdg else Path.home() / ".cache") / "phaseplan"
        return Config(base, env.get("PHASEPLAN_NO_JIT", "") in ("", "0"), env.get("CC") or None)

    def cache(self) -> Path:
        """The cache folder, created if needed (a temporary one if it cannot be)."""
        try:
            self.cache_dir.mkdir(parents=True, exist_ok=True)
            return self.cache_dir
        except OSError:
            fallback = Path(tempfile.gettempdir()) / "phaseplan-cache"
            fallback.mkdir(parents=True, exist_ok=True)
            return fallback


CONFIG = Config.from_environment()
