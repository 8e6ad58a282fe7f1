#!/usr/bin/env python3
"""The web page (clients/web/index.html, served at "/") in a real browser.

    python3 tests/clients/test_web_page.py path/to/icedem path/to/chromium

Starts `icedem serve` on a free loopback port, runs one small job to the end through
the HTTP API, then loads the page in headless Chromium and checks the DOM the page's
script built: the job list, the job's title, summary tables, the plotted series (one
SVG path per default channel, with as many points as samples) and the frames. Then
drives the page over the DevTools protocol: submits a typed scenario by clicking
(and finds it run, with that scenario), shows a 422's field paths and a JSON syntax
error, shows a running job's ETA and cancels it with its button; submits a small
study from the study form (first refused, at its paths) and checks its table against
the seeds' maxima, its plot, the studies list and its jobs' rows; checks the page's
number, load and duration formatters against hand-written values and the plot's tick
labels (round numbers) and axis titles. Also checks that every API path the script
calls exists in the OpenAPI document, and the page's view of a job that does not
exist. Plain unittest; exits non-zero on failure. With ICEDEM_WEB_SCREENSHOTS=DIR, the
job and study views are saved there as PNGs.
"""

import base64
import json
import math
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


def parse_load(text):
    """'129 kN' -> 129000.0; refuses a number without a unit."""
    m = re.fullmatch(r"(-?[0-9.]+(?:e[-+]?[0-9]+)?) (N|kN|MN)", text)
    assert m, "not a load with its unit: %r" % text
    return float(m.group(1)) * {"N": 1.0, "kN": 1e3, "MN": 1e6}[m.group(2)]


