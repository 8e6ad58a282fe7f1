#!/usr/bin/env python3
"""The web page (clients/web/index.html, served at "/") in a real browser.

    python3 tests/clients/test_web_page.py path/to/icedem path/to/chromium

Starts `icedem serve` on a free loopback port, runs one small job to the end through
the HTTP API, then loads the page in headless Chromium and checks the DOM the page's
script built: the job list, the job's title, summary tables, the plotted series (one
SVG path per default channel, with as many points as samples) and the frames. Also
checks that every API path the script calls exists in the OpenAPI document, and the
page's view of a job that does not exist. Plain unittest; exits non-zero on failure.
"""

import json
import os
import re
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import test_python_client as harness  # noqa: E402  (its Server class)

CHROMIUM = None
SMALL = {"type": "moored", "duration_s": 60,
         "ice": {"concentration": 0.5, "field_length_m": 300, "field_width_m": 300},
         "output": {"interval_s": 1.0, "frames": 3}}


def get(url):
    with urllib.request.urlopen(url, timeout=30) as r:
        return r.status, r.headers.get("Content-Type"), r.read().decode("utf-8")


def post_json(url, doc):
    req = urllib.request.Request(url, data=json.dumps(doc).encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as r:
        return json.loads(r.read())


class WebPageTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="icedem-web-")
        cls.server = harness.Server(cls.tmp.name)
        cls.server.start()
        cls.url = cls.server.url
        job = post_json(cls.url + "/v1/jobs", SMALL)
        cls.job_id = job["id"]
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            _, _, body = get(cls.url + "/v1/jobs/" + cls.job_id)
            cls.job = json.loads(body)
            if cls.job["status"] in ("successful", "failed"):
                break
            time.sleep(0.1)
        assert cls.job["status"] == "successful", cls.job

    @classmethod
    def tearDownClass(cls):
        code = cls.server.stop()
        cls.tmp.cleanup()
        assert code == 0, "icedem serve exited %s" % code

    def dom(self, fragment):
        """The DOM after the page's script ran (virtual time lets its fetches finish)."""
        profile = os.path.join(self.tmp.name, "chromium-profile")
        out = subprocess.run(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--user-data-dir=" + profile, "--virtual-time-budget=15000", "--dump-dom",
             self.url + "/#" + fragment],
            capture_output=True, text=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr[-2000:])
        return out.stdout

    def test_page_is_served_as_html_and_calls_only_documented_paths(self):
        status, ctype, page = get(self.url + "/")
        self.assertEqual(status, 200)
        self.assertEqual(ctype, "text/html; charset=utf-8")
        with open(os.path.join(ROOT, "clients", "web", "index.html"), encoding="utf-8") as f:
            self.assertEqual(page, f.read())  # the embedded copy is the file, byte for byte
        _, _, doc = get(self.url + "/v1/openapi.json")
        paths = list(json.loads(doc)["paths"])
        # Every path piece the script writes ("/v1/jobs/", then an id, then "/summary")
        # must be part of a documented path.
        script = page[page.index("<script>"):]
        pieces = set(re.findall(r'"(/[A-Za-z0-9_./-]*)', script))
        self.assertTrue({"/v1/jobs", "/v1/jobs/", "/summary", "/series", "/frames/"} <= pieces, pieces)
        # Compared with every {parameter} and every number written as 1.
        instances = [re.sub(r"\{[^}]+\}", "1", p) for p in paths]
        for piece in pieces:
            self.assertTrue(any(re.sub(r"[0-9]+", "1", piece) in p for p in instances),
                            "the page calls %s, which no documented path has" % piece)

    def test_a_finished_job_shows_its_summary_series_and_frames(self):
        dom = self.dom("job=" + self.job_id)
        self.assertIn('<h2 id="job-title">Job %s: moored (successful)</h2>' % self.job_id, dom)
        self.assertRegex(dom, r'<tr data-id="%s" class="selected">' % self.job_id)
        # Summary: one table per object, with the values of the summary itself.
        _, _, body = get(self.url + "/v1/jobs/%s/summary" % self.job_id)
        summary = json.loads(body)
        for table in ("ice_load", "mooring_load", "offset", "numerics"):
            self.assertIn(">%s</caption>" % table, dom)
        self.assertIn(">%d</td>" % summary["numerics"]["steps"], dom)
        # Series: the default channels, each a path through every sample.
        _, _, body = get(self.url + "/v1/jobs/%s/series" % self.job_id)
        samples = json.loads(body)["samples"]
        self.assertGreater(samples, 10)
        for channel in ("ice_global_n", "mooring_global_n"):
            m = re.search(r'<path d="([^"]*)"[^>]*data-channel="%s"' % channel, dom)
            self.assertIsNotNone(m, channel)
            points = re.findall(r"[ML]", m.group(1))
            self.assertEqual(len(points), samples, channel)
        self.assertIn('href="/v1/jobs/%s/series?format=csv"' % self.job_id, dom)
        # Frames: a slider over output.frames and the first frame's image.
        self.assertIn('max="2"', dom)
        self.assertIn('src="/v1/jobs/%s/frames/0.svg"' % self.job_id, dom)

    def test_an_unknown_job_shows_the_problem(self):
        dom = self.dom("job=999")
        self.assertIn('<div class="problem"><strong>Not found</strong>', dom)
        self.assertIn("(404)", dom)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: test_web_page.py path/to/icedem path/to/chromium")
    harness.ICEDEM = os.path.abspath(sys.argv[1])
    CHROMIUM = sys.argv[2]
    result = unittest.main(argv=[sys.argv[0], "-v"], exit=False).result
    sys.exit(0 if result.wasSuccessful() else 1)
