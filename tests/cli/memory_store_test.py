#!/usr/bin/env python3
"""`icedem serve --db :memory:` as another team's test runs it: it writes no file (its
working directory stays empty), serves a job to the end, and that job's summary is the
one a file store gives for the same request. Also the server id: --server-id as given,
and by default the host name and the pid, in the probes and in /metrics.

usage: memory_store_test.py PATH/TO/icedem
"""
import json
import os
import socket
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from icedem_server import Server  # noqa: E402

ICEDEM = os.path.abspath(sys.argv[1])
SMALL_JOB = {"type": "moored", "duration_s": 20, "output": {"frames": 1},
             "ice": {"field_length_m": 300, "field_width_m": 300}}
WALL_CLOCK = ("wall_time_s", "floe_steps_per_s")  # the only numbers allowed to differ


def summary_of(server):
    jid = server.submit(SMALL_JOB)
    job = server.wait(jid, ("successful", "failed"), timeout=120)
    assert job["status"] == "successful", job
    summary = server.get(f"/v1/jobs/{jid}/summary")
    for key in WALL_CLOCK:
        summary["numerics"].pop(key)
    return summary


def main():
    with tempfile.TemporaryDirectory(prefix="icedem-memory-") as cwd:
        os.chdir(cwd)
        mem = Server(ICEDEM, ":memory:", ["--server-id", "ci-1"]).start()
        ready = mem.get("/v1/health/ready")
        assert ready["status"] == "ok" and ready["server_id"] == "ci-1", ready
        in_memory = summary_of(mem)
        status, _, metrics = mem.request("GET", "/metrics")
        assert status == 200
        assert b'icedem_server_info{server_id="ci-1",version="' in metrics, metrics[-400:]
        assert mem.stop() == 0, mem.output()
        left = os.listdir(cwd)
        assert left == [], f"--db :memory: wrote {left} in its working directory"
        os.chdir("/")

    # The same request on a file store: the same numbers (the store must not matter).
    on_file = Server(ICEDEM).start()
    ready = on_file.get("/v1/health/ready")
    expected_id = f"{socket.gethostname()}-{on_file.proc.pid}"
    assert ready["server_id"] == expected_id, (ready, expected_id)
    from_file = summary_of(on_file)
    assert on_file.stop() == 0
    assert in_memory == from_file, json.dumps([in_memory, from_file])[:2000]

    # A second :memory: server starts fresh: no job of the first survived.
    again = Server(ICEDEM, ":memory:").start()
    listed = again.get("/v1/jobs")
    assert listed["jobs"] == [], listed
    assert again.stop() == 0
    print("PASS: --db :memory: writes no file, runs a job as a file store does; server ids")


if __name__ == "__main__":
    main()
