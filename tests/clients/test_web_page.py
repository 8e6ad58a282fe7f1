#!/usr/bin/env python3
"""The web page (clients/web/index.html, served at "/") in a real browser.

    python3 tests/clients/test_web_page.py path/to/icedem path/to/chromium

Starts `icedem serve` on a free loopback port, runs one small job to the end through
the HTTP API, then loads the page in headless Chromium and checks the DOM the page's
script built: the job list, the job's title, summary tables, the plotted series (one
SVG path per default channel, with as many points as samples) and the frames. Then
drives the page over the DevTools protocol: submits a typed scenario by clicking
(and finds it run, with that scenario), shows a 422's field paths and a JSON syntax
error, and cancels a long job with its button. Also checks that every API path the
script calls exists in the OpenAPI document, and the page's view of a job that does
not exist. Plain unittest; exits non-zero on failure.
"""

import json
import os
import re
import select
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


class Browser:
    """Headless Chromium driven over the DevTools protocol on a pipe
    (--remote-debugging-pipe: JSON messages separated by NUL bytes, commands on the
    child's fd 3, answers and events on its fd 4), so that the test can click."""

    def __init__(self, profile_dir):
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def wire():  # in the child: the pipe ends become fds 3 and 4
            # Copied above 10 first, so that neither end can be overwritten by the
            # other's dup2 (either may itself be fd 3 or 4); dup2 makes them inheritable.
            import fcntl
            read_end = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
            write_end = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(read_end, 3)
            os.dup2(write_end, 4)

        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
             "--remote-debugging-pipe", "--user-data-dir=" + profile_dir, "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, close_fds=False,
            preexec_fn=wire)
        os.close(to_child_r)
        os.close(from_child_w)
        self._buffer = b""
        self._next_id = 0
        self.session = None

    def command(self, method, params=None, session=True, timeout_s=30):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self._to_child, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            while b"\0" not in self._buffer:
                ready, _, _ = select.select([self._from_child], [], [],
                                            max(0.0, deadline - time.monotonic()))
                if not ready:
                    raise TimeoutError(method)
                chunk = os.read(self._from_child, 1 << 16)
                if not chunk:
                    raise RuntimeError("chromium closed its DevTools pipe")
                self._buffer += chunk
            raw, self._buffer = self._buffer.split(b"\0", 1)
            answer = json.loads(raw)
            if answer.get("id") == self._next_id:  # events and other answers are skipped
                if "error" in answer:
                    raise RuntimeError("%s: %s" % (method, answer["error"]))
                return answer["result"]
        raise TimeoutError(method)

    def open(self, url):
        target = self.command("Target.createTarget", {"url": url}, session=False)["targetId"]
        self.session = self.command("Target.attachToTarget",
                                    {"targetId": target, "flatten": True}, session=False)["sessionId"]

    def eval(self, expression):
        result = self.command("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                   "awaitPromise": True})
        if "exceptionDetails" in result:
            raise RuntimeError("%s: %s" % (expression, result["exceptionDetails"]))
        return result["result"].get("value")

    def wait_for(self, expression, timeout_s=60):
        """Polls a JavaScript expression until it is truthy (an exception counts as not
        yet: the page may still be loading); returns its value."""
        deadline = time.monotonic() + timeout_s
        last_error = None
        while time.monotonic() < deadline:
            try:
                value = self.eval(expression)
                if value:
                    return value
            except RuntimeError as e:
                last_error = e
            time.sleep(0.1)
        raise TimeoutError("%s (last error: %s)" % (expression, last_error))

    def close(self):
        try:
            self.command("Browser.close", session=False, timeout_s=10)
        except (RuntimeError, TimeoutError, OSError):
            pass
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._to_child)
        os.close(self._from_child)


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

    def test_submit_errors_and_cancel_by_clicking(self):
        browser = Browser(os.path.join(self.tmp.name, "chromium-driven"))
        try:
            browser.open(self.url + "/")
            # The editor starts with the first preset, resolved.
            text = browser.wait_for("document.getElementById('scenario').value")
            self.assertEqual(json.loads(text)["preset"], "kulluk")
            # Submit a scenario typed into the editor: the page opens the new job and
            # shows it successful, and the service has exactly that scenario.
            typed = dict(SMALL, seed=7)
            browser.eval("document.getElementById('scenario').value = %s; "
                         "document.getElementById('submit').click(); true" % json.dumps(json.dumps(typed)))
            title = browser.wait_for(
                "(t => t.includes('(successful)') && t)(document.getElementById('job-title').textContent)")
            job_id = re.match(r"Job (\d+):", title).group(1)
            self.assertEqual(browser.eval("location.hash"), "#job=" + job_id)
            _, _, body = get(self.url + "/v1/jobs/" + job_id)
            self.assertEqual(json.loads(body)["scenario"]["seed"], 7)
            browser.wait_for("document.querySelectorAll('#plot path').length == 2")
            # An invalid scenario: the problem, with every field's JSON Pointer.
            browser.eval("document.getElementById('scenario').value = "
                         "'{\"type\": \"moored\", \"bogus\": 1, \"ice\": {\"concentration\": 2}}'; "
                         "document.getElementById('submit').click(); true")
            problem = browser.wait_for(
                "(e => e && e.textContent)(document.querySelector('#submit-result .problem'))")
            self.assertIn("Invalid scenario", problem)
            self.assertIn("/bogus", problem)
            self.assertIn("/ice/concentration", problem)
            # Not JSON at all is caught in the page, before any request.
            browser.eval("document.getElementById('scenario').value = '{oops'; "
                         "document.getElementById('submit').click(); true")
            self.assertIn("Not JSON", browser.wait_for(
                "(e => e && e.textContent)(document.querySelector('#submit-result .problem'))"))
            # A long job, cancelled with its button in the list.
            long_job = post_json(self.url + "/v1/jobs", {"type": "moored", "duration_s": 900000})
            browser.eval("refreshJobs().then(() => true)")
            browser.eval("document.querySelector('tr[data-id=\"%s\"] button').click(); true" % long_job["id"])
            deadline = time.monotonic() + 30
            status = None
            while time.monotonic() < deadline:
                _, _, body = get(self.url + "/v1/jobs/" + long_job["id"])
                status = json.loads(body)["status"]
                if status == "dismissed":
                    break
                time.sleep(0.1)
            self.assertEqual(status, "dismissed")
            browser.wait_for("(r => r && r.textContent.includes('dismissed'))"
                             "(document.querySelector('tr[data-id=\"%s\"]'))" % long_job["id"])
        finally:
            browser.close()

    def test_an_unknown_job_shows_the_problem(self):
        dom = self.dom("job=999")
        self.assertIn('<div class="problem"><strong>Not found</strong>', dom)
        self.assertIn("(404)", dom)


