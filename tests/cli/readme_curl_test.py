"""The README's curl lines, as written there, against a real `icedem serve`: the job
they read is the one their POST made (taken from its Location header), not a fixed
id. Run twice, they must follow two different jobs.

    python3 readme_curl_test.py ICEDEM README.md
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from icedem_server import Server  # noqa: E402

FIRST = "# Submit; the answer's Location header"
LAST = 'curl -s "$JOB/series?format=csv" > series.csv'


def readme_lines(readme):
    """The shell lines from FIRST to LAST, with the README's address."""
    text = open(readme, encoding="utf-8").read()
    start = text.index(FIRST)
    end = text.index(LAST, start) + len(LAST)
    return text[start:end] + "\n"


def main():
    icedem, readme = sys.argv[1], sys.argv[2]
    script = readme_lines(readme)
    assert "127.0.0.1:8080" in script, "the README's lines name no address"
    server = Server(icedem, workers=1)
    server.start()
    try:
        script = script.replace("http://127.0.0.1:8080", server.url)
        seen = []
        with tempfile.TemporaryDirectory(prefix="icedem-readme-") as work:
            for _ in range(2):
                out = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=work,
                                     capture_output=True, text=True, timeout=60)
                assert out.returncode == 0, out.stderr
                lines = out.stdout.splitlines()
                # echo "$JOB", then the job itself (one JSON line, no newline after it:
                # the summary's problem follows on the same line).
                job_url = lines[0]
                assert job_url.startswith(server.url + "/v1/jobs/"), lines[0]
                job_id = job_url.rsplit("/", 1)[1]
                job, end = json.JSONDecoder().raw_decode(lines[1])
                assert job["id"] == job_id, (job["id"], job_id)
                rest = lines[1][end:]
                # The summary: the result, or "not ready" naming this very job.
                if rest.startswith('{"detail"'):
                    assert json.loads(rest)["detail"].startswith(f"job {job_id} "), rest
                assert os.path.exists(os.path.join(work, "series.csv"))
                seen.append(job_id)
        assert seen[0] != seen[1], f"both runs read job {seen[0]}"
        status, first = server.json("GET", f"/v1/jobs/{seen[0]}")
        assert status == 200 and first["scenario"]["ice"]["concentration"] == 0.6, first
    finally:
        assert server.stop() == 0
    print("ok: the README's curl lines follow jobs", " and ".join(seen))


if __name__ == "__main__":
    main()
