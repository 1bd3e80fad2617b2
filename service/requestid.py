"""Request ids: every HTTP request gets one, answered in ``X-Request-ID``.

A client may send its own ``X-Request-ID`` (1–64 characters ``A-Z a-z 0-9 _ . -``,
else a new one is made); the id is kept in the ASGI scope's state, so the error
handlers (``service.errors``) can log every 5xx answer with it and put it in the
problem body as ``request_id``: the line in the log that explains a 500 is found by
the id the client saw.
"""

from __future__ import annotations

import re
import uuid

from starlette.types import ASGIApp, Message, Receive, Scope, Send

HEADER = "X-Request-ID"
_VALID = re.compile(r"^[A-Za-z0-9_.\-]{1,64}$")


def new_id() -> str:
    """A fresh request id (32 hex digits)."""
    return uuid.uuid4().hex


def of_scope(scope: Scope) -> str:
    """The request id of an ASGI scope (made and stored there on first use)."""
    st = scope.setdefault("state", {})
    rid = st.get("request_id")
    if rid is None:
        sent = dict(scope.get("headers") or []).get(HEADER.lower().encode(), b"")
        text = sent.decode("latin-1")
        rid = text if _VALID.match(text) else new_id()
        st["request_id"] = rid
    return str(rid)


class RequestIdMiddleware:
    """Assigns the request id before anything else runs and answers it as a header."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        rid = of_scope(scope).encode()

        async def send_with_id(msg: Message) -> None:
            if msg["type"] == "http.response.start":
                msg["headers"] = [*msg.get("headers", []), (HEADER.lower().encode(), rid)]
            await send(msg)

        await self.app(scope, receive, send_with_id)
