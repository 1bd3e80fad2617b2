"""The README's error-code table is the documented contract: it must list
exactly the codes the service can answer with."""

from __future__ import annotations

import re
from pathlib import Path

from service.errors import CODES

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_lists_exactly_the_error_codes() -> None:
    text = README.read_text()
    table = text[text.index("## Error codes"):]
    table = table[:table.index("\n## ", 1)]
    documented = set(re.findall(r"^\| `([a-z_]+)` \|", table, flags=re.M))
    assert documented == set(CODES), (sorted(documented - set(CODES)),
                                      sorted(set(CODES) - documented))
