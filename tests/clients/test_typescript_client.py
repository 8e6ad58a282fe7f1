#!/usr/bin/env python3
"""A TypeScript client generated from the service's own OpenAPI document.

    python3 tests/clients/test_typescript_client.py path/to/icedem CACHE_DIR

Starts `icedem serve`, fetches GET /v1/openapi.json, generates api.d.ts from it with
openapi-typescript (from the npm registry), then runs `tsc --noEmit --strict`:
tests/clients/typescript/partial_request.ts (requests that give only some fields, as
a request may) must type-check, and each wrong_*.ts (an unknown enum value, a string
for a number, an object of another type) must fail, at the line marked
`// expect-error`. So the request schema really lets defaulted fields out, and still
types what is given.

openapi-typescript and typescript are installed once into CACHE_DIR/node_modules
(the build tree), at the versions pinned below; reruns need no network. Without node
and npm, or when the registry cannot be reached, the test exits 77, which CTest
reports as skipped, with the reason on stdout (scripts/setup.sh --test installs npm).
"""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "cli"))
import icedem_server  # noqa: E402

# Pinned so that a rerun uses the cache and a new release cannot change the verdict.
# typescript 5 is openapi-typescript 7's peer dependency.
PACKAGES = ["openapi-typescript@7.13.0", "typescript@5.9.3"]
SKIP = 77  # SKIP_RETURN_CODE in tests/cli/CMakeLists.txt
SOURCES = os.path.join(HERE, "typescript")


def skip(reason):
    print("SKIPPED: " + reason)
    sys.exit(SKIP)


def install(cache):
    """The folder's node_modules/.bin, installing PACKAGES there when the cache does
    not already hold exactly them."""
    if not shutil.which("node"):  # the cached tools run on it too
        skip("node is not installed (scripts/setup.sh --test installs Debian's npm, which brings it)")
    stamp = os.path.join(cache, "installed.json")
    bin_dir = os.path.join(cache, "node_modules", ".bin")
    tools = [os.path.join(bin_dir, t) for t in ("openapi-typescript", "tsc")]
    try:
        with open(stamp) as f:
            if json.load(f) == PACKAGES and all(os.access(t, os.X_OK) for t in tools):
                return bin_dir
    except (OSError, ValueError):
        pass
    if not shutil.which("npm"):
        skip("npm is not installed (scripts/setup.sh --test installs Debian's npm)")
    os.makedirs(cache, exist_ok=True)
    with open(os.path.join(cache, "package.json"), "w") as f:
        json.dump({"name": "icedem-typescript-client-test", "private": True}, f)
    try:
        r = subprocess.run(["npm", "install", "--no-audit", "--no-fund", "--save-exact",
                            *PACKAGES], cwd=cache, capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        skip("npm install %s took over 10 minutes (registry unreachable?)" % " ".join(PACKAGES))
    if r.returncode != 0 or not all(os.access(t, os.X_OK) for t in tools):
        tail = "\n".join((r.stdout + r.stderr).strip().splitlines()[-5:])
        skip("npm could not install %s (registry unreachable?):\n%s" % (" ".join(PACKAGES), tail))
    with open(stamp, "w") as f:
        json.dump(PACKAGES, f)
    return bin_dir


def tsc(bin_dir, work, names):
    """The errors of one `tsc --noEmit --strict` run over `names`, as {file: [line, ...]},
    and its output (one run: each start of tsc reads the whole generated api.d.ts)."""
    r = subprocess.run([os.path.join(bin_dir, "tsc"), "--noEmit", "--strict", "--target", "es2020",
                        "--moduleResolution", "node", "--pretty", "false", *names],
                       cwd=work, capture_output=True, text=True, timeout=300)
    errors = {}
    for m in re.finditer(r"^([\w.]+)\((\d+),\d+\): error", r.stdout + r.stderr, re.M):
        errors.setdefault(m.group(1), []).append(int(m.group(2)))
    if r.returncode != 0 and not errors:
        errors[""] = [0]  # tsc failed without a located error: count it against every file
    return errors, r.stdout + r.stderr


def main():
    icedem, cache = sys.argv[1], os.path.abspath(sys.argv[2])
    bin_dir = install(cache)
    failures = []
    with tempfile.TemporaryDirectory(prefix="icedem-ts-") as work:
        server = icedem_server.Server(icedem)
        server.start()
        try:
            doc = server.get("/v1/openapi.json")
        finally:
            assert server.stop() == 0
        with open(os.path.join(work, "openapi.json"), "w") as f:
            json.dump(doc, f)
        # --default-non-nullable false: by default openapi-typescript types every
        # property that has a `default` as always present, which is right for answers
        # and wrong for a request, where a default is what a left-out field takes
        # (docs/api.md, Clients, says so to TypeScript users).
        r = subprocess.run([os.path.join(bin_dir, "openapi-typescript"), "openapi.json",
                            "--default-non-nullable", "false", "--output", "api.d.ts"],
                           cwd=work, capture_output=True, text=True, timeout=300)
        if r.returncode != 0:
            print(r.stdout + r.stderr)
            print("FAIL: openapi-typescript could not read the document")
            return 1
        for name in sorted(os.listdir(SOURCES)):
            shutil.copy(os.path.join(SOURCES, name), work)
        wrong = sorted(n for n in os.listdir(SOURCES) if n.startswith("wrong_"))
        errors, out = tsc(bin_dir, work, ["partial_request.ts", *wrong])
        if any(f not in wrong for f in errors):  # partial_request.ts, or api.d.ts itself
            failures.append("partial_request.ts does not type-check:\n" + out)
        else:
            print("ok: partial_request.ts type-checks")
        for name in wrong:
            with open(os.path.join(SOURCES, name)) as f:
                marked = [n + 1 for n, line in enumerate(f) if "// expect-error" in line]
            # An error elsewhere (a broken import, a typo in the test) must not pass for
            # the one the file is about: it must fail on its marked line, and only there.
            lines = errors.get(name, [])
            if not lines:
                failures.append("%s type-checks, but must not" % name)
            elif any(line not in marked for line in lines):
                failures.append("%s fails on other lines than %s:\n%s" % (name, marked, out))
            else:
                first = next(l for l in out.splitlines() if l.startswith(name))
                print("ok: %s fails to type-check, as it must: %s" % (name, first))
        if not wrong:
            failures.append("no wrong_*.ts in " + SOURCES)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