class WebPageTokenTest(unittest.TestCase):
    """A server with --tokens: the page asks for a token on 401, then sends it (from
    sessionStorage, never in the URL) on every call, frames included."""

    def test_token_field(self):
        with tempfile.TemporaryDirectory(prefix="icedem-web-token-") as tmp:
            token, entry = harness.new_token("web")
            tokens = os.path.join(tmp, "tokens.json")
            with open(tokens, "w") as f:
                json.dump({"tokens": [entry]}, f)
            server = harness.Server(tmp, ["--tokens", tokens])
            server.start()
            browser = Browser(os.path.join(tmp, "chromium"))
            try:
                req = urllib.request.Request(
                    server.url + "/v1/jobs", data=json.dumps(SMALL).encode(), method="POST",
                    headers={"Content-Type": "application/json", "Authorization": "Bearer " + token})
                with urllib.request.urlopen(req, timeout=30) as r:
                    job_id = json.loads(r.read())["id"]
                browser.open(server.url + "/")
                self.assertIn("needs a token", browser.wait_for(
                    "document.getElementById('token-message').textContent"))
                browser.eval("document.getElementById('token').value = %s; "
                             "document.getElementById('token-use').click(); true" % json.dumps(token))
                browser.wait_for("document.querySelector('tr[data-id=\"%s\"]') !== null" % job_id)
                self.assertEqual(browser.eval("sessionStorage.getItem('icedem.token')"), token)
                self.assertEqual(browser.eval("document.getElementById('token-message').textContent"), "")
                # The job view, with its frame fetched through the token (a blob: URL).
                browser.eval("location.hash = 'job=%s'; true" % job_id)
                browser.wait_for("(t => t.includes('(successful)'))"
                                 "(document.getElementById('job-title').textContent)", 60)
                self.assertTrue(browser.wait_for(
                    "(i => i && i.src.startsWith('blob:'))(document.querySelector('#frame img'))"))
                # ... and the image really shows: the page's Content-Security-Policy lets
                # a blob: image load (a blocked one stays at naturalWidth 0).
                self.assertTrue(browser.wait_for(
                    "(i => i.complete && i.naturalWidth > 0)(document.querySelector('#frame img'))", 30))
                self.assertNotIn(token, browser.eval("location.href"))
                # A wrong token: the page says it was refused.
                browser.eval("document.getElementById('token').value = 'nope'; "
                             "document.getElementById('token-use').click(); true")
                self.assertIn("refused", browser.wait_for(
                    "document.getElementById('token-message').textContent"))
            finally:
                browser.close()
                self.assertEqual(server.stop(), 0)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit("usage: test_web_page.py path/to/icedem path/to/chromium")
    harness.ICEDEM = os.path.abspath(sys.argv[1])
    CHROMIUM = sys.argv[2]
    result = unittest.main(argv=[sys.argv[0], "-v"], exit=False).result
    sys.exit(0 if result.wasSuccessful() else 1)
