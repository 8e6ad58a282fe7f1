#!/usr/bin/env bash
# Installs exactly the Debian 12 packages icedem needs to build, test and run.
#   scripts/setup.sh          what building and serving need
#   scripts/setup.sh --test   and what the test suite needs besides (a headless browser
#                             for the web page's test, clang-format, and npm for the
#                             TypeScript client's test unless node's npm is there already)
#   scripts/setup.sh --bench  and the HTTP load generator of bench/http_throughput.sh
#                             (flags combine: --test --bench)
#   scripts/setup.sh --fuzz   and what the `fuzz` preset needs besides (clang 14; its
#                             libFuzzer, ASan and UBSan runtimes are in libclang-rt-14-dev)
# Idempotent: does nothing (and needs no network) when everything is present.
# Runs as root directly, through sudo otherwise.
set -euo pipefail

PACKAGES=(
  g++ cmake make pkg-config git
  libcpp-httplib-dev nlohmann-json3-dev libeigen3-dev libboost-dev
  libsqlite3-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3 curl
)
TEST_PACKAGES=(chromium clang-format)
# npm (it brings node) for tests/clients/test_typescript_client.py. A machine whose Node.js
# comes from elsewhere has its own npm, and Debian's would conflict with that nodejs.
if ! command -v npm >/dev/null 2>&1; then TEST_PACKAGES+=(npm); fi
BENCH_PACKAGES=(wrk)
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

for arg in "$@"; do
  case "$arg" in
    --test) PACKAGES+=("${TEST_PACKAGES[@]}") ;;
    --bench) PACKAGES+=("${BENCH_PACKAGES[@]}") ;;
    --fuzz) PACKAGES+=("${FUZZ_PACKAGES[@]}") ;;
    *) echo "usage: scripts/setup.sh [--test] [--bench] [--fuzz]" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then SUDO=(); else SUDO=(sudo); fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
