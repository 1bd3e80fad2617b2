"""HTTP transport of the servo client: POST /plans and GET /plans/{id}.

Errors from the service (RFC 9457 problem+json) are raised as
:class:`~dynamics.errors.PhaseplanError` carrying the problem's fields.
"""

from __future__ import annotations

from types import TracebackType
from typing import Any

import httpx

from dynamics.errors import PhaseplanError


class Transport:
    """A short-lived connection to the service at ``url``."""

    def __init__(self, url: str, timeout: float = 60.0) -> None:
        self.url = url.rstrip("/")
        self._http = httpx.Client(base_url=self.url, timeout=timeout)

    def __enter__(self) -> Transport:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self._http.close()

    def _answer(self, response: httpx.Response) -> dict[str, Any]:
        if response.status_code >= 400:
            try:
                problem = response.json()
            except ValueError:
                problem = {"detail": response.text}
            raise PhaseplanError(f"service answered {response.status_code}: "
                                 f"{problem.get('detail') or problem.get('title')}",
                                 pointer=str(problem.get("pointer", "")), problem=problem,
                                 status=response.status_code)
        body = response.json()
        if not isinstance(body, dict):
            raise PhaseplanError("service answer is not a JSON object", value=str(body)[:200])
        return body

    def _send(self, method: str, path: str, **kwargs: Any) -> dict[str, Any]:
        try:
            response = self._http.request(method, path, **kwargs)
        except httpx.TransportError as exc:
            raise PhaseplanError(f"cannot reach the service at {self.url}: {exc}",
                                 pointer="/url", url=self.url) from exc
        return self._answer(response)

    def post_plan(self, request: dict[str, Any]) -> dict[str, Any]:
        return self._send("POST", "/plans", json=request)

    def get_plan(self, plan_id: str) -> dict[str, Any]:
        return self._send("GET", f"/plans/{plan_id}")
