"""The Python client snippet of docs/service.md runs as written against a real
server (only the base URL is this test's server), and what it prints is the
plan it asked for."""

from __future__ import annotations

import contextlib
import io
import json
import re

import numpy as np
import pytest

from tests.service_fixtures import ROOT, Server, server  # noqa: F401  (fixture)


def _snippet() -> str:
    text = (ROOT / "docs" / "service.md").read_text()
    start = text.index("With the generated client")
    return re.search(r"```python\n(.*?)```", text[start:], re.S).group(1)  # type: ignore[union-attr]


@pytest.mark.integration
def test_the_docs_client_snippet_runs(server: Server, monkeypatch: pytest.MonkeyPatch) -> None:  # noqa: F811
    code = _snippet()
    assert 'base_url="http://127.0.0.1:8000"' in code
    monkeypatch.chdir(ROOT)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code.replace("http://127.0.0.1:8000", server.url), "service.md", "exec"),
             {"__name__": "docs_snippet"})
    duration, count, last = out.getvalue().split(" ", 2)
    goal = json.loads((ROOT / "examples" / "puma560-via.json").read_text())["waypoints"][-1]
    np.testing.assert_allclose(json.loads(last), goal["q"], atol=1e-9)
    assert int(count) == int(np.floor(float(duration) / 0.01 - 1e-9)) + 2
