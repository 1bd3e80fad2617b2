"""The retention sweep: stored plans older than ``plan_max_age`` s, beyond the
newest ``plan_max_count``, and finished jobs older than ``plan_max_age`` are
deleted every ``retention_interval`` s (0 disables a limit) by a daemon thread of
each service process (two processes sweeping at once delete the same rows)."""

from __future__ import annotations

import logging
import threading

from service.settings import Settings
from service.store import Store

log = logging.getLogger("phaseplan.retention")


class Sweeper:
    """Runs :meth:`Store.sweep` at start and then every ``retention_interval`` s."""

    def __init__(self, store: Store, settings: Settings) -> None:
        self.store, self.settings = store, settings
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def sweep_once(self) -> dict[str, int]:
        s = self.settings
        done = self.store.sweep(s.plan_max_age or None, s.plan_max_count or None)
        if done["plans"] or done["jobs"]:
            log.info("retention: deleted %d plans and %d finished jobs",
                     done["plans"], done["jobs"])
        return done

    def _loop(self) -> None:
        while True:
            try:
                self.sweep_once()
            except Exception:  # a locked or broken database must not end the thread
                log.exception("retention sweep failed")
            if self._stop.wait(self.settings.retention_interval):
                return

    def start(self) -> None:
        if not (self.settings.plan_max_age or self.settings.plan_max_count):
            return
        self._thread = threading.Thread(target=self._loop, daemon=True,
                                        name="phaseplan-retention")
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(2)
