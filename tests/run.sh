#!/usr/bin/env bash
# The whole test suite. Integration tests start (and stop) their own server on
# a free loopback port through a pytest fixture, so nothing else is needed.
set -uo pipefail
cd "$(dirname "$0")/.."
.venv/bin/python -m pytest -q -n 2 --timeout 600 tests "$@"
rc=$?
# pytest exits 5 when it collected no test: that is a failure for us too.
exit $rc
