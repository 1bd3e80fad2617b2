"""Pages in a real browser (headless Chromium through Playwright): the plan
view renders its plots and tables, /docs (offline Swagger UI) lists the
operations. Needs /usr/bin/chromium (Debian package ``chromium``)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests import service_cases as cases
from tests.service_fixtures import Server, server

__all__ = ["server"]
pytestmark = pytest.mark.integration
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]


@pytest.fixture(scope="module")
def page(server: Server) -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    assert Path(CHROMIUM).exists(), "install the Debian package 'chromium'"
    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=ARGS, headless=True)
        ctx = browser.new_context(viewport={"width": 1400, "height": 1000})
        pg = ctx.new_page()
        outside: list[str] = []
        pg.on("request", lambda r: outside.append(r.url)
              if not r.url.startswith((server.url, "data:", "about:")) else None)
        pg.outside = outside  # type: ignore[attr-defined]
        yield pg
        browser.close()


def test_plan_view_renders(server: Server, page: Any, tmp_path: Path) -> None:
    req = {**cases.switching(dynamics=True), "methods": ["switching", "optimal"]}
    r = httpx.post(server.url + "/plans", params={"wait": 30}, json=req, timeout=60)
    assert r.status_code == 201, r.text
    page.goto(f"{server.url}/plans/{r.json()['id']}/view")
    for plot in ("#plot-time svg", "#plot-phase svg"):
        box = page.locator(plot).bounding_box()
        assert box is not None and box["width"] > 300 and box["height"] > 200, plot
    assert page.locator("#plot-time svg path").count() > 50  # curves were drawn
    rows = page.locator("#summary tr")
    assert rows.count() == 3  # header + switching + optimal
    assert "ok" in rows.nth(1).inner_text()
    assert page.locator("#comparison tr").count() >= 1
    assert page.locator("details.segments").count() == 2
    page.screenshot(path=str(tmp_path / "view.png"), full_page=True)
    assert page.outside == []  # type: ignore[attr-defined]


def test_docs_render_offline(server: Server, page: Any, tmp_path: Path) -> None:
    page.goto(f"{server.url}/docs")
    page.wait_for_selector(".opblock", timeout=20_000)
    text = page.locator("#swagger-ui").inner_text()
    for path in ("/plans", "/robots", "/kinematics/forward", "/jobs/{job_id}", "/metrics"):
        assert path in text, path
    assert page.locator(".opblock").count() >= 17
    page.locator(".opblock-summary-path", has_text="/plans").first.click()
    page.wait_for_selector(".opblock.is-open .model-example", timeout=10_000)
    opened = page.locator(".opblock.is-open").inner_text()
    assert "waypoints" in opened and "Resolver error" not in opened
    assert "Could not render" not in page.content()
    page.screenshot(path=str(tmp_path / "docs.png"))
    page.goto(f"{server.url}/redoc")
    assert page.locator("section.op").count() >= 17
    assert page.outside == []  # type: ignore[attr-defined]


def test_try_it_out_sends_an_example_that_works(server: Server, page: Any) -> None:
    """Swagger UI's "Try it out" on POST /plans offers the spec's examples and sends
    the chosen one as it stands: 201 with a plan (it used to send a 422 body)."""
    page.goto(f"{server.url}/docs")
    op = page.locator("#operations-plans-create_plan")
    op.wait_for(timeout=20_000)
    op.locator(".opblock-summary").click()
    op.locator(".try-out__btn").click()
    choose = op.locator(".opblock-section-request-body .examples-select select").first
    choose.wait_for(timeout=10_000)
    names = choose.locator("option").all_inner_texts()
    assert any("hand coordinates" in n for n in names), names
    choose.select_option(index=next(i for i, n in enumerate(names) if "free components" in n))
    body = op.locator("textarea.body-param__text").input_value()
    assert '"robot": "puma560"' in body and "null" in body, body
    op.locator("button.execute").click()
    status = op.locator(".live-responses-table tr.response .response-col_status").first
    status.wait_for(timeout=30_000)
    assert status.inner_text().strip().startswith("201"), status.inner_text()
    assert page.outside == []  # type: ignore[attr-defined]