def screenshot(browser, name):
    """With ICEDEM_WEB_SCREENSHOTS=DIR, the page as a PNG there (to look at)."""
    out = os.environ.get("ICEDEM_WEB_SCREENSHOTS")
    if not out:
        return
    os.makedirs(out, exist_ok=True)
    browser.command("Emulation.setDeviceMetricsOverride",
                    {"width": 1400, "height": 1600, "deviceScaleFactor": 1, "mobile": False})
    data = browser.command("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True})["data"]
    with open(os.path.join(out, name + ".png"), "wb") as f:
        f.write(base64.b64decode(data))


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
            # Running, its row shows the time left (from its progress and the time since
            # it started).
            row = "document.querySelector('#jobs tr[data-id=\"%s\"]').textContent" % long_job["id"]
            deadline = time.monotonic() + 30
            text = ""
            while time.monotonic() < deadline and "ETA" not in text:
                browser.eval("refreshJobs().then(() => true)")
                text = browser.eval(row)
                time.sleep(0.3)
            self.assertRegex(text, r"running.*ETA [0-9]+ (s|min|h|d)")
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

    def test_numbers_loads_and_plot_ticks_read_as_an_engineer_expects(self):
        """The page's formatters (evaluated in the page) against hand-written values, and
        the job view as drawn: summary loads in kN or MN within their rounding of the
        summary, round-number ticks with the unit in the axis title, the legend clear of
        the data."""
        browser = Browser(os.path.join(self.tmp.name, "chromium-format"))
        try:
            browser.open(self.url + "/#job=" + self.job_id)
            browser.wait_for("typeof formatLoad === 'function'", 15)
            ev = lambda expr: browser.eval(expr)  # noqa: E731
            # Significant zeros stay (the old formatter wrote 12948 and 29671).
            self.assertEqual(ev("formatNumber(129480.4)"), "129480")
            self.assertEqual(ev("formatNumber(296710.2)"), "296710")
            self.assertEqual(ev("formatNumber(100.25)"), "100.25")
            self.assertEqual(ev("formatNumber(0.0618593)"), "0.0618593")
            self.assertEqual(ev("formatNumber(129480)"), "129480")
            # Loads: kN below 1 MN, MN from there, three significant digits.
            self.assertEqual(ev("formatLoad(129480)"), "129 kN")
            self.assertEqual(ev("formatLoad(296710)"), "297 kN")
            self.assertEqual(ev("formatLoad(1200000)"), "1.20 MN")
            self.assertEqual(ev("formatLoad(999700)"), "1.00 MN")  # rounds into MN
            self.assertEqual(ev("formatLoad(350)"), "350 N")
            # A running job a quarter done after 30 s has 90 s to go.
            self.assertAlmostEqual(ev("etaSeconds({status: 'running', progress: 0.25, "
                                      "started: '2026-01-01T00:00:00Z'}, "
                                      "Date.parse('2026-01-01T00:00:30Z'))"),
                                   90.0, places=9)
            self.assertEqual(ev("formatDuration(90)"), "1 min 30 s")
            self.assertEqual(ev("formatDuration(7500)"), "2 h 05 min")
            # Ticks of awkward ranges are round numbers covering the range.
            for lo, hi in ((0, 296708.6), (0, 0.0618593), (-3.2, 17.0), (0.3, 0.6)):
                labels = ev("niceTicks(%r, %r).ticks.map(t => t.label)" % (lo, hi))
                self.assert_round_ticks(labels, lo, hi)

            # The summary as drawn: each load in kN or MN, equal to the summary's value
            # to its three significant digits.
            browser.wait_for("document.querySelectorAll('#plot text[data-tick]').length > 0")
            _, _, body = get(self.url + "/v1/jobs/%s/summary" % self.job_id)
            summary = json.loads(body)
            cells = browser.eval(
                "Object.fromEntries([...document.querySelectorAll('.summary table')].flatMap(t => "
                "[...t.rows].map(r => [t.caption.textContent + '.' + r.cells[0].textContent,"
                " r.cells[1].textContent])))")
            for key in ("max_n", "mean_n", "p99_n"):
                shown = cells["ice_load." + key]
                self.assertAlmostEqual(parse_load(shown), summary["ice_load"][key],
                                       delta=5e-3 * abs(summary["ice_load"][key]) + 1e-9, msg=shown)
            self.assertEqual(cells["numerics.steps"], str(summary["numerics"]["steps"]))

            # The series plot: round ticks on both axes, spanning the samples; the y axis
            # in kN or MN (these loads are tens to hundreds of kN), the legend above the
            # plot area.
            _, _, body = get(self.url + "/v1/jobs/%s/series" % self.job_id)
            series = json.loads(body)
            drawn = browser.eval(
                "(s => ({x: [...s.querySelectorAll('text[data-tick=x]')].map(t => t.textContent),"
                " y: [...s.querySelectorAll('text[data-tick=y]')].map(t => t.textContent),"
                " xtitle: s.querySelector('text[data-axis=x]').textContent,"
                " ytitle: s.querySelector('text[data-axis=y]').textContent,"
                " top: Number(s.querySelector('rect').getAttribute('y')),"
                " legend: [...s.querySelectorAll('text[data-legend]')]"
                ".map(t => Number(t.getAttribute('y')))}))"
                "(document.querySelector('#plot svg'))")
            t = [v for v in series["data"]["t_s"] if v is not None]
            self.assert_round_ticks(drawn["x"], min(t), max(t))
            self.assertEqual(drawn["xtitle"], "time [s]")
            m = re.fullmatch(r"force \[(kN|MN)\]", drawn["ytitle"])
            self.assertIsNotNone(m, drawn["ytitle"])
            scale = {"kN": 1e3, "MN": 1e6}[m.group(1)]
            loads = [v for c in ("ice_global_n", "mooring_global_n")
                     for v in series["data"][c] if v is not None]
            # (a load axis starts at zero)
            self.assert_round_ticks(drawn["y"], min(0.0, min(loads)) / scale, max(loads) / scale)
            self.assertEqual(len(drawn["legend"]), 2)
            self.assertTrue(all(y < drawn["top"] for y in drawn["legend"]), drawn)
            screenshot(browser, "job-view")
        finally:
            browser.close()

    def assert_round_ticks(self, labels, lo, hi):
        """Tick labels are evenly spaced by 1, 2, 2.5 or 5 times a power of ten, written
        with no more decimals than that step needs, and cover [lo, hi]."""
        self.assertGreaterEqual(len(labels), 3, labels)
        values = [float(v) for v in labels]
        step = values[1] - values[0]
        self.assertGreater(step, 0, labels)
        for a, b in zip(values, values[1:]):
            self.assertAlmostEqual(b - a, step, delta=1e-9 * abs(step), msg=labels)
        mantissa = step / 10 ** math.floor(math.log10(step) + 1e-12)
        self.assertTrue(any(abs(mantissa - m) < 1e-9 for m in (1, 2, 2.5, 5)), (labels, mantissa))
        for label, value in zip(labels, values):
            self.assertAlmostEqual(value / step, round(value / step), delta=1e-6, msg=labels)
            decimals = len(label.split(".")[1]) if "." in label else 0
            self.assertLessEqual(decimals, max(0, -math.floor(math.log10(step) + 1e-12)) + 1, labels)
        self.assertLessEqual(values[0], lo + 1e-12 * abs(lo))
        self.assertGreaterEqual(values[-1], hi - 1e-12 * abs(hi))
        self.assertGreater(values[0], lo - step)  # no empty step at either end
        self.assertLess(values[-1], hi + step)

    def test_a_study_submitted_from_the_form(self):
        """The study form, the study view (its table against the results, its plot),
        the studies list and the job list's description of the study's jobs."""
        browser = Browser(os.path.join(self.tmp.name, "chromium-study"))
        try:
            browser.open(self.url + "/")
            options = browser.wait_for(
                "(o => o.length > 3 && o)"
                "([...document.querySelectorAll('#study-start option')].map(o => o.value))")
            # The study presets come from the OpenAPI document.
            _, _, doc = get(self.url + "/v1/openapi.json")
            presets = json.loads(doc)["components"]["schemas"]["StudyRequest"]["properties"]["preset"]["enum"]
            self.assertTrue({"study:" + p for p in presets} <= set(options), options)
            self.assertIn("job:kulluk", options)

            def fill(start, base, axes, seeds, name="", tags=""):
                browser.eval(
                    "(() => { const f = %s; $('study-start').value = f.start; $('study-base').value = f.base;"
                    " $('study-axes').tBodies[0].replaceChildren();"
                    " for (const [p, v] of f.axes) addAxisRow(p, v);"
                    " $('study-seeds').value = f.seeds; $('study-name').value = f.name;"
                    " $('study-tags').value = f.tags;"
                    " $('study-result').replaceChildren(); $('study-submit').click(); return true; })()"
                    % json.dumps({"start": start, "base": base, "axes": axes, "seeds": seeds,
                                  "name": name, "tags": tags}))

            # Refused: a pointer that names no field and a concentration out of range,
            # each shown at its path and marked on its input.
            fill("job:kulluk", '{"duration_s": 30}',
                 [["/ice/colour", "1, 2"], ["/ice/concentration", "0.5, 1.5"]], "2")
            problem = browser.wait_for(
                "(e => e && e.textContent)(document.querySelector('#study-result .problem'))")
            self.assertIn("/axes/0/path", problem)
            self.assertIn("/axes/1/values/1", problem)
            self.assertTrue(browser.eval(
                "[...$('study-axes').tBodies[0].rows].map(r => r.querySelector('.invalid') !== null)"
                ".every(x => x)"))

            base = {"duration_s": 30, "ice": {"field_length_m": 400, "field_width_m": 400}}
            fill("job:kulluk", json.dumps(base), [["/ice/concentration", "0.6, 0.8"]], "2",
                 "web sweep", "web, small")
            hash_ = browser.wait_for("location.hash.startsWith('#study=') && location.hash")
            study_id = hash_.split("=", 1)[1]
            _, _, body = get(self.url + "/v1/studies/" + study_id)
            study = json.loads(body)
            definition = study["definition"]
            self.assertEqual(study["jobs"], 4)
            self.assertEqual(study["name"], "web sweep")
            self.assertEqual(study["tags"], ["web", "small"])
            self.assertEqual(definition["points"], [{"/ice/concentration": 0.6}, {"/ice/concentration": 0.8}])
            self.assertEqual(definition["seeds"], [1, 2])
            self.assertEqual(definition["base"]["duration_s"], 30)
            self.assertEqual(definition["base"]["preset"], "kulluk")

            browser.wait_for("$('study-title').textContent.includes('(successful)')", 120)
            # The table: a row per point with its value, and the ice load's statistics
            # equal to those of the seeds' maxima (computed here) to three digits.
            browser.wait_for("$('study-table') && $('study-table').tBodies[0].rows.length == 2")
            _, _, body = get(self.url + "/v1/studies/%s/results" % study_id)
            results = json.loads(body)
            table = browser.eval(
                "(t => ({head: [...t.tHead.rows[0].cells].map(c => c.textContent),"
                " rows: [...t.tBodies[0].rows].map(r => Object.fromEntries([...r.cells].map(c =>"
                " [c.dataset.field ||"
                " (c.dataset.channel ? c.dataset.channel + '.' + c.dataset.stat : 'runs'),"
                " c.textContent])))}))($('study-table'))")
            unit = [h for h in table["head"] if h.startswith("ice_load_n")]
            self.assertEqual(len(unit), 1, table["head"])
            m = re.fullmatch(r"ice_load_n \[(N|kN|MN)\]", unit[0])
            self.assertIsNotNone(m, unit)
            scale = {"N": 1.0, "kN": 1e3, "MN": 1e6}[m.group(1)]
            for shown, row, conc in zip(table["rows"], results["rows"], ("0.6", "0.8")):
                self.assertEqual(shown["/ice/concentration"], conc)
                self.assertEqual(shown["runs"], "2")
                maxima = row["maxima"]["ice_load_n"]
                self.assertEqual(len(maxima), 2)
                self.assertGreater(min(maxima), 0.0)  # the ice reaches the floater in 30 s
                expected = {"mean": sum(maxima) / 2, "min": min(maxima), "max": max(maxima)}
                for stat, value in expected.items():
                    self.assertAlmostEqual(float(shown["ice_load_n." + stat]) * scale, value,
                                           delta=5e-3 * value, msg=(stat, shown))
                level = row["stats"]["ice_load_n"]["return_level"]
                if level is None:
                    self.assertEqual(shown["ice_load_n.return_level"], "")
                else:  # above the largest maximum: the exposure is 360 runs
                    self.assertGreater(level, max(maxima))
                    self.assertAlmostEqual(float(shown["ice_load_n.return_level"]) * scale, level,
                                           delta=5e-3 * level)
            # The plot: the service's SVG of the first varied field, loaded.
            src = browser.wait_for("(i => i && i.complete && i.naturalWidth > 0 && i.dataset.src)"
                                   "(document.getElementById('study-plot'))", 30)
            self.assertEqual(src, "/v1/studies/%s/plot.svg?x=%%2Fice%%2Fconcentration&y=ice_load_n"
                             % study_id)
            # The studies list.
            browser.eval("refreshStudies().then(() => true)")
            row = browser.eval("document.querySelector('#studies tr[data-id=\"%s\"]').textContent" % study_id)
            for text in ("web sweep", "successful", "4 of 4 done"):
                self.assertIn(text, row)
            # The job list says what each of the study's jobs is: its name, preset and
            # its point's value.
            _, _, body = get(self.url + "/v1/jobs?study=" + study_id)
            jobs = json.loads(body)["jobs"]
            self.assertEqual(len(jobs), 4)
            browser.eval("refreshJobs().then(() => true)")
            for job in jobs:
                value = definition["points"][job["study_point"]]["/ice/concentration"]
                text = browser.wait_for(
                    "(r => r && r.textContent.includes('kulluk (moored)') && r.textContent)"
                    "(document.querySelector('#jobs tr[data-id=\"%s\"]'))" % job["id"])
                self.assertIn("web sweep", text)
                self.assertIn("study " + study_id, text)
                self.assertIn("ice/concentration = %s" % value, text)
            screenshot(browser, "study-view")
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
