"""Prometheus text exposition, written by hand (no prometheus-client needed).

Request counts and latency histograms by method, route template and status;
solve counts by planning method and plan status. Latency buckets reach 600 s
so IPOPT solves waited on with ``?wait=`` still land in a finite bucket.
"""

from __future__ import annotations

import threading
from collections import defaultdict

BUCKETS = (0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0,
           30.0, 60.0, 120.0, 300.0, 600.0)
CONTENT_TYPE = "text/plain; version=0.0.4; charset=utf-8"


def _labels(**kv: str) -> str:
    inner = ",".join(f'{k}="{v.replace(chr(92), chr(92) * 2).replace(chr(34), chr(92) + chr(34))}"'
                     for k, v in kv.items())
    return "{" + inner + "}"


class Metrics:
    """Thread-safe counters; :meth:`render` gives the exposition text."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.requests: dict[tuple[str, str, str], int] = defaultdict(int)
        self.latency: dict[tuple[str, str], list[int]] = {}
        self.latency_sum: dict[tuple[str, str], float] = defaultdict(float)
        self.solves: dict[tuple[str, str], int] = defaultdict(int)
        self.solve_seconds: dict[str, float] = defaultdict(float)

    def observe_request(self, method: str, route: str, status: int, seconds: float) -> None:
        with self._lock:
            self.requests[(method, route, str(status))] += 1
            counts = self.latency.setdefault((method, route), [0] * (len(BUCKETS) + 1))
            for i, b in enumerate(BUCKETS):
                if seconds <= b:
                    counts[i] += 1
            counts[-1] += 1
            self.latency_sum[(method, route)] += seconds

    def observe_solve(self, method: str, status: str, seconds: float) -> None:
        with self._lock:
            self.solves[(method, status)] += 1
            self.solve_seconds[method] += seconds

    def render(self, gauges: dict[str, float] | None = None) -> str:
        out: list[str] = []
        with self._lock:
            out += ["# HELP phaseplan_http_requests_total HTTP requests answered.",
                    "# TYPE phaseplan_http_requests_total counter"]
            for (m, r, s), n in sorted(self.requests.items()):
                out.append(f"phaseplan_http_requests_total{_labels(method=m, route=r, status=s)}"
                           f" {n}")
            out += ["# HELP phaseplan_http_request_duration_seconds Request latency.",
                    "# TYPE phaseplan_http_request_duration_seconds histogram"]
            name = "phaseplan_http_request_duration_seconds"
            for (m, r), counts in sorted(self.latency.items()):
                for b, c in zip((*map(str, BUCKETS), "+Inf"), counts, strict=True):
                    out.append(f"{name}_bucket{_labels(method=m, route=r, le=b)} {c}")
                out.append(f"{name}_sum{_labels(method=m, route=r)} "
                           f"{self.latency_sum[(m, r)]:.6f}")
                out.append(f"{name}_count{_labels(method=m, route=r)} {counts[-1]}")
            out += ["# HELP phaseplan_solves_total Plans computed, by method and status.",
                    "# TYPE phaseplan_solves_total counter"]
            for (m, s), n in sorted(self.solves.items()):
                out.append(f"phaseplan_solves_total{_labels(method=m, status=s)} {n}")
            out += ["# HELP phaseplan_solve_seconds_total Planner compute time.",
                    "# TYPE phaseplan_solve_seconds_total counter"]
            for m, v in sorted(self.solve_seconds.items()):
                out.append(f"phaseplan_solve_seconds_total{_labels(method=m)} {v:.6f}")
        for g, v in sorted((gauges or {}).items()):
            out += [f"# TYPE {g} gauge", f"{g} {v}"]
        return "\n".join(out) + "\n"
