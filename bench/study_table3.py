#!/usr/bin/env python3
"""The `table3` study with one seed per point (18 runs of 3000 s) through the service:
starts `icedem serve` with a throwaway store and 2 workers (this machine's cores),
submits the study, waits until every job has finished and prints the wall time from
the POST to the last result (docs/performance.md, "A whole study").

    python3 bench/study_table3.py build/release/server/icedem [--workers 2] [--seeds 1]

Exits 1 if a job did not succeed. Time it as a whole command (several runs) for a
figure with its spread; the printed time excludes the server's start and stop.
"""
import argparse
import json
import os
import sys
import tempfile
import time
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "cli"))
from icedem_server import Server  # noqa: E402  (`icedem serve` on a port it chooses)


def call(base, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"} if data else {})
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.loads(r.read())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("icedem")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=1)
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="icedem-table3-")
    server = Server(args.icedem, os.path.join(tmp, "s.db"), workers=args.workers).start()
    base = server.url
    try:
        start = time.monotonic()
        study = call(base, "POST", "/v1/studies", {"preset": "table3", "seeds": args.seeds})
        while True:
            st = call(base, "GET", f"/v1/studies/{study['id']}")
            if st["status"] in ("successful", "failed", "dismissed"):
                break
            time.sleep(0.2)
        wall = time.monotonic() - start
        print(f"table3, {st['jobs']} jobs, {args.workers} workers: {st['status']} in {wall:.1f} s")
        return 0 if st["status"] == "successful" else 1
    finally:
        server.stop(timeout=60)


if __name__ == "__main__":
    sys.exit(main())
