"""Plots: every axis has its unit, one legend names what is drawn, the phase
plane marks every method's switching points (its segment starts, read here from
the answer's JSON), and ``?method=`` draws that method only, on every kind."""

from __future__ import annotations

import copy
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    from fastapi.testclient import TestClient

from dynamics import robots
from service import plots
from service.app import create_app
from service.settings import Settings
from tests import service_cases as cases


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    db = tmp_path_factory.mktemp("plots") / "db.sqlite3"
    with TestClient(create_app(Settings(db_path=db, start_workers=False))) as c:
        yield c


@pytest.fixture(scope="module")
def stored(api: TestClient) -> dict[str, Any]:
    """A plan answer with a second, different method ("topp": the switching plan's
    segments at half speed, as a stand-in another method could have produced)."""
    doc = api.post("/plans", json=cases.switching(dynamics=True)).json()
    other = copy.deepcopy(doc["plans"]["switching"])
    for s in other["segments"]:
        s["t"], s["duration"] = 2 * s["t"], 2 * s["duration"]
        s["qd"] = [v / 2 for v in s["qd"]]
        s["qdd"] = [a / 4 for a in s["qdd"]]
    doc["plans"]["topp"] = other
    return doc


def _labels(fig: Any) -> list[str]:
    return [t.get_text() for leg in fig.legends for t in leg.get_texts()]


def test_time_plot_axes_have_units_and_one_legend(stored: dict[str, Any]) -> None:
    fig = plots.time_figure(stored, robots.get("puma560"))
    axes = fig.axes
    ylabels = {ax.get_ylabel() for ax in axes}
    assert {"q (rad)", "q̇ (rad/s)", "q̈ (rad/s²)", "τ (N·m)"} <= ylabels
    assert all(ax.get_xlabel() == "t (s)" for ax in axes[-6:])
    assert _labels(fig) == ["switching", "topp", "limits", "waypoint times"]


def test_prismatic_joint_units() -> None:
    stan = robots.get("stanford")
    stored = {"robot": "stanford", "joint_names": stan.joint_names}
    assert plots.units(stored, stan) == ["rad", "rad", "m", "rad", "rad", "rad"]
    assert plots.units({"robot": "gone", "joint_names": ["a", "b"]}, None) == ["rad|m"] * 2


def test_phase_plot_marks_every_methods_switching_points(stored: dict[str, Any]) -> None:
    fig = plots.phase_figure(stored, robots.get("puma560"))
    assert fig.axes[2].get_xlabel() == "q (rad)"
    assert fig.axes[2].get_ylabel() == "q̇·|q̇| (rad²/s²)"
    assert _labels(fig)[:2] == ["switching", "topp"] and "switching points" in _labels(fig)
    for m in ("switching", "topp"):
        segs = stored["plans"][m]["segments"]
        for j in (0, 3):
            marks = [ln for ln in fig.axes[j].lines if ln.get_gid() == f"switching-{m}-{j}"]
            assert len(marks) == 1, (m, j)
            x, y = marks[0].get_data()
            v = np.array([s["qd"][j] for s in segs])
            np.testing.assert_allclose(x, [s["q"][j] for s in segs])
            np.testing.assert_allclose(y, v * np.abs(v))


@pytest.mark.parametrize("kind", ["time", "phase"])
def test_method_draws_that_method_only(stored: dict[str, Any], kind: str) -> None:
    make = plots.time_figure if kind == "time" else plots.phase_figure
    fig = make(stored, robots.get("puma560"), method="topp")
    assert _labels(fig)[0] == "topp" and "switching" not in _labels(fig)
    assert not [ln for ax in fig.axes for ln in ax.lines
                if str(ln.get_gid()).startswith("switching-switching")]


@pytest.mark.parametrize("kind", ["time", "phase"])
def test_method_query_over_http(api: TestClient, kind: str) -> None:
    pid = api.post("/plans", json=cases.switching()).json()["id"]
    ok = api.get(f"/plans/{pid}/plot.svg", params={"kind": kind, "method": "switching"})
    assert ok.status_code == 200 and ok.headers["content-type"] == "image/svg+xml"
    bad = api.get(f"/plans/{pid}/plot.png", params={"kind": kind, "method": "optimal"})
    assert bad.status_code == 422 and bad.json()["values"]["available"] == ["switching"]
    wrong = api.get(f"/plans/{pid}/plot.png", params={"kind": kind, "method": "nope"})
    assert wrong.status_code == 422 and wrong.json()["errors"][0]["parameter"] == "method"


def test_png_renders(stored: dict[str, Any], tmp_path: Path) -> None:
    for kind in ("time", "phase"):
        assert plots.render(stored, kind, "png", robots.get("puma560"))[:4] == b"\x89PNG"
