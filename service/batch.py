"""``phaseplan batch``: one result line per input line, in input order.

Each line is planned independently by :func:`service.worker.batch_item` (an
importable function, so dask workers can run it). A bad line (blank, not JSON,
not a valid request, or a request the library refuses) gives an
``{"line", "status": "error", "error": problem}`` line; it never stops the
batch, and the summary lists every such line by number (``error_lines``).
Executors: a local process pool (default) or a dask cluster (``--address``,
which must answer within CONNECT_TIMEOUT s, or a LocalCluster started here).
A tqdm bar is shown only when stderr is a terminal.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, TimeoutError
from pathlib import Path
from typing import Any

from service.errors import problem_body
from service.store import StoredRobot
from service.worker import batch_item

Robots = dict[str, StoredRobot]
#: s to wait for a dask scheduler at --address before giving up
CONNECT_TIMEOUT = 5.0


class SchedulerUnreachable(Exception):
    """No dask scheduler answered at the address within CONNECT_TIMEOUT s."""


def _blank_line(line_no: int) -> dict[str, Any]:
    return {"line": line_no, "status": "error", "error": problem_body(
        "validation_error", "the line is blank (one plan request, a JSON object, per line)",
        [{"pointer": "", "detail": "blank line"}])}


def _timeout_line(line_no: int, timeout: float) -> dict[str, Any]:
    return {"line": line_no, "status": "error",
            "error": problem_body("solver_timeout", f"no answer within {timeout} s")}


def _warm() -> None:
    """Load the planner's compiled kernels in each pool process before its first item."""
    from service import startup

    startup.warm_up()  # one process compiles a fresh cache, the others load it


def _process(items: list[tuple[int, str]], workers: int, timeout: float,
             robots: Robots) -> Iterator[dict[str, Any]]:
    with ProcessPoolExecutor(max_workers=max(1, workers), initializer=_warm) as pool:
        futures = [pool.submit(batch_item, n, text, robots) for n, text in items]
        for (n, _), fut in zip(items, futures, strict=True):
            try:
                yield fut.result(timeout=timeout)
            except TimeoutError:
                fut.cancel()
                yield _timeout_line(n, timeout)
            except Exception as exc:
                yield {"line": n, "status": "error",
                       "error": problem_body("internal_error", f"{type(exc).__name__}: {exc}")}


def _dask(items: list[tuple[int, str]], workers: int, address: str | None,
          timeout: float, robots: Robots) -> Iterator[dict[str, Any]]:
    from dask.distributed import Client, LocalCluster

    cluster = None
    if address is None:
        cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        try:
            client = Client(address, timeout=CONNECT_TIMEOUT)
        except (OSError, TimeoutError, ValueError) as exc:
            raise SchedulerUnreachable(f"no dask scheduler answers at {address!r} within "
                                       f"{CONNECT_TIMEOUT:g} s ({type(exc).__name__})") from None
    try:
        futures = [client.submit(batch_item, n, text, robots, pure=False)
                   for n, text in items]
        for (n, _), fut in zip(items, futures, strict=True):
            try:
                yield fut.result(timeout=timeout)
            except Exception as exc:
                if "Timeout" in type(exc).__name__:
                    yield _timeout_line(n, timeout)
                else:
                    yield {"line": n, "status": "error", "error": problem_body(
                        "internal_error", f"{type(exc).__name__}: {exc}")}
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _in_order(lines: list[str], planned: Iterator[dict[str, Any]]) -> Iterator[dict[str, Any]]:
    """Every line's result in input order: blank lines' errors between the planned."""
    for i, text in enumerate(lines):
        yield next(planned) if text.strip() else _blank_line(i + 1)


def run(lines: list[str], output: str | Path, *, workers: int = 2, executor: str = "process",
        address: str | None = None, timeout: float = 300.0,
        robots: Robots | None = None) -> dict[str, Any]:
    """Plan every line (a blank one is an error line); write OUT.jsonl; return
    ``{"total", "ok", "error", "error_lines": [line numbers], "bad_input": bool}``
    (``bad_input``: every error is the input's, a 4xx problem). ``robots``: user
    robots by name (stored rows, e.g. from ``--robot-file``). Raises
    SchedulerUnreachable when no dask scheduler answers at ``address``."""
    items = [(i + 1, text) for i, text in enumerate(lines) if text.strip()]
    rows = dict(robots or {})
    planned = (_dask(items, workers, address, timeout, rows) if executor == "dask"
               else _process(items, workers, timeout, rows))
    results = _in_order(lines, iter(planned))
    bar = None
    if sys.stderr.isatty():
        from tqdm import tqdm

        bar = tqdm(total=len(lines), unit="plan", file=sys.stderr)
    counts: dict[str, Any] = {"total": len(lines), "ok": 0, "error": 0, "error_lines": [],
                              "bad_input": True}
    with Path(output).open("w") as out:
        for res in results:
            if res["status"] == "ok":
                counts["ok"] += 1
            else:
                counts["error"] += 1
                counts["error_lines"].append(res["line"])
                counts["bad_input"] &= 400 <= int(res["error"].get("status", 500)) < 500
            out.write(json.dumps(res) + "\n")
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    counts["bad_input"] = bool(counts["error"]) and counts["bad_input"]
    return counts
