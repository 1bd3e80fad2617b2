"""GET /plans/{id}/view: one self-contained HTML page (no external assets).

Inline SVG plots (time and phase plane), the comparison table, and every
method's segments (t, duration, q, q̇, q̈ at the segment start).
"""

from __future__ import annotations

import html
from typing import Any

from dynamics.model import Arm
from service import plots

_CSS = """body{font-family:system-ui,sans-serif;margin:1.5em;color:#222}
table{border-collapse:collapse;margin:.5em 0 1.5em;font-size:13px}
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}th{background:#eee}
h1{font-size:1.3em}h2{font-size:1.1em;margin-top:1.5em}.plot svg{max-width:100%;height:auto}
.ok{color:#070}.bad{color:#a00}details{margin:.5em 0}"""


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "; ".join(f"{k}: {_fmt(x)}" for k, x in v.items())
    return html.escape(str(v))


def _svg(stored: dict[str, Any], kind: str, arm: Arm | None) -> str:
    text = plots.render(stored, kind, "svg", arm).decode()
    return text[text.find("<svg"):]


def _summary(stored: dict[str, Any]) -> str:
    rows = ["<tr><th>method</th><th>status</th><th>duration (s)</th><th>segments</th>"
            "<th>compute (s)</th><th>verified</th><th>reason</th></tr>"]
    for m, p in stored["plans"].items():
        ver = p.get("verification") or {}
        cls = "ok" if p["status"] == "ok" else "bad"
        dur = "—" if p["duration"] is None else f"{p['duration']:.4f}"  # null: no plan
        rows.append(f"<tr><td>{m}</td><td class='{cls}'>{p['status']}</td>"
                    f"<td>{dur}</td><td>{len(p['segments'])}</td>"
                    f"<td>{p['compute_time']:.4f}</td><td>{_fmt(ver.get('ok', '-'))}</td>"
                    f"<td style='text-align:left'>{html.escape(p.get('reason', ''))}</td></tr>")
    return "<table id='summary'>" + "".join(rows) + "</table>"


def _comparison(comp: dict[str, Any]) -> str:
    if not comp:
        return "<p>(no comparison)</p>"
    rows = []
    for key, val in comp.items():
        if isinstance(val, list) and val and all(isinstance(v, dict) for v in val):
            cols = list(dict.fromkeys(c for v in val for c in v))
            rows.append("<tr>" + "".join(f"<th>{html.escape(c)}</th>" for c in cols) + "</tr>")
            rows += ["<tr>" + "".join(f"<td>{_fmt(v.get(c, ''))}</td>" for c in cols) + "</tr>"
                     for v in val]
            continue
        if isinstance(val, dict) and all(isinstance(v, dict) for v in val.values()) and val:
            cols = sorted({c for v in val.values() for c in v})
            rows.append(f"<tr><th>{html.escape(key)}</th>" +
                        "".join(f"<th>{html.escape(c)}</th>" for c in cols) + "</tr>")
            for name, v in val.items():
                rows.append(f"<tr><td>{html.escape(str(name))}</td>" +
                            "".join(f"<td>{_fmt(v.get(c, ''))}</td>" for c in cols) + "</tr>")
        else:
            rows.append(f"<tr><th>{html.escape(key)}</th><td style='text-align:left'>"
                        f"{_fmt(val)}</td></tr>")
    return "<table id='comparison'>" + "".join(rows) + "</table>"


def _segments(method: str, p: dict[str, Any]) -> str:
    rows = ["<tr><th>k</th><th>t</th><th>duration</th><th>q</th><th>q̇</th><th>q̈</th></tr>"]
    for k, s in enumerate(p["segments"]):
        rows.append(f"<tr><td>{k}</td><td>{s['t']:.4f}</td><td>{s['duration']:.4f}</td>"
                    f"<td>{_fmt(s['q'])}</td><td>{_fmt(s['qd'])}</td><td>{_fmt(s['qdd'])}</td>"
                    "</tr>")
    return (f"<details class='segments' data-method='{method}'><summary>{method}: "
            f"{len(p['segments'])} segments</summary><table>{''.join(rows)}</table></details>")


def page(stored: dict[str, Any], arm: Arm | None = None) -> str:
    """The HTML page for a stored plan response (``arm``: its robot, for τ)."""
    has_plan = any(p["status"] == "ok" and p["segments"] for p in stored["plans"].values())
    plots_html = ("<div class='plot' id='plot-time'>" + _svg(stored, "time", arm) + "</div>"
                  "<h2>Phase planes</h2><div class='plot' id='plot-phase'>" +
                  _svg(stored, "phase", arm) + "</div>") if has_plan else "<p>No plan to plot.</p>"
    segs = "".join(_segments(m, p) for m, p in stored["plans"].items() if p["segments"])
    title = f"phaseplan — {html.escape(stored['robot'])} plan {html.escape(stored['id'])}"
    return (f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{title}</title>"
            f"<style>{_CSS}</style></head><body><h1>{title}</h1>"
            f"<p>Joints: {html.escape(', '.join(stored['joint_names']))}</p>"
            f"<h2>Methods</h2>{_summary(stored)}<h2>Comparison</h2>"
            f"{_comparison(stored.get('comparison') or {})}<h2>Joint motion</h2>{plots_html}"
            f"<h2>Segments</h2>{segs}</body></html>")
