"""Offline API docs: /docs (Swagger UI from the installed ``swagger-ui-bundle``)
and /redoc (a server-rendered reference, see ``service.redoc``).

``swagger-ui-bundle`` ships Swagger UI 4.15, which cannot read OpenAPI 3.1
(what FastAPI writes), so /docs reads ``/openapi-3.0.json``: the same spec
rewritten mechanically to 3.0 (``anyOf [X, null]`` -> ``X`` + ``nullable``,
``examples`` -> ``example``, ``const`` -> one-value ``enum``).
"""

from __future__ import annotations

import copy
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.docs import get_swagger_ui_html
from fastapi.responses import HTMLResponse, JSONResponse
from fastapi.staticfiles import StaticFiles


def _to_30(node: Any) -> Any:
    if isinstance(node, list):
        return [_to_30(x) for x in node]
    if not isinstance(node, dict):
        return node
    out = {k: _to_30(v) for k, v in node.items()}
    any_of = out.get("anyOf")
    if isinstance(any_of, list) and {"type": "null"} in any_of:
        rest = [s for s in any_of if s != {"type": "null"}]
        out.pop("anyOf")
        if len(rest) == 1:
            inner = rest[0]
            if "$ref" in inner:
                out["allOf"] = [inner]
            else:
                out.update(inner)
        else:
            out["anyOf"] = rest
        out["nullable"] = True
    if out.get("type") == "null":
        out.pop("type")
        out["nullable"] = True
    if "const" in out:
        out["enum"] = [out.pop("const")]
    if isinstance(out.get("examples"), list) and "type" in out:
        examples = out.pop("examples")
        if examples:
            out["example"] = examples[0]
    return out


def openapi_30(spec: dict[str, Any]) -> dict[str, Any]:
    """``spec`` (OpenAPI 3.1) rewritten for OpenAPI 3.0 readers."""
    out = _to_30(copy.deepcopy(spec))
    out["openapi"] = "3.0.3"
    return dict(out)


def install(app: FastAPI) -> None:
    from swagger_ui_bundle import swagger_ui_path

    app.mount("/static/swagger", StaticFiles(directory=str(swagger_ui_path)), name="swagger")

    @app.get("/openapi-3.0.json", include_in_schema=False)
    def spec_30() -> JSONResponse:
        return JSONResponse(openapi_30(app.openapi()))

    @app.get("/docs", include_in_schema=False)
    def docs() -> HTMLResponse:
        return get_swagger_ui_html(openapi_url="/openapi-3.0.json", title="phaseplan API",
                                   swagger_js_url="/static/swagger/swagger-ui-bundle.js",
                                   swagger_css_url="/static/swagger/swagger-ui.css",
                                   swagger_favicon_url="/static/swagger/favicon-32x32.png")

    @app.get("/redoc", include_in_schema=False)
    def redoc() -> HTMLResponse:
        from service import redoc

        return HTMLResponse(redoc.page(app.openapi()))
