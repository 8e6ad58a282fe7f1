#!/usr/bin/env bash
# Installs exactly the Debian 12 packages icedem needs to build, test and run.
#   scripts/setup.sh          what building and serving need
#   scripts/setup.sh --test   and what the test suite needs besides (a headless browser
#                             for the web page's test, clang-format, nginx and python3-yaml
#                             for tests/deploy, and npm for the TypeScript client's test
#                             unless node's npm is there already)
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
  libsqlite3-dev libpq-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3 curl
)
# python3-venv, -pip, -setuptools and -wheel: tests/clients/test_python_package.py installs
# clients/python offline into a venv; python3-pandas for its DataFrame check.
# postgresql: the server binaries (initdb, pg_ctl) for the PostgreSQL job-store tests,
# which start a throwaway cluster of their own (tests/support/pg_cluster.h).
# nginx and python3-yaml: tests/deploy (nginx -t on deploy/nginx/icedem.conf, the YAML
# manifests) and the several-servers test behind nginx.
TEST_PACKAGES=(chromium clang-format python3-scipy python3-venv python3-pip python3-setuptools
               python3-wheel python3-pandas postgresql nginx python3-yaml)
# npm (it brings node) for tests/clients/test_typescript_client.py. A machine whose Node.js
# comes from elsewhere has its own npm, and Debian's would conflict with that nodejs.
if ! command -v npm >/dev/null 2>&1; then TEST_PACKAGES+=(npm); fi
BENCH_PACKAGES=(wrk)
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

test_tools=0
for arg in "$@"; do
  case "$arg" in
    --test) PACKAGES+=("${TEST_PACKAGES[@]}"); test_tools=1 ;;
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

# openapi-spec-validator (tests/clients/test_openapi_spec.py) is in no Debian package,
# only on pip's registry: tried where it is missing, and its test skips (saying so)
# where pip cannot reach the registry.
if [ "$test_tools" = 1 ] && ! python3 -c 'import openapi_spec_validator' 2>/dev/null; then
  python3 -m pip install --quiet --retries 0 --timeout 15 openapi-spec-validator >/dev/null 2>&1 ||
    echo "setup: pip could not install openapi-spec-validator; its test will be skipped" >&2
fi

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then SUDO=(); else SUDO=(sudo); fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
