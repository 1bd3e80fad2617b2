#!/usr/bin/env bash
# The page tests drive Debian's Chromium headless (no browser download).
# Install it when absent; root on these machines, so apt-get works as is.
set -euo pipefail
command -v chromium >/dev/null 2>&1 && exit 0
if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
command -v chromium
