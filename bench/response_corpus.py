#!/usr/bin/env python3
"""Record what a build of icedem answers, to compare two builds byte for byte.

    python3 bench/response_corpus.py BUILD/server/icedem OUT_DIR

Starts `icedem serve` on a free loopback port with a throwaway store, sends a fixed
set of requests and writes one file per answer (status line, content type, body)
into OUT_DIR. Then `diff -r A B` between the corpora of two builds shows every
answer that changed. Volatile parts are masked: timestamps, the version string and
wall-clock figures.

The requests: the service routes (health, presets, the web page), three short jobs
(moored, towed, impact) with every result route, and for every scalar field of each
preset's resolved scenario a set of refused values (below and above any range, the
wrong JSON type, an unknown enum value), plus malformed bodies, unknown fields,
wrong methods and unknown routes. Refactors that must not change behaviour (the
scenario field table, typed core errors) are checked with it: the corpora of the
build before and after must be identical, the OpenAPI document excepted.
"""
import json
import os
import re
import sys
import tempfile
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "cli"))
from icedem_server import Server  # noqa: E402  (`icedem serve` on a port it chooses)

MASKS = [
    (re.compile(r'"(created|started|finished)":"[^"]*"'), r'"\1":"T"'),
    (re.compile(r'"version":"[^"]*"'), '"version":"V"'),
    (re.compile(r'icedem [0-9.]+\+[0-9a-f]+(-dirty)?'), "icedem V"),
    (re.compile(r'"(elapsed_s|wall_s|wall_time_s|floe_steps_per_s|run_time_s|runtime_s)":[0-9.eE+-]+'), r'"\1":0'),
]


def request(base, method, path, body=None, ctype="application/json"):
    data = None
    headers = {}
    if body is not None:
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
        headers["Content-Type"] = ctype
    req = urllib.request.Request(base + path, data=data, method=method, headers=headers)
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return r.status, r.headers.get("Content-Type", ""), r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers.get("Content-Type", ""), e.read()


def masked(text):
    for rx, sub in MASKS:
        text = rx.sub(sub, text)
    return text


def leaves(doc, prefix=""):
    """(pointer, value) of every scalar of a resolved scenario."""
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from leaves(v, prefix + "/" + k)
    elif isinstance(doc, list):
        if doc and all(not isinstance(x, (dict, list)) for x in doc) and len(doc) <= 3:
            yield prefix, doc
    else:
        yield prefix, doc


def patch_at(pointer, value):
    keys = pointer.strip("/").split("/")
    out = value
    for k in reversed(keys):
        out = {k: out}
    return out


def bad_values(value):
    if isinstance(value, bool):
        return [3, "yes"]
    if isinstance(value, (int, float)):
        return [-1e300, 1e300, -1, 0, "x", [1]]
    if isinstance(value, str):
        return ["no-such-value", 5]
    if isinstance(value, list):
        return [[1], "x", [1, 2, 3]]
    if value is None:
        return [-1, "x"]
    return []


def main():
    binary, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="icedem-corpus-")
    server = Server(binary, os.path.join(tmp, "c.db"), workers=1).start()
    base = server.url
    count = 0

    def record(name, method, path, body=None, ctype="application/json"):
        nonlocal count
        status, ct, data = request(base, method, path, body, ctype)
        text = data.decode("utf-8", "replace")
        with open(os.path.join(out, f"{count:04d}-{name}"), "w") as f:
            f.write(f"{method} {path}\n{status} {ct}\n{masked(text)}\n")
        count += 1
        return status, text

    try:
        for p in ["/v1/health", "/v1/presets", "/v1/presets/kulluk", "/v1/presets/hsva",
                  "/v1/presets/timco", "/v1/presets/none", "/", "/v1/jobs"]:
            record("route" + p.replace("/", "_"), "GET", p)
        jobs = {
            "moored": {"type": "moored", "duration_s": 20, "ice": {"concentration": 0.3},
                       "output": {"frames": 2, "line_tensions": True}},
            "towed": {"type": "towed", "duration_s": 10, "output": {"frames": 2}},
            "impact": {"type": "impact", "impact": {"count": 5}},
        }
        ids = {}
        for name, body in jobs.items():
            status, text = record("submit-" + name, "POST", "/v1/jobs", body)
            if status == 201:
                ids[name] = json.loads(text)["id"]
        for name, jid in ids.items():
            for _ in range(600):
                st = json.loads(request(base, "GET", f"/v1/jobs/{jid}")[2])["status"]
                if st in ("successful", "failed", "dismissed"):
                    break
                time.sleep(0.1)
            for p in ["", "/summary", "/series", "/series?format=csv",
                      "/series?channels=t_s,ice_load_x_n", "/series?channels=nope",
                      "/frames/0.svg", "/frames/99.svg", "/plot.svg"]:
                record(f"job-{name}" + re.sub(r"[^a-z0-9]+", "_", p), "GET",
                       f"/v1/jobs/{jid}{p}")
        for preset, kind in [("kulluk", "moored"), ("hsva", "towed"), ("timco", "impact")]:
            resolved = json.loads(request(base, "GET", f"/v1/presets/{preset}")[2])
            for pointer, value in leaves(resolved):
                if pointer in ("/type", "/preset"):
                    continue
                for i, bad in enumerate(bad_values(value)):
                    body = {"type": kind}
                    body.update(patch_at(pointer, bad))
                    record(f"bad-{kind}{pointer.replace('/', '_')}-{i}", "POST", "/v1/jobs",
                           body)
            record(f"unknown-{kind}", "POST", "/v1/jobs",
                   {"type": kind, "ice": {"nope": 1}, "nope": 2})
        for i, raw in enumerate([b"", b"{", b"[1]", b"null", b'{"type": "x"}', b"\xff",
                                 b'{"duration_s": 1e999}', b'{"seed": 99999999999999999999}',
                                 b'{"ice": {"floes_m": [[[0,0],[1,0]]]}}',
                                 b'{"ice": {"floes_m": [[[0,0],[0,1],[1,0]]]}}',
                                 b'{"ice": {"floes_m": [[[0,0],[10,0],[10,10],[0,10]],'
                                 b'[[5,5],[15,5],[15,15],[5,15]]]}}']):
            record(f"raw-{i}", "POST", "/v1/jobs", raw)
        record("ctype", "POST", "/v1/jobs", b"{}", "text/plain")
        for method, p in [("PUT", "/v1/jobs"), ("DELETE", "/v1/health"), ("GET", "/v2"),
                          ("GET", "/v1/jobs/999999"), ("GET", "/v1/jobs?limit=x")]:
            record(f"method-{method}" + p.replace("/", "_"), method, p)
    finally:
        server.stop(timeout=30)
    print(f"{count} answers in {out}")


if __name__ == "__main__":
    main()
