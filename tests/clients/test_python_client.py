#!/usr/bin/env python3
"""End-to-end test of the clients against the real `icedem serve`.

    python3 tests/clients/test_python_client.py path/to/icedem

Starts the server on a loopback port of its choosing with a temporary SQLite file
and drives it with clients/python/icedem_client.py: submit, wait, summary, series
(JSON and CSV), a 422 with its errors[], idempotent replay, paging, cancelling a long
job; runs clients/curl/submit-and-wait.sh once; then stops the server with SIGTERM
and checks it exits 0. Plain unittest (no pytest); exits non-zero on failure.
"""

import json
import os
import random
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))
sys.path.insert(0, os.path.join(ROOT, "tests", "cli"))
from icedem_client import Client, IcedemError, JobFailed  # noqa: E402
import icedem_server  # noqa: E402

ICEDEM = None  # the executable, from argv
SMALL = {"type": "moored", "duration_s": 60,
         "ice": {"concentration": 0.5, "field_length_m": 300, "field_width_m": 300},
         "output": {"interval_s": 1.0, "frames": 2}}
# The full Kulluk field for 10 days of drift: hours of work, cancelled long before.
LONG = {"type": "moored", "duration_s": 900000}


def schema_mismatches(doc, ref, value, where=""):
    """Where `value` leaves the OpenAPI schema at `ref`: unknown object keys, wrong JSON
    types, enum values and numeric ranges (a small subset of JSON Schema, enough for
    the scenario; no dependency beyond the standard library)."""
    schema = {"$ref": ref} if isinstance(ref, str) else ref
    while "$ref" in schema:
        node = doc
        for part in schema["$ref"].lstrip("#/").split("/"):
            node = node[part]
        schema = node
    if "oneOf" in schema:
        mapping = schema.get("discriminator", {}).get("mapping", {})
        key = schema.get("discriminator", {}).get("propertyName")
        if key and isinstance(value, dict) and value.get(key) in mapping:
            return schema_mismatches(doc, mapping[value[key]], value, where)
        return ["%s: matches no alternative" % where]
    out = []
    for sub in schema.get("allOf", []):
        out += schema_mismatches(doc, sub, value, where)
    if value is None:
        return out if schema.get("nullable") or "allOf" in schema else out + ["%s: null" % where]
    kind = schema.get("type")
    types = {"object": dict, "array": list, "string": str, "boolean": bool,
             "integer": int, "number": (int, float)}
    if kind and (not isinstance(value, types[kind]) or (kind != "boolean" and isinstance(value, bool))):
        return out + ["%s: not %s" % (where, kind)]
    if "enum" in schema and value not in schema["enum"]:
        out.append("%s: %r not in %s" % (where, value, schema["enum"]))
    if kind in ("number", "integer"):
        lo, hi = schema.get("minimum"), schema.get("maximum")
        if lo is not None and (value < lo or (schema.get("exclusiveMinimum") and value == lo)):
            out.append("%s: %r below the minimum" % (where, value))
        if hi is not None and (value > hi or (schema.get("exclusiveMaximum") and value == hi)):
            out.append("%s: %r above the maximum" % (where, value))
    if kind == "object":
        props = schema.get("properties", {})
        for k, v in value.items():
            if k in props:
                out += schema_mismatches(doc, props[k], v, where + "/" + k)
            elif schema.get("additionalProperties") is False:
                out.append("%s/%s: not in the schema" % (where, k))
    if kind == "array" and "items" in schema:
        for n, v in enumerate(value):
            out += schema_mismatches(doc, schema["items"], v, "%s/%d" % (where, n))
    return out


def Server(workdir, extra_args=()):
    """`icedem serve` with its store in `workdir`, two workers and its access log (to
    show in a failure); start() starts it (test_web_page.py uses it too)."""
    return icedem_server.Server(ICEDEM, os.path.join(workdir, "jobs.db"), extra_args,
                                workers=2, quiet=False)


def new_token(name, *args):
    """(token, file entry) from `icedem token new`."""
    return icedem_server.new_token(ICEDEM, name, *args)


