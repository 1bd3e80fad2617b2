"""`make bench`: run every benchmark and write benchmarks/results.md.

Each ``benchmarks/bench_*.py`` has ``main() -> str`` returning a markdown
section (medians, ratios against the anchor measured in the same run). Each
section is kept in ``benchmarks/results/<name>.md``; ``results.md`` joins the
latest of every section. Pass names to run a subset:
``python -m benchmarks.run planner dynamics``.
"""

from __future__ import annotations

import importlib
import os
import platform
import sys
import time
import traceback
from pathlib import Path

ORDER = ["dynamics", "kernel", "rates", "planner", "scale", "baselines", "effort", "servo",
         "service", "lanes", "store", "startup"]


def main(argv: list[str] | None = None) -> int:
    names = (argv if argv is not None else sys.argv[1:]) or ORDER
    here = Path(__file__).resolve().parent
    sections = here / "results"
    sections.mkdir(exist_ok=True)
    failed = 0
    for name in names:
        t0 = time.perf_counter()
        try:
            module = importlib.import_module(f"benchmarks.bench_{name}")
            section = module.main()
        except Exception:  # a broken benchmark must not hide the others
            failed += 1
            section = f"## {name}\n\nFAILED:\n\n```\n{traceback.format_exc()}```\n"
        elapsed = time.perf_counter() - t0
        print(section, flush=True)
        stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
        (sections / f"{name}.md").write_text(
            f"{section}\n\n_(`python -m benchmarks.run {name}`, {stamp}, "
            f"{platform.machine()}, Python {platform.python_version()}, load average "
            f"{os.getloadavg()[0]:.1f}, {elapsed:.0f} s)_\n")
    parts = ["# Benchmark results\n\nCommand: `make bench` (each section: its own command "
             "and time below it). Medians; ratios against the anchor measured in the same run.\n"]
    parts += [(sections / f"{n}.md").read_text() for n in ORDER if (sections / f"{n}.md").exists()]
    (here / "results.md").write_text("\n".join(parts))
    print(f"wrote {here / 'results.md'}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
