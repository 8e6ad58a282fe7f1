#!/usr/bin/env python3
"""The Python client as an installed package, and clients/curl/study.sh, against the
real `icedem serve`.

    python3 tests/clients/test_python_package.py path/to/icedem

Installs clients/python into a temporary virtual environment offline (`pip install
--no-index --no-build-isolation`, with every proxy pointing at a closed port so any
network access fails), then reruns this file under that environment's interpreter,
where `icedem_client` can only come from the installed package. There it starts
`icedem serve`, submits a small study (two concentrations x two seeds), waits for it
with progress, and checks study_results() against the jobs' own summaries, the
statistics against their formulas (docs/studies.md), the CSV against the rows, and
study_results_frame() (with pandas; skipped, saying so, without). Then study.sh on
the same study file. Plain unittest; exits non-zero on failure.
"""

import contextlib
import io
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
IN_VENV = "--in-venv"
ICEDEM = None

BASE = {"type": "moored", "duration_s": 30, "output": {"interval_s": 1.0, "frames": 2},
        "ice": {"field_length_m": 400, "field_width_m": 400}}
CONCENTRATIONS = [0.3, 0.6]
STUDY = {"name": "client c sweep", "tags": ["client-test"], "base": BASE,
         "axes": [{"path": "/ice/concentration", "values": CONCENTRATIONS}]}
SEEDS = 2
EULER_GAMMA = 0.5772156649015329
# Relative tolerance of figures recomputed here from the service's own numbers (the
# same doubles through a few operations: far below any real error, far above rounding).
REL = 1e-9


def can_build_offline(python):
    """Whether `python` has what pip needs to build the package without a network:
    setuptools 61+ (pyproject metadata) and bdist_wheel (setuptools 70.1+, or wheel)."""
    probe = ("import setuptools, venv\n"
             "v = tuple(int(x) for x in setuptools.__version__.split('.')[:2])\n"
             "assert v >= (61, 0)\n"
             "if v < (70, 1): import wheel\n")
    try:
        return subprocess.run([python, "-c", probe], capture_output=True, timeout=60).returncode == 0
    except OSError:
        return False


