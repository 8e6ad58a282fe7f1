#!/usr/bin/env python3
"""docs/integration.md's check script, taken from the document as it stands and run
as another team's CI would run it (icedem on the PATH): the first run records the
summary, the second compares and passes, a stored summary with one number changed
makes it fail with a diff; and the recorded summary is what `icedem run` gives for the
same scenario without a server. So the documented steps cannot rot.

usage: integration_doc_test.py PATH/TO/icedem PATH/TO/docs/integration.md
"""
import json
import os
import re
import socket
import subprocess
import sys
import tempfile

ICEDEM, DOC = sys.argv[1], sys.argv[2]
MARK = "<!-- integration-script:"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def script_from_doc():
    text = open(DOC).read()
    start = text.index(MARK)
    m = re.compile(r"```sh\n(.*?)```", re.S).search(text, start)
    assert m, "no sh block after the integration-script mark"
    return m.group(1)


def job_from_script(script):
    m = re.search(r"-d '(\{.*?\})'", script, re.S)
    assert m, "no job body (-d '...') in the script"
    return json.loads(m.group(1))


def main():
    script = script_from_doc()
    with tempfile.TemporaryDirectory(prefix="icedem-integration-") as tmp:
        path = os.path.join(tmp, "icedem-check.sh")
        with open(path, "w") as f:
            f.write(script)
        env = dict(os.environ, PATH=os.path.dirname(os.path.abspath(ICEDEM)) + ":" +
                   os.environ["PATH"], ICEDEM_PORT=str(free_port()))
        expected = os.path.join(tmp, "expected.json")

        def run():
            return subprocess.run(["bash", path, expected], cwd=tmp, env=env,
                                  capture_output=True, text=True, timeout=120)

        first = run()
        assert first.returncode == 0 and "recorded" in first.stdout, first.stdout + first.stderr
        recorded = json.load(open(expected))
        again = run()
        assert again.returncode == 0 and "summary as stored" in again.stdout, \
            again.stdout + again.stderr
        # The stored summary is the local run's (no server, no store in between).
        job = os.path.join(tmp, "job.json")
        json.dump(job_from_script(script), open(job, "w"))
        local = subprocess.run([ICEDEM, "run", job, "--out", os.path.join(tmp, "out")],
                               capture_output=True, text=True, timeout=120)
        assert local.returncode == 0, local.stderr
        summary = json.load(open(os.path.join(tmp, "out", "summary.json")))
        for key in ("wall_time_s", "floe_steps_per_s"):
            summary["numerics"].pop(key)
        assert summary == recorded, "the served summary is not the local run's"
        # One number changed in the stored file: the check must fail, showing it.
        text = open(expected).read()
        changed = re.sub(r'("floes": )(\d+)', lambda m: m.group(1) + str(int(m.group(2)) + 1),
                         text, count=1)
        assert changed != text, "no floe count in the summary to change"
        open(expected, "w").write(changed)
        bad = run()
        assert bad.returncode == 1 and '"floes"' in bad.stdout, bad.stdout + bad.stderr
        left = [n for n in os.listdir(tmp) if n not in ("icedem-check.sh", "expected.json",
                                                         "job.json", "out")]
        assert not left, f"the check left {left} behind"
    print("PASS: docs/integration.md's script records, compares, and fails on a changed summary")


if __name__ == "__main__":
    main()
