"""The CLI's robots: ``--robot-file FILE.urdf|FILE.json`` with the chain options,
or the robots stored in a service (``--url``).

A robot file is URDF (``--base-link``, ``--tool-link``, ``--lock JOINT=VALUE``,
``--max-acceleration JOINT=VALUE`` as for POST /robots) or JSON: a POST /robots
body (``{"name", "urdf" | "dh", ...}``; the options above then override its
own). Its name: ``--robot-name``, else the JSON's ``name``, else the URDF's
``<robot name=>``. Requests naming it plan with it (in this command it takes
the place of a built-in of the same name). The robot is validated exactly as
the service validates an upload (same schema, same library, same DOF cap).
"""

from __future__ import annotations

import argparse
import json
import os
import re
from pathlib import Path
from typing import Any

import httpx

from dynamics import robots
from dynamics.errors import InvalidRequest, PhaseplanError, UnknownRobot
from dynamics.model import Arm
from service import userarms
from service.store import StoredRobot

NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.\-]{0,63}")  # schemas.RobotName


def add_arguments(p: argparse.ArgumentParser, *, name_option: bool = True,
                  url_option: bool = True) -> None:
    """The robot options of ``plan``, ``batch`` and ``servo``."""
    p.add_argument("--robot-file", default=None, metavar="FILE",
                   help="a robot: FILE.urdf (with the options below) or FILE.json "
                        "(a POST /robots body)")
    if name_option:
        p.add_argument("--robot-name", default=None,
                       help="the file's robot name (default: JSON name or URDF robot name)")
    p.add_argument("--base-link", default=None, help="URDF: the link the arm stands on")
    p.add_argument("--tool-link", default=None, help="URDF: the hand frame")
    p.add_argument("--lock", action="append", default=[], metavar="JOINT=VALUE",
                   help="URDF: hold a moving joint at VALUE rad or m (repeatable)")
    p.add_argument("--max-acceleration", action="append", default=[], metavar="JOINT=VALUE",
                   help="URDF: a joint's acceleration limit, rad/s² or m/s² (repeatable)")
    if url_option:
        p.add_argument("--url", default=None,
                       help="use the robots stored in the service at URL")


def _pairs(items: list[str], option: str) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep or not name.strip():
            raise InvalidRequest(f"{option} must be JOINT=VALUE (a number), got {item!r}",
                                 pointer=option, value=item)
    return out


def _read(path: str) -> str:
    try:
        return Path(path).read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidRequest(f"cannot read --robot-file {path}: {exc}", pointer="--robot-file",
                             path=path) from None


def _urdf_name(text: str) -> str | None:
    from defusedxml import ElementTree

    try:
        return ElementTree.fromstring(text.encode(), forbid_dtd=True).get("name")
    except Exception:
        return None  # the library's parse reports what is wrong


def definition(args: argparse.Namespace, name: str | None = None) -> dict[str, Any]:
    """The POST /robots body that ``--robot-file`` and its options describe,
    validated by the service's schema (``name`` overrides every other name)."""
    text = _read(args.robot_file)
    if args.robot_file.endswith(".json"):
        try:
            body = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InvalidRequest(f"{args.robot_file}: {exc}", pointer="--robot-file") from None
        if not isinstance(body, dict):
            raise InvalidRequest(f"{args.robot_file}: a robot file holds a JSON object",
                                 pointer="--robot-file")
    else:
        body = {"name": _urdf_name(text), "urdf": text}
    options = {"base_link": args.base_link, "tool_link": args.tool_link,
               "locked_joints": _pairs(args.lock, "--lock") or None,
               "max_acceleration": _pairs(args.max_acceleration, "--max-acceleration") or None}
    body.update({k: v for k, v in options.items() if v is not None})
    body["name"] = name or getattr(args, "robot_name", None) or body.get("name")
    return _validated(body, args.robot_file)


def _validated(body: dict[str, Any], where: str) -> dict[str, Any]:
    from pydantic import ValidationError

    from service.errors import validation_errors
    from service.robot_schemas import RobotCreate

    try:
        return RobotCreate.model_validate(body).model_dump(mode="json", exclude_none=True)
    except ValidationError as exc:
        e = exc.errors()[0]
        item = validation_errors([{**e, "loc": ("body", *e["loc"])}])[0]
        raise InvalidRequest(f"{where}: {item['pointer'] or '/'}: {e['msg']}",
                             pointer=item["pointer"]) from None


def stored(body: dict[str, Any]) -> StoredRobot:
    """A definition as the row the service would store (built and hashed here)."""
    robot = userarms.build(body)
    return StoredRobot(name=body["name"], definition=body, content_hash=robot.arm.content_hash,
                       created=0.0, updated=0.0)


