#!/usr/bin/env bash
# Sets up the machine, builds icedem (release) and starts the service in the foreground
# with its SQLite store in ./icedem.db. Extra arguments go to `icedem serve`
# (e.g. scripts/serve.sh --port 9000 --workers 2). Ctrl-C stops it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target icedem
exec build/release/server/icedem serve --db "${ICEDEM_DB:-icedem.db}" "$@"
