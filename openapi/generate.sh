#!/usr/bin/env bash
# Regenerate the OpenAPI spec and the Python client (offline).
#   bash openapi/generate.sh        (make openapi runs the export, then this)
# The client is generated outside the repo (so the generator's ruff post-hooks
# format it with ruff's defaults, not the repo's excludes) and copied in.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="$PWD/.venv/bin"
export PATH="$BIN:$PATH"   # the generator's post-hooks call ruff
"$BIN/python" -m service.openapi_export openapi/openapi.json
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# the client's copy: without the model-level oneOf rules the generator cannot read
"$BIN/python" -m service.openapi_export --client openapi/openapi.json "$tmp/client-spec.json"
"$BIN/openapi-python-client" generate --path "$tmp/client-spec.json" \
    --output-path "$tmp/phaseplan_client" --meta none --config openapi/config.yaml
rm -rf "$tmp/phaseplan_client/.ruff_cache"
rm -rf openapi/client/phaseplan_client
mkdir -p openapi/client
cp -r "$tmp/phaseplan_client" openapi/client/phaseplan_client