class ClientTest(unittest.TestCase):
    server = None
    client = None

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.server = Server(cls.tmp.name)
        cls.server.start()
        cls.client = Client(cls.server.url, timeout=30)

    @classmethod
    def tearDownClass(cls):
        cls.server.kill9()
        cls.tmp.cleanup()

    def test_1_submit_wait_summary_series(self):
        c = self.client
        self.assertEqual(c.health()["status"], "ok")
        job = c.submit(SMALL)
        self.assertIn(job["status"], ("accepted", "running", "successful"))
        self.assertTrue(job["id"].isdigit())
        self.assertEqual(job["scenario"]["floater"]["mass_kg"], 2.8e7)  # resolved defaults
        seen = []
        done = c.wait(job["id"], progress=lambda j: seen.append(j["status"]), timeout=30, poll_s=0.1)
        self.assertEqual(done["status"], "successful")
        self.assertEqual(seen[-1], "successful")
        self.assertEqual(done["progress"], 1.0)
        self.assertIn("summary", {l["rel"] for l in done["links"]})

        summary = c.summary(job["id"])
        self.assertEqual(schema_mismatches(c.openapi(), "#/components/schemas/Summary", summary), [])
        for key in ("ice_load", "mooring_load"):
            self.assertIn(key, summary)
            self.assertGreater(summary[key]["max_n"], 0.0)
            self.assertGreaterEqual(summary[key]["max_n"], summary[key]["p99_n"])
        self.assertNotIn("tow_load", summary)

        cols = c.series(job["id"])
        self.assertEqual(list(cols)[:2], ["t_s", "ice_fx_n"])
        lengths = {len(v) for v in cols.values()}
        self.assertEqual(len(lengths), 1, lengths)
        n = lengths.pop()
        self.assertGreaterEqual(n, 59)
        t = cols["t_s"]
        self.assertTrue(all(b > a for a, b in zip(t, t[1:])), "t_s must increase")

        part = c.series(job["id"], channels=["t_s", "mooring_global_n"], from_s=10, to_s=30, every=2)
        self.assertEqual(list(part), ["t_s", "mooring_global_n"])
        self.assertTrue(all(10 <= x <= 30 for x in part["t_s"]))
        self.assertEqual(len(part["t_s"]), len(part["mooring_global_n"]))
        self.assertLess(len(part["t_s"]), 12)

        csv = c.series_csv(job["id"], channels=["t_s", "ice_global_n"], to_s=5)
        lines = csv.strip().split("\n")
        self.assertEqual(lines[0], "t_s,ice_global_n")
        self.assertEqual(float(lines[1].split(",")[0]), t[0])

        self.assertTrue(c.frame_svg(job["id"], 1).startswith("<svg"))
        with self.assertRaises(IcedemError) as e:
            c.frame_svg(job["id"], 2)
        self.assertEqual(e.exception.status, 404)

        with self.assertRaises(IcedemError) as e:
            c.series(job["id"], channels=["nope"], every=0)
        self.assertEqual(e.exception.slug, "invalid-query")
        self.assertEqual({x["path"] for x in e.exception.errors}, {"channels", "every"})

    def test_2_invalid_scenario(self):
        with self.assertRaises(IcedemError) as e:
            self.client.submit({"type": "moored", "ice": {"concentration": 2}, "bogus": 1,
                                "mooring": {"catenary": {"count": 2}}})
        err = e.exception
        self.assertEqual(err.status, 422)
        self.assertEqual(err.type, "/problems/invalid-scenario")
        self.assertEqual({x["path"] for x in err.errors},
                         {"/ice/concentration", "/bogus", "/mooring/catenary/count"})
        self.assertIn("/ice/concentration", str(err))
        with self.assertRaises(IcedemError) as e:
            self.client.submit("{not json")
        self.assertEqual((e.exception.status, e.exception.slug), (400, "malformed-json"))
        with self.assertRaises(IcedemError) as e:
            self.client.job(999999)
        self.assertEqual((e.exception.status, e.exception.slug), (404, "not-found"))

    def test_3_idempotency_and_paging(self):
        c = self.client
        key = "test-%d" % random.randrange(1 << 30)
        first = c.submit(SMALL, idempotency_key=key)
        again = c.submit(dict(SMALL), idempotency_key=key)
        self.assertEqual(again["id"], first["id"])
        self.assertTrue(again.get("replayed"))
        self.assertNotIn("replayed", first)
        with self.assertRaises(IcedemError) as e:
            c.submit(dict(SMALL, seed=2), idempotency_key=key)
        self.assertEqual((e.exception.status, e.exception.slug), (422, "idempotency-key-reused"))
        c.wait(first["id"], timeout=30, poll_s=0.1)

        ids = [j["id"] for j in c.jobs(limit=1)]
        self.assertIn(first["id"], ids)
        self.assertEqual(ids, sorted(ids, key=int, reverse=True))
        self.assertEqual(len(ids), len(set(ids)))
        self.assertEqual(ids, [j["id"] for j in c.jobs(limit=1000)])
        self.assertTrue(all(j["status"] == "successful" for j in c.jobs(status="successful")))

    def test_4_cancel_long_job(self):
        c = self.client
        job = c.submit(LONG)
        deadline = time.monotonic() + 20
        while c.job(job["id"])["status"] == "accepted" and time.monotonic() < deadline:
            time.sleep(0.1)
        self.assertEqual(c.job(job["id"])["status"], "running")
        dismissed = c.cancel(job["id"])
        self.assertEqual(dismissed["status"], "dismissed")
        self.assertIsNotNone(dismissed["finished"])
        with self.assertRaises(JobFailed) as e:
            c.wait(job["id"], timeout=10)
        self.assertEqual(e.exception.job["status"], "dismissed")
        time.sleep(0.5)
        self.assertEqual(c.job(job["id"])["status"], "dismissed")
        with self.assertRaises(IcedemError) as e:
            c.summary(job["id"])
        self.assertEqual((e.exception.status, e.exception.slug), (404, "no-result"))
        with self.assertRaises(IcedemError) as e:
            c.cancel(job["id"])
        self.assertEqual((e.exception.status, e.exception.slug), (409, "job-finished"))

    def test_5_openapi_and_metrics(self):
        doc = self.client.openapi()
        self.assertEqual(doc["openapi"], "3.0.3")
        for path in ("/v1/health", "/v1/jobs", "/v1/jobs/{id}", "/v1/jobs/{id}/summary",
                     "/v1/jobs/{id}/series", "/v1/jobs/{id}/frames/{k}.svg", "/v1/presets",
                     "/v1/presets/{name}", "/v1/openapi.json", "/metrics"):
            self.assertIn(path, doc["paths"])
        for name in ("Scenario", "Job", "JobList", "Summary", "Series", "Problem"):
            self.assertIn(name, doc["components"]["schemas"])
        # Drift guard: every preset, resolved with all its fields, fits the document's
        # schema (additionalProperties: false), so a field added to the scenario
        # without documenting it fails here.
        for p in ("kulluk", "hsva", "timco"):
            problems = schema_mismatches(doc, "#/components/schemas/Scenario", self.client.preset(p))
            self.assertEqual(problems, [], "preset %s vs the OpenAPI Scenario schema" % p)
        # What this test submits fits the request schema POST /v1/jobs names.
        request = doc["paths"]["/v1/jobs"]["post"]["requestBody"]["content"]["application/json"]
        self.assertEqual(request["schema"]["$ref"], "#/components/schemas/ScenarioRequest")
        for job in (SMALL, LONG):
            self.assertEqual(schema_mismatches(doc, request["schema"]["$ref"], job), [], job)
        self.assertEqual(self.client.preset("kulluk")["type"], "moored")
        self.assertEqual([p["name"] for p in self.client.presets()], ["kulluk", "hsva", "timco"])
        self.assertIn("icedem_jobs{state=\"successful\"}", self.client.metrics())

    def test_6_submit_and_wait_script(self):
        script = os.path.join(ROOT, "clients", "curl", "submit-and-wait.sh")
        out_dir = os.path.join(self.tmp.name, "curl-out")
        env = dict(os.environ, ICEDEM_URL=self.server.url, OUT_DIR=out_dir)
        r = subprocess.run(["bash", script], env=env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("max ice load:", r.stdout)
        self.assertIn("max mooring load:", r.stdout)
        csvs = [f for f in os.listdir(out_dir) if f.endswith("-series.csv")]
        self.assertEqual(len(csvs), 1)
        with open(os.path.join(out_dir, csvs[0])) as f:
            self.assertTrue(f.readline().startswith("t_s,ice_fx_n,"))
        # An invalid scenario: non-zero exit with the problem on stderr.
        bad = os.path.join(self.tmp.name, "bad.json")
        with open(bad, "w") as f:
            f.write('{"type": "moored", "ice": {"thickness_m": -1}}')
        r = subprocess.run(["bash", script, bad], env=env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 1)
        self.assertIn("/ice/thickness_m", r.stderr)
        self.assertIn("invalid-scenario", r.stderr)

    def test_9_sigterm(self):
        # Runs last (unittest sorts by name): the server stops cleanly with a job queued.
        self.client.submit(LONG)
        code = self.server.stop()
        self.assertEqual(code, 0, self.server.output())


class TokenTest(unittest.TestCase):
    """A server started with --tokens: the clients send the token they are given."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.alice, alice_entry = new_token("alice")
        cls.bob, bob_entry = new_token("bob")
        tokens = os.path.join(cls.tmp.name, "tokens.json")
        with open(tokens, "w") as f:
            json.dump({"tokens": [alice_entry, bob_entry]}, f)
        cls.server = Server(cls.tmp.name, ["--tokens", tokens])
        cls.server.start()

    @classmethod
    def tearDownClass(cls):
        cls.server.kill9()
        cls.tmp.cleanup()

    def test_token_argument_and_environment(self):
        alice = Client(self.server.url, timeout=30, token=self.alice)
        job = alice.submit(SMALL)
        self.assertEqual(job["owner"], "alice")
        self.assertEqual(alice.job(job["id"])["id"], job["id"])
        self.assertNotIn(self.alice, repr(alice))
        # No token: 401, whatever ICEDEM_TOKEN says when token="" is explicit.
        with self.assertRaises(IcedemError) as e:
            Client(self.server.url, token="").job(job["id"])
        self.assertEqual(e.exception.status, 401)
        self.assertEqual(e.exception.type, "/problems/unauthorized")
        # The environment variable is the fallback.
        saved = os.environ.get("ICEDEM_TOKEN")
        try:
            os.environ["ICEDEM_TOKEN"] = self.bob
            bob = Client(self.server.url, timeout=30)
            with self.assertRaises(IcedemError) as e:
                bob.job(job["id"])  # alice's job: as if absent
            self.assertEqual(e.exception.status, 404)
            os.environ["ICEDEM_TOKEN"] = "wrong"
            with self.assertRaises(IcedemError) as e:
                Client(self.server.url).job(job["id"])
            self.assertEqual(e.exception.status, 401)
        finally:
            if saved is None:
                os.environ.pop("ICEDEM_TOKEN", None)
            else:
                os.environ["ICEDEM_TOKEN"] = saved
        # Clean-up: her own job is hers to dismiss; a small job may have finished by
        # now, which answers 409 (only accepted or running jobs can be dismissed).
        try:
            alice.cancel(job["id"])
        except IcedemError as e:
            self.assertEqual(e.status, 409, e)

    def test_curl_script_sends_icedem_token(self):
        script = os.path.join(ROOT, "clients", "curl", "submit-and-wait.sh")
        out_dir = os.path.join(self.tmp.name, "curl-out")
        env = dict(os.environ, ICEDEM_URL=self.server.url, OUT_DIR=out_dir, ICEDEM_TOKEN=self.bob)
        r = subprocess.run(["bash", script], env=env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("max ice load:", r.stdout)
        env.pop("ICEDEM_TOKEN")
        r = subprocess.run(["bash", script], env=env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 1)
        self.assertIn("401", r.stderr)
        self.assertIn("unauthorized", r.stderr)


def main():
    global ICEDEM
    if len(sys.argv) < 2:
        print("usage: test_python_client.py ICEDEM_EXECUTABLE [unittest args]", file=sys.stderr)
        return 2
    ICEDEM = os.path.abspath(sys.argv[1])
    result = unittest.main(argv=[sys.argv[0]] + sys.argv[2:], exit=False, verbosity=2).result
    print("%d passed, %d failed" % (result.testsRun - len(result.failures) - len(result.errors),
                                    len(result.failures) + len(result.errors)))
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
