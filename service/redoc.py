"""GET /redoc: a vendor-free API reference rendered on the server.

No installed package ships ReDoc's JavaScript, so instead of a CDN this page
renders the OpenAPI document itself: every operation with its summary,
parameters, request body schema name and responses. Swagger UI (/docs) is the
interactive one.
"""

from __future__ import annotations

import html
from typing import Any


def _ref(schema: dict[str, Any]) -> str:
    if "$ref" in schema:
        return schema["$ref"].rsplit("/", 1)[-1]
    if "anyOf" in schema:
        return " | ".join(_ref(s) for s in schema["anyOf"])
    if schema.get("type") == "array":
        return f"array of {_ref(schema.get('items', {}))}"
    return str(schema.get("type", "object"))


def _operation(path: str, method: str, op: dict[str, Any]) -> str:
    params = "".join(f"<li><code>{html.escape(p['name'])}</code> ({p['in']}): "
                     f"{html.escape(_ref(p.get('schema', {})))}</li>"
                     for p in op.get("parameters", []))
    body = op.get("requestBody", {}).get("content", {}).get("application/json", {})
    body_html = f"<p>Body: <code>{_ref(body['schema'])}</code></p>" if body else ""
    resp = "".join(f"<li><b>{code}</b> {html.escape(r.get('description', ''))}</li>"
                   for code, r in op.get("responses", {}).items())
    return (f"<section class='op'><h3><span class='verb'>{method.upper()}</span> "
            f"<code>{html.escape(path)}</code></h3><p>{html.escape(op.get('summary', ''))}</p>"
            f"<p>{html.escape(op.get('description', ''))}</p>"
            f"{'<ul>' + params + '</ul>' if params else ''}{body_html}<ul>{resp}</ul></section>")


def page(spec: dict[str, Any]) -> str:
    ops = "".join(_operation(path, m, op) for path, item in spec.get("paths", {}).items()
                  for m, op in item.items())
    info = spec.get("info", {})
    title = html.escape(f"{info.get('title', 'API')} {info.get('version', '')} reference")
    return (f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{title}</title>"
            "<style>body{font-family:system-ui,sans-serif;margin:2em;max-width:60em}"
            ".verb{background:#333;color:#fff;padding:0 .4em;border-radius:3px}"
            ".op{border-bottom:1px solid #ddd;padding-bottom:.5em}</style></head><body>"
            f"<h1>{title}</h1><p>{html.escape(info.get('description', ''))}</p>"
            "<p>Interactive: <a href='/docs'>/docs</a>. Spec: "
            f"<a href='/openapi.json'>/openapi.json</a>.</p>{ops}</body></html>")
