"""Write the OpenAPI document: ``python -m service.openapi_export openapi/openapi.json``.

``python -m service.openapi_export --client SPEC OUT`` writes the copy the Python
client is generated from: the spec without the model-level ``oneOf`` rules ("exactly
one of q or hand", "of dh or urdf"), which openapi-python-client cannot read (it drops
such models); the client's models then accept both fields and the server enforces
the rule (422).
"""

from __future__ import annotations

import copy
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

from service.app import create_app
from service.settings import Settings


def spec() -> dict[str, object]:
    with tempfile.TemporaryDirectory() as tmp:
        app = create_app(Settings(db_path=Path(tmp) / "x.sqlite3", start_workers=False))
        return app.openapi()


def for_client(doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` without the ``oneOf`` of object schemas that also have properties."""
    out = copy.deepcopy(doc)
    for schema in out.get("components", {}).get("schemas", {}).values():
        if "properties" in schema:
            schema.pop("oneOf", None)
    return out


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args and args[0] == "--client":
        src, dst = Path(args[1]), Path(args[2])
        dst.write_text(json.dumps(for_client(json.loads(src.read_text())), indent=2,
                                  sort_keys=True) + "\n")
        return 0
    out = Path(args[0] if args else "openapi/openapi.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(spec(), indent=2, sort_keys=True) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