def _call(method: str, url: str, path: str, body: Any = None) -> httpx.Response:
    """One HTTP call (``PHASEPLAN_API_KEY``, if set, as the bearer key)."""
    key = os.environ.get("PHASEPLAN_API_KEY")
    headers = {"Authorization": f"Bearer {key}"} if key else {}
    try:
        return httpx.request(method, url.rstrip("/") + path, headers=headers, json=body,
                             timeout=60.0)
    except httpx.HTTPError as exc:
        raise PhaseplanError(f"cannot reach the service at {url}: {exc}", pointer="--url",
                             url=url) from None


def _get(url: str, path: str) -> httpx.Response:
    return _call("GET", url, path)


def upload(url: str, row: StoredRobot) -> None:
    """Make sure the service at ``url`` has the robot of ``row``: POST it if absent;
    present with the same content hash is fine; present and different is refused
    (``robot_exists``: the service's robot of that name is another arm)."""
    name = row["name"]
    info = _get(url, f"/robots/{name}")
    if info.status_code == 200:
        theirs = info.json()["content_hash"]
        if theirs != row["content_hash"]:
            raise RobotMismatch(f"the service at {url} has another robot called {name!r} "
                                f"(content hash {theirs}, the file's {row['content_hash']}): "
                                "choose another --robot name", robot=name, service=theirs,
                                here=row["content_hash"])
        return
    answer = _call("POST", url, "/robots", row["definition"])
    if answer.status_code != 201:
        raise PhaseplanError(f"POST {url}/robots: {answer.status_code} {answer.text[:300]}",
                             robot=name)


class RobotMismatch(PhaseplanError):
    code = "robot_exists"
    status = 409


def rows_for_lines(lines: list[str], rows: dict[str, StoredRobot],
                   url: str | None) -> dict[str, StoredRobot]:
    """``rows`` plus the service's rows of every non-built-in robot the JSONL lines
    name (with ``url``); a line that does not parse, or names a robot the service
    does not have, is left to fail on its own line."""
    if url is None:
        return rows
    for text in lines:
        try:
            name = json.loads(text).get("robot")
        except (json.JSONDecodeError, AttributeError):
            continue
        if (isinstance(name, str) and NAME.fullmatch(name) and name not in rows
                and name not in robots.builtin_names()):
            try:
                rows[name] = from_service(url, name)
            except UnknownRobot:
                continue
    return rows


def from_service(url: str, name: str) -> StoredRobot:
    """A user robot stored in the service at ``url``, built here; its content hash
    must equal the service's (else the two builds differ: versions?)."""
    info = _get(url, f"/robots/{name}")
    if info.status_code == 404:
        raise UnknownRobot(f"the service at {url} has no robot {name!r}", pointer="/robot",
                           robot=name, url=url)
    if info.status_code != 200:
        raise PhaseplanError(f"GET {url}/robots/{name}: {info.status_code} {info.text[:200]}",
                             url=url)
    answer = _get(url, f"/robots/{name}/definition")
    if answer.status_code != 200:
        raise PhaseplanError(f"GET {url}/robots/{name}/definition: {answer.status_code} "
                             f"{answer.text[:200]}", url=url)
    row = stored(answer.json())
    if row["content_hash"] != info.json()["content_hash"]:
        raise PhaseplanError(f"robot {name!r} builds here with content hash "
                             f"{row['content_hash']}, the service's is "
                             f"{info.json()['content_hash']} (different versions?)",
                             robot=name, here=row["content_hash"],
                             service=info.json()["content_hash"])
    return row


def resolve(name: str, rows: dict[str, StoredRobot], url: str | None) -> StoredRobot | None:
    """The stored row for ``name`` (a file's robot, else the service's when ``url``
    is given and ``name`` is not built in); None for a built-in. Fetched rows are
    kept in ``rows``."""
    if name in rows:
        return rows[name]
    if name in robots.builtin_names():
        return None
    if url is None:
        raise UnknownRobot(f"unknown robot {name!r}: give --robot-file, or --url of a service "
                           f"that stores it (built-in: {', '.join(robots.builtin_names())})",
                           pointer="/robot", robot=name)
    rows[name] = from_service(url, name)
    return rows[name]


def arm(name: str, rows: dict[str, StoredRobot], url: str | None) -> Arm:
    """The arm called ``name`` (see :func:`resolve`)."""
    return userarms.resolve(name, resolve(name, rows, url))


def file_rows(args: argparse.Namespace, name: str | None = None) -> dict[str, StoredRobot]:
    """``{name: row}`` of ``--robot-file`` (empty without it). The chain options
    without a file are refused."""
    if args.robot_file is None:
        if args.lock or args.max_acceleration or args.tool_link or args.base_link:
            raise InvalidRequest("--tool-link, --base-link, --lock and --max-acceleration "
                                 "need --robot-file", pointer="--robot-file")
        return {}
    row = stored(definition(args, name))
    return {row["name"]: row}
