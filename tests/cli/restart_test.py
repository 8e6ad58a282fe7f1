#!/usr/bin/env python3
"""kill -9 while a job runs, restart on the same file: the job completes with the
same summary and series as an uninterrupted run, no accepted job is lost, and after a
clean restart every result reads back identically.

usage: restart_test.py PATH/TO/icedem
"""
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request

ICEDEM = sys.argv[1]
LONG_JOB = {"type": "moored", "duration_s": 1500, "output": {"interval_s": 2.0, "frames": 2}}
SMALL_JOB = {"type": "moored", "duration_s": 20, "output": {"frames": 1},
             "ice": {"field_length_m": 300, "field_width_m": 300}}
WALL_CLOCK = ("wall_time_s", "floe_steps_per_s")  # the only numbers allowed to differ


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    def __init__(self, db):
        self.port = free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.proc = subprocess.Popen(
            [ICEDEM, "serve", "--port", str(self.port), "--db", db, "--workers", "1", "--quiet"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        for _ in range(200):
            try:
                self.get("/v1/health")
                return
            except OSError:
                time.sleep(0.05)
        raise SystemExit("FAIL: server did not start: " + self.proc.stderr.read().decode())

    def request(self, method, path, body=None):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=30) as r:
            return r.read()

    def get(self, path):
        return self.request("GET", path)

    def submit(self, job):
        return json.loads(self.request("POST", "/v1/jobs", job))["id"]

    def job(self, jid):
        return json.loads(self.get(f"/v1/jobs/{jid}"))

    def wait(self, jid, states, timeout=120):
        deadline = time.time() + timeout
        while time.time() < deadline:
            j = self.job(jid)
            if j["status"] in states:
                return j
            time.sleep(0.05)
        raise SystemExit(f"FAIL: job {jid} stuck in {j['status']}")

    def results(self, jid):
        summary = json.loads(self.get(f"/v1/jobs/{jid}/summary"))
        for k in WALL_CLOCK:
            summary["numerics"].pop(k)
        return summary, self.get(f"/v1/jobs/{jid}/series?format=csv"), self.get(f"/v1/jobs/{jid}/frames/1.svg")

    def kill9(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        rc = self.proc.wait(timeout=20)
        assert rc == 0, f"exit code {rc} after SIGTERM"


def main():
    work = tempfile.mkdtemp(prefix="icedem-restart-")
    db = os.path.join(work, "jobs.db")

    # 1. The long job runs; five small ones wait behind it; kill -9 mid-run.
    a = Server(db)
    long_id = a.submit(LONG_JOB)
    small_ids = [a.submit(dict(SMALL_JOB, seed=k + 1)) for k in range(5)]
    deadline = time.time() + 60
    while a.job(long_id)["progress"] < 0.2:
        assert time.time() < deadline, "the long job never made progress"
        time.sleep(0.05)
    assert a.job(long_id)["status"] == "running"
    a.kill9()

    # 2. Restart on the same file: the job runs again and completes; nothing is lost.
    b = Server(db)
    done = b.wait(long_id, {"successful", "failed"})
    assert done["status"] == "successful", done
    assert done["attempts"] == 2, f"expected a second attempt, got {done['attempts']}"
    for jid in small_ids:
        assert b.wait(jid, {"successful", "failed"})["status"] == "successful"
    after_crash = b.results(long_id)

    # 3. The same job uninterrupted, on another store, gives the same numbers.
    ref = Server(os.path.join(work, "reference.db"))
    ref_id = ref.submit(LONG_JOB)
    ref.wait(ref_id, {"successful"})
    reference = ref.results(ref_id)
    ref.stop()
    assert after_crash[0] == reference[0], "summary differs from an uninterrupted run"
    assert after_crash[1] == reference[1], "series differs from an uninterrupted run"
    assert after_crash[2] == reference[2], "frame differs from an uninterrupted run"

    # 4. A clean restart reads every result back identically.
    b.stop()
    c = Server(db)
    assert c.results(long_id) == after_crash, "results changed across a clean restart"
    listed = json.loads(c.get("/v1/jobs?limit=100"))["jobs"]
    assert sorted(int(j["id"]) for j in listed) == sorted(int(i) for i in [long_id] + small_ids)
    assert all(j["status"] == "successful" for j in listed)
    c.stop()
    print(f"restart_test: passed (long job attempts={done['attempts']}, "
          f"{len(small_ids)} queued jobs survived, summary and series identical)")


if __name__ == "__main__":
    main()
