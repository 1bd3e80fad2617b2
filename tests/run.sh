#!/usr/bin/env bash
# The whole test suite. Integration tests start (and stop) their own server on
# a free loopback port through a pytest fixture, so nothing else is needed.
set -uo pipefail
cd "$(dirname "$0")/.."
bash tests/ensure_chromium.sh
# Compile (or load) the planner's numba kernels once, before pytest's two workers and
# the servers they start would each compile them (~30 s from an empty cache).
.venv/bin/python -c "import time, planners.pipeline as s; t = time.perf_counter(); \
print(f'planner kernels: {s.warm_up()}, {time.perf_counter() - t:.1f} s')" || exit 1
# loadfile: each module (and the server its fixture starts) stays on one worker.
.venv/bin/python -m pytest -q -n 2 --dist loadfile --timeout 600 tests "$@"
rc=$?
# pytest exits 5 when it collected no test: that is a failure for us too.
exit $rc
