#!/usr/bin/env bash
# Regenerate the OpenAPI spec and the Python client (offline).
#   bash openapi/generate.sh        (make openapi runs this after the export)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=.venv/bin
export PATH="$PWD/$BIN:$PATH"   # the generator's post-hooks call ruff
$BIN/python -m service.openapi_export openapi/openapi.json
rm -rf openapi/client/phaseplan_client
$BIN/openapi-python-client generate --path openapi/openapi.json --output-path openapi/client/phaseplan_client \
    --meta none --overwrite --config openapi/config.yaml