def install_and_rerun():
    """Makes the venv, installs the package offline, reruns this file inside it."""
    candidates = [sys.executable] + [p for p in ("/usr/bin/python3",) if p != sys.executable]
    python = next((p for p in candidates if can_build_offline(p)), None)
    if python is None:
        print("FAIL: no python3 here has setuptools 61+ and wheel to build the client offline "
              "(tried %s); scripts/setup.sh --test installs Debian's python3-setuptools, "
              "python3-wheel and python3-venv" % ", ".join(candidates), file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory(prefix="icedem-pyclient-") as tmp:
        # pip builds in the source folder (build/, *.egg-info): build a copy, so that
        # the test leaves the repository as it found it.
        src = os.path.join(tmp, "src")
        shutil.copytree(os.path.join(ROOT, "clients", "python"), src,
                        ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
        venv = os.path.join(tmp, "venv")
        r = subprocess.run([python, "-m", "venv", "--system-site-packages", venv],
                           capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            print("FAIL: %s -m venv: %s" % (python, r.stderr), file=sys.stderr)
            return 1
        vpython = os.path.join(venv, "bin", "python")
        dead = "http://127.0.0.1:9"  # the discard port: nothing listens, any fetch fails
        env = dict(os.environ, HTTP_PROXY=dead, HTTPS_PROXY=dead, http_proxy=dead,
                   https_proxy=dead, PIP_CONFIG_FILE=os.devnull, PIP_NO_INDEX="1",
                   PIP_DISABLE_PIP_VERSION_CHECK="1")
        env.pop("PYTHONPATH", None)
        r = subprocess.run([vpython, "-m", "pip", "install", "--no-index", "--no-build-isolation",
                            src], capture_output=True, text=True, timeout=300, env=env, cwd=tmp)
        print("offline install with %s: exit %d" % (python, r.returncode))
        if r.returncode != 0:
            print("FAIL: pip install --no-index --no-build-isolation:\n%s%s" % (r.stdout, r.stderr),
                  file=sys.stderr)
            return 1
        # The rerun must not see the source tree's module: started from the venv,
        # in a folder without it, with this file's folder (no client there) on its path.
        run_env = dict(os.environ, NO_PROXY="127.0.0.1,localhost", no_proxy="127.0.0.1,localhost")
        run_env.pop("PYTHONPATH", None)
        return subprocess.run([vpython, os.path.abspath(__file__), IN_VENV, ICEDEM] + sys.argv[2:],
                              env=run_env, cwd=tmp).returncode


def gumbel_score(x, mu, beta):
    """The two likelihood equations of docs/studies.md ("The fit") at (mu, beta),
    relative to the data's scale: both are 0 at the maximum-likelihood estimate."""
    x0 = min(x)
    w = [math.exp(-(v - x0) / beta) for v in x]
    mean = sum(x) / len(x)
    beta_eq = beta - (mean - sum(v * wi for v, wi in zip(x, w)) / sum(w))
    mu_eq = mu - (x0 - beta * math.log(sum(w) / len(x)))
    return beta_eq / beta, mu_eq / beta


class PackageTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import icedem_client
        sys.path.insert(0, os.path.join(ROOT, "tests", "cli"))
        import icedem_server
        cls.ic = icedem_client
        cls.tmp = tempfile.TemporaryDirectory()
        cls.server = icedem_server.Server(ICEDEM, os.path.join(cls.tmp.name, "jobs.db"),
                                          workers=2, quiet=True)
        cls.server.start()
        cls.client = icedem_client.Client(cls.server.url, timeout=30, token="")
        cls.study_file = os.path.join(cls.tmp.name, "study.json")
        with open(cls.study_file, "w") as f:
            json.dump(dict(STUDY, seeds=SEEDS), f)

    @classmethod
    def tearDownClass(cls):
        cls.server.kill9()
        cls.tmp.cleanup()

    def assertClose(self, got, want):
        self.assertLessEqual(abs(got - want), REL * abs(want), "%r vs %r" % (got, want))

    def test_0_installed_not_the_source(self):
        where = os.path.realpath(self.ic.__file__)
        self.assertTrue(where.startswith(os.path.realpath(sys.prefix)), where)
        self.assertFalse(where.startswith(os.path.realpath(ROOT)), where)
        self.assertNotEqual(sys.prefix, sys.base_prefix, "not running in the venv")

    def test_1_study_results_match_the_jobs(self):
        c = self.client
        key = "pkg-test-%d" % random.randrange(1 << 30)
        study = c.submit_study(STUDY, seeds=SEEDS, idempotency_key=key)
        self.assertEqual(study["jobs"], len(CONCENTRATIONS) * SEEDS)
        self.assertNotIn("replayed", study)
        again = c.submit_study(dict(STUDY), seeds=SEEDS, idempotency_key=key)
        self.assertEqual((again["id"], again.get("replayed")), (study["id"], True))

        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            done = c.wait(study, progress=True, timeout=120, poll_s=0.1)
        self.assertEqual(done["status"], "successful")
        self.assertEqual(done["counts"]["successful"], len(CONCENTRATIONS) * SEEDS)
        lines = err.getvalue().strip().split("\n")
        self.assertRegex(lines[-1], r"^study %s: successful, 4 of 4 jobs done, 100%%" % study["id"])
        self.assertTrue(all(l.startswith("study %s: " % study["id"]) for l in lines), lines)
        if len(lines) > 1:  # seen unfinished: with the ETA (or "unknown" before any run)
            self.assertIn("ETA", lines[0])

        exposure_s = c.study(study["id"])["definition"]["exposure_s"]
        rows = c.study_results(study["id"])
        self.assertEqual([r["/ice/concentration"] for r in rows], CONCENTRATIONS)
        fitted = 0
        for row, conc in zip(rows, CONCENTRATIONS):
            self.assertEqual(len(row["jobs"]), SEEDS)
            by_seed = {}
            for jid in row["jobs"]:
                job = c.job(jid)
                self.assertEqual(job["scenario"]["ice"]["concentration"], conc)
                self.assertEqual(job["study"], study["id"])
                by_seed[job["scenario"]["seed"]] = c.summary(jid)["ice_load"]["max_n"]
            self.assertEqual(len(by_seed), SEEDS, "the seeds differ")
            for seed, m in by_seed.items():
                self.assertEqual(row["ice_load_n.seed_%d" % seed], m)
            x = list(by_seed.values())
            mean = sum(x) / len(x)
            std = math.sqrt(sum((v - mean) ** 2 for v in x) / (len(x) - 1))
            self.assertEqual(row["ice_load_n.count"], SEEDS)
            self.assertClose(row["ice_load_n.mean"], mean)
            self.assertClose(row["ice_load_n.std"], std)
            self.assertEqual((row["ice_load_n.min"], row["ice_load_n.max"]), (min(x), max(x)))
            n_runs = exposure_s / BASE["duration_s"]
            self.assertClose(row["exposure_over_run"], n_runs)
            if min(x) == max(x):
                # No spread to fit (at c = 0.3 no floe reaches the floater in 30 s: every
                # maximum is 0): the fit and what rests on it are null, not made up.
                for k in ("gumbel_location", "gumbel_scale", "expected_max", "return_level",
                          "return_level_ci_lo"):
                    self.assertIsNone(row["ice_load_n." + k], k)
                continue
            fitted += 1
            # The fit solves the likelihood equations, and the exposure figures follow
            # from it as docs/studies.md states, with N = exposure / run length.
            mu, beta = row["ice_load_n.gumbel_location"], row["ice_load_n.gumbel_scale"]
            self.assertGreater(beta, 0.0)
            for eq in gumbel_score(x, mu, beta):
                self.assertLess(abs(eq), 1e-7)
            self.assertClose(row["ice_load_n.expected_max"],
                             mu + beta * (math.log(n_runs) + EULER_GAMMA))
            self.assertClose(row["ice_load_n.return_level"],
                             mu - beta * math.log(-math.log(1 - 1 / n_runs)))
            self.assertClose(row["ice_load_n.gumbel_scale_se"],
                             beta * math.sqrt(6 / (math.pi ** 2 * SEEDS)))
            lo, hi = row["ice_load_n.return_level_ci_lo"], row["ice_load_n.return_level_ci_hi"]
            self.assertLess(lo, row["ice_load_n.return_level"])
            self.assertGreater(hi, row["ice_load_n.return_level"])
            for channel in ("mooring_load_n", "offset_m"):
                self.assertIn(channel + ".mean", row)
        self.assertGreater(fitted, 0, "no point with a spread of maxima: the fit went unchecked")
        self.__class__.rows = rows
        self.__class__.study_id = study["id"]

        # The CSV: the same rows, its columns a subset of the dicts' keys in their order.
        import csv
        table = list(csv.reader(io.StringIO(c.study_results_csv(study["id"]))))
        head, body = table[0], table[1:]
        keys = list(rows[0])
        self.assertEqual([k for k in keys if k in head], head)
        self.assertEqual(len(body), len(rows))
        for cells, row in zip(body, rows):
            for name, cell in zip(head, cells):
                want = row[name]
                if name == "jobs":
                    self.assertEqual(cell.split(), want)
                elif want is None:
                    self.assertEqual(cell, "", name)
                else:
                    self.assertAlmostEqual(float(cell), want, delta=abs(want) * 1e-12, msg=name)
        self.assertTrue("<svg" in c.study_plot_svg(study["id"], "/ice/concentration")[:200])
        listed = [s["id"] for s in c.studies(limit=1)]
        self.assertIn(study["id"], listed)
        self.assertEqual(sorted(j["id"] for j in c.study_jobs(study["id"])),
                         sorted(sum((r["jobs"] for r in rows), [])))

    def study_of_test_1(self):
        if not hasattr(self, "rows"):
            self.fail("needs the study of test_1, which failed")
        return self.rows

    def test_2_frame(self):
        rows = self.study_of_test_1()
        saved = sys.modules.get("pandas")
        sys.modules["pandas"] = None  # what a machine without pandas sees
        try:
            with self.assertRaises(ImportError) as e:
                self.client.study_results_frame(self.study_id)
            self.assertIn("pandas", str(e.exception))
        finally:
            if saved is None:
                del sys.modules["pandas"]
            else:
                sys.modules["pandas"] = saved
        try:
            import pandas  # noqa: F401
        except ImportError:
            print("\nskipped: the DataFrame check (pandas is not installed; Debian's "
                  "python3-pandas has it)", file=sys.stderr)
            self.skipTest("pandas is not installed")
        frame = self.client.study_results_frame(self.study_id)
        self.assertEqual(list(frame.columns), list(rows[0]))
        self.assertEqual(len(frame), len(rows))
        self.assertEqual(list(frame["/ice/concentration"]), CONCENTRATIONS)
        self.assertEqual(list(frame["ice_load_n.max"]), [r["ice_load_n.max"] for r in rows])

    def test_3_job_functions_and_failures(self):
        c = self.client
        job = c.submit(dict(BASE, ice=dict(BASE["ice"], concentration=0.6)))
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            done = c.wait(job, progress=True, timeout=60, poll_s=0.1)
        self.assertEqual(done["status"], "successful")
        self.assertRegex(err.getvalue().strip().split("\n")[-1], r"^job %s: successful, 100%%" % job["id"])
        self.assertGreater(c.summary(job["id"])["ice_load"]["max_n"], 0.0)
        with self.assertRaises(self.ic.IcedemError) as e:
            c.submit_study({"base": BASE, "axes": [{"path": "/ice/colour", "values": [1]}]})
        self.assertEqual((e.exception.status, e.exception.slug), (422, "invalid-study"))
        self.assertIn("/axes/0/path", {x["path"] for x in e.exception.errors})
        # A dismissed study: wait() raises StudyFailed carrying it.
        long = c.submit_study({"base": {"type": "moored", "duration_s": 900000}, "seeds": 1})
        c.cancel_study(long)
        with self.assertRaises(self.ic.StudyFailed) as e:
            c.wait(long, timeout=30, poll_s=0.1)
        self.assertEqual(e.exception.study["status"], "dismissed")

    def test_4_study_script(self):
        self.study_of_test_1()
        script = os.path.join(ROOT, "clients", "curl", "study.sh")
        out = os.path.join(self.tmp.name, "study-out")
        env = dict(os.environ, ICEDEM_URL=self.server.url)
        env.pop("ICEDEM_TOKEN", None)
        r = subprocess.run(["bash", script, self.study_file, out], env=env, capture_output=True,
                           text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(sorted(os.listdir(out)),
                         ["plot-ice-concentration.svg", "results.csv", "results.json"])
        with open(os.path.join(out, "results.json")) as f:
            doc = json.load(f)
        self.assertNotEqual(doc["study"], self.study_id)  # a new study ...
        # ... of the same jobs: runs are deterministic, so the same maxima.
        for mine, theirs in zip(self.ic.flatten_study_results(doc), self.rows):
            for k in mine:
                if k.startswith("ice_load_n.seed_") or k == "/ice/concentration":
                    self.assertEqual(mine[k], theirs[k], k)
        with open(os.path.join(out, "results.csv")) as f:
            self.assertTrue(f.readline().startswith("/ice/concentration,jobs,exposure_over_run,"))
        with open(os.path.join(out, "plot-ice-concentration.svg")) as f:
            self.assertIn("<svg", f.read()[:200])
        self.assertIn("successful, 4 of 4 jobs done", r.stderr)
        # With IDEMPOTENCY_KEY a second run follows the first run's study.
        key_env = dict(env, IDEMPOTENCY_KEY="study-sh-%d" % random.randrange(1 << 30))
        ids = []
        for n in range(2):
            r = subprocess.run(["bash", script, self.study_file, "%s-key%d" % (out, n)],
                               env=key_env, capture_output=True, text=True, timeout=120)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            with open(os.path.join("%s-key%d" % (out, n), "results.json")) as f:
                ids.append(json.load(f)["study"])
        self.assertEqual(ids[0], ids[1])
        self.assertNotEqual(ids[0], doc["study"])
        # An invalid study: exit 1 with the problem at its pointer; no arguments: usage.
        bad = os.path.join(self.tmp.name, "bad-study.json")
        with open(bad, "w") as f:
            json.dump({"base": BASE, "axes": [{"path": "/ice/concentration", "values": [2]}]}, f)
        r = subprocess.run(["bash", script, bad, out + "-bad"], env=env, capture_output=True,
                           text=True, timeout=60)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("/axes/0/values/0", r.stderr)
        self.assertIn("invalid-study", r.stderr)
        self.assertFalse(os.path.exists(out + "-bad"))
        r = subprocess.run(["bash", script], env=env, capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("study.sh", r.stdout)


def main():
    global ICEDEM
    if len(sys.argv) >= 3 and sys.argv[1] == IN_VENV:
        ICEDEM = sys.argv[2]
        result = unittest.main(argv=[sys.argv[0]] + sys.argv[3:], exit=False, verbosity=2).result
        print("%d run, %d failed, %d skipped" % (result.testsRun,
                                                 len(result.failures) + len(result.errors),
                                                 len(result.skipped)))
        return 0 if result.wasSuccessful() else 1
    if len(sys.argv) < 2:
        print("usage: test_python_package.py ICEDEM_EXECUTABLE [unittest args]", file=sys.stderr)
        return 2
    ICEDEM = os.path.abspath(sys.argv[1])
    return install_and_rerun()


if __name__ == "__main__":
    sys.exit(main())
