"""A small client for the icedem HTTP service, on the Python standard library only.

    from icedem_client import Client, IcedemError

    c = Client("http://127.0.0.1:8080")          # default: $ICEDEM_URL or that address
    c = Client(token="icedem_...")               # default: $ICEDEM_TOKEN (or none)
    job = c.submit({"type": "moored", "duration_s": 60})
    job = c.wait(job["id"], progress=lambda j: print(j["status"], j["progress"]))
    print(c.summary(job["id"])["ice_load"]["max_n"])
    cols = c.series(job["id"], channels=["t_s", "ice_global_n"])   # {"t_s": [...], ...}

    study = c.submit_study({"base": {"type": "moored", "duration_s": 600},
                            "axes": [{"path": "/ice/concentration", "values": [0.3, 0.6]}]},
                           seeds=5)                  # or c.submit_study("table3", seeds=1)
    c.wait(study, progress=True)                     # progress and ETA on stderr
    rows = c.study_results(study["id"])              # [{"/ice/concentration": 0.3,
                                                     #   "ice_load_n.mean": ..., ...}, ...]
    frame = c.study_results_frame(study["id"])       # the same as a pandas DataFrame

Install it with `pip install ./clients/python` (offline: add `--no-index
--no-build-isolation`), or put clients/python on sys.path.

Every HTTP error raises IcedemError carrying the service's RFC 9457 problem dict
(`.problem`, `.status`, `.type`, `.detail`, `.errors`). See docs/api.md.
"""

import csv
import io
import json
import math
import os
import sys
import time
import urllib.error
import urllib.parse
import urllib.request

__all__ = ["Client", "IcedemError", "JobFailed", "StudyFailed", "DEFAULT_URL",
           "TERMINAL_STATUSES", "flatten_study_results"]
__version__ = "0.1.0"

DEFAULT_URL = "http://127.0.0.1:8080"
TERMINAL_STATUSES = ("successful", "failed", "dismissed")


class IcedemError(Exception):
    """An error answer of the service (or no answer at all).

    problem: the problem+json dict {"type", "title", "status", "detail", "errors"?}.
    status:  the HTTP status code (None when the service could not be reached).
    """

    def __init__(self, problem, status=None):
        self.problem = dict(problem)
        self.status = status if status is not None else self.problem.get("status")
        super().__init__(self._text())

    @property
    def type(self):
        return self.problem.get("type", "")

    @property
    def slug(self):
        """The last segment of the problem type: "invalid-scenario", "not-found", ..."""
        return self.type.rsplit("/", 1)[-1]

    @property
    def title(self):
        return self.problem.get("title", "")

    @property
    def detail(self):
        return self.problem.get("detail", "")

    @property
    def errors(self):
        """[{"path": JSON Pointer, "message": ...}, ...] ([] when the problem has none)."""
        return list(self.problem.get("errors", []))

    def _text(self):
        head = self.title or "error"
        if self.status is not None:
            head = "%s %s" % (self.status, head)
        if self.type:
            head += " (%s)" % self.type
        text = head + (": " + self.detail if self.detail else "")
        for e in self.errors:
            text += "\n  %s: %s" % (e.get("path", ""), e.get("message", ""))
        return text


class JobFailed(IcedemError):
    """Raised by Client.wait() when the job ended failed or dismissed. `.job` is the job."""

    def __init__(self, job):
        self.job = job
        problem = job.get("problem") or {
            "type": "/problems/no-result",
            "title": "Job " + job.get("status", "ended"),
            "status": None,
            "detail": "job %s is %s: %s" % (job.get("id"), job.get("status"), job.get("message", "")),
        }
        super().__init__(problem, problem.get("status"))


class StudyFailed(IcedemError):
    """Raised by Client.wait() when a study ended failed (a job of it failed) or
    dismissed. `.study` is the study; its results are still readable."""

    def __init__(self, study):
        self.study = study
        counts = study.get("counts", {})
        super().__init__({
            "type": "/problems/no-result",
            "title": "Study " + study.get("status", "ended"),
            "status": None,
            "detail": "study %s is %s: %s" % (
                study.get("id"), study.get("status"),
                ", ".join("%d %s" % (n, s) for s, n in sorted(counts.items()) if n)),
        })


# The statistics of a channel in the order of the results CSV's columns (any the
# service adds later follow these); the intervals become `_lo` and `_hi` columns.
_STAT_ORDER = ("count", "mean", "std", "min", "max", "gumbel_location", "gumbel_scale",
               "gumbel_location_se", "gumbel_scale_se", "expected_max", "return_level",
               "anderson_darling", "anderson_darling_5pct", "gumbel_location_ci",
               "gumbel_scale_ci", "return_level_ci")


def flatten_study_results(results):
    """The rows of a study's results document (GET /v1/studies/{id}/results) as flat
    dicts, one per point, with the CSV's column names: each varied field's JSON Pointer
    ("/ice/concentration": 0.3), "jobs" (the job ids, a list), "exposure_over_run",
    and per channel "<channel>.<statistic>" ("ice_load_n.mean", "ice_load_n.return_level",
    "ice_load_n.gumbel_scale_ci_lo", ...) and "<channel>.seed_<seed>" (that seed's run
    maximum). A figure the service could not compute is None."""
    fields, channels, seeds = results["fields"], results["channels"], results["seeds"]
    out = []
    for row in results["rows"]:
        flat = {f: row["point"].get(f) for f in fields}
        flat["jobs"] = list(row["jobs"])
        flat["exposure_over_run"] = row.get("exposure_over_run")
        for c in channels:
            stats = row["stats"].get(c, {})
            names = [k for k in _STAT_ORDER if k in stats]
            names += sorted(k for k in stats if k not in _STAT_ORDER)
            for k in names:
                v = stats[k]
                if isinstance(v, list) or (v is None and k.endswith("_ci")):
                    lo, hi = (v if v else (None, None))
                    flat["%s.%s_lo" % (c, k)] = lo
                    flat["%s.%s_hi" % (c, k)] = hi
                else:
                    flat["%s.%s" % (c, k)] = v
            for seed, m in zip(seeds, row["maxima"].get(c, [None] * len(seeds))):
                flat["%s.seed_%s" % (c, seed)] = m
        out.append(flat)
    return out


def _duration(s):
    s = max(0, int(round(s)))
    if s < 60:
        return "%d s" % s
    if s < 3600:
        return "%d min %02d s" % (s // 60, s % 60)
    return "%d h %02d min" % (s // 3600, s % 3600 // 60)


class _ProgressPrinter:
    """progress=True of Client.wait(): one line per poll on a terminal (rewritten in
    place), else a line when the status changes or every 10% or 10 s."""

    def __init__(self, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.monotonic()
        self.last = None
        self.last_time = 0.0
        self.first = None  # (time, progress) of a job's first poll while running

    def __call__(self, doc):
        now = time.monotonic()
        status, progress = doc["status"], float(doc.get("progress") or 0.0)
        if "counts" in doc:  # a study
            counts = doc["counts"]
            done = sum(counts.get(k, 0) for k in TERMINAL_STATUSES)
            line = "study %s: %s, %d of %d jobs done" % (doc["id"], status, done, doc.get("jobs", 0))
            if counts.get("running"):
                line += " (%d running)" % counts["running"]
            eta = doc.get("eta_s")
        else:  # a job: the ETA from its pace since this wait first saw it running
            line = "job %s: %s" % (doc["id"], status)
            eta = None
            if status == "running":
                if self.first is None:
                    self.first = (now, progress)
                t0, p0 = self.first
                if progress - p0 > 0.01:
                    eta = (now - t0) / (progress - p0) * (1.0 - progress)
        line += ", %3.0f%%" % (100 * progress)
        finished = status in TERMINAL_STATUSES
        if not finished:
            line += ", ETA %s" % (_duration(eta) if eta is not None else "unknown")
        line += " (%s elapsed)" % _duration(now - self.start)
        key = (status, int(10 * progress))
        if self.tty:
            self.stream.write("\r%-78s" % line + ("\n" if finished else ""))
        elif key != self.last or finished or now - self.last_time >= 10.0:
            self.stream.write(line + "\n")
            self.last, self.last_time = key, now
        self.stream.flush()


def _id(ident):
    """An id, or the id of a job or study dict."""
    return ident["id"] if isinstance(ident, dict) else ident


class Client:
    """The icedem HTTP API. Thread safe (no state besides the base URL and token).

    token: the bearer token of a server started with --tokens (sent as
    `Authorization: Bearer <token>` on every request); None falls back to the
    ICEDEM_TOKEN environment variable; "" or no token sends none.
    """

    def __init__(self, base_url=None, timeout=60.0, token=None):
        self.base_url = (base_url or os.environ.get("ICEDEM_URL") or DEFAULT_URL).rstrip("/")
        self.timeout = timeout
        self._token = os.environ.get("ICEDEM_TOKEN", "") if token is None else token

    def __repr__(self):  # never shows the token
        return "Client(%r)" % self.base_url

    # -- transport ---------------------------------------------------------------

    def _request(self, method, path, body=None, headers=None, query=None):
        """Returns (status, headers, body bytes); raises IcedemError on HTTP errors."""
        url = self.base_url + path
        if query:
            params = [(k, v) for k, v in query if v is not None]
            if params:
                url += ("&" if "?" in url else "?") + urllib.parse.urlencode(params, safe=",")
        headers = dict(headers or {})
        if self._token:
            headers["Authorization"] = "Bearer " + self._token
        req = urllib.request.Request(url, data=body, method=method, headers=headers)
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as res:
                return res.status, res.headers, res.read()
        except urllib.error.HTTPError as e:
            raw = e.read()
            problem = None
            try:
                problem = json.loads(raw.decode("utf-8"))
            except ValueError:
                pass
            if not isinstance(problem, dict):
                problem = {"type": "about:blank", "title": e.reason or "HTTP error",
                           "status": e.code, "detail": raw.decode("utf-8", "replace")[:500]}
            raise IcedemError(problem, e.code) from None
        except urllib.error.URLError as e:
            raise IcedemError({"type": "", "title": "Cannot reach the service", "status": None,
                               "detail": "%s %s: %s" % (method, url, e.reason)}) from None

    def _json(self, method, path, body=None, headers=None, query=None):
        _, _, raw = self._request(method, path, body, headers, query)
        return json.loads(raw.decode("utf-8"))

    def _pages(self, path, query, key):
        """Iterates over page[key] of every page from GET path, following `next` links."""
        while path:
            page = self._json("GET", path, query=query)
            for item in page[key]:
                yield item
            path = next((l["href"] for l in page.get("links", []) if l.get("rel") == "next"), None)
            query = None  # the next link carries the query

    # -- service -------------------------------------------------------------------

    def health(self):
        """{"status": "ok", "version": ...}"""
        return self._json("GET", "/v1/health")

    def presets(self):
        """[{"name", "type", "description", "href"}, ...]"""
        return self._json("GET", "/v1/presets")["presets"]

    def preset(self, name):
        """A preset as a fully resolved scenario (a valid request body)."""
        return self._json("GET", "/v1/presets/" + urllib.parse.quote(name))

    def openapi(self):
        return self._json("GET", "/v1/openapi.json")

    def metrics(self):
        """The Prometheus text of /metrics."""
        return self._request("GET", "/metrics")[2].decode("utf-8")

    # -- jobs ------------------------------------------------------------------------

    def submit(self, scenario, idempotency_key=None):
        """Submits a scenario (a dict, or JSON text) and returns the job dict.

        With an idempotency_key, repeating the same submission returns the job the
        first one created (the returned dict then has "replayed": True).
        """
        body = scenario if isinstance(scenario, (str, bytes)) else json.dumps(scenario)
        if isinstance(body, str):
            body = body.encode("utf-8")
        headers = {"Content-Type": "application/json"}
        if idempotency_key:
            headers["Idempotency-Key"] = idempotency_key
        _, res_headers, raw = self._request("POST", "/v1/jobs", body, headers)
        job = json.loads(raw.decode("utf-8"))
        if res_headers.get("Idempotent-Replayed", "").lower() == "true":
            job["replayed"] = True
        return job

    def job(self, job_id):
        return self._json("GET", "/v1/jobs/%s" % job_id)

    def jobs(self, status=None, limit=None):
        """Iterates over the jobs, newest first, following the pages' `next` links.

        status: only jobs in that state; limit: jobs per page (1..1000).
        """
        yield from self._pages("/v1/jobs", [("status", status), ("limit", limit)], "jobs")

    def cancel(self, job_id):
        """Dismisses an accepted or running job; returns it (status "dismissed").
        A job that already finished raises IcedemError 409 job-finished."""
        return self._json("DELETE", "/v1/jobs/%s" % job_id)

    def wait(self, job_or_study=None, progress=None, timeout=None, poll_s=0.5, check=True,
             job_id=None):
        """Polls a job or a study until it is successful, failed or dismissed, and
        returns it (the job or study dict).

        job_or_study: a job id, a job dict, or a study dict (what submit_study() or
               study() returned; a bare id is taken as a job's).
        progress: True prints the status, progress and ETA to stderr; a callable is
               called with the job or study dict after every poll; None: quiet.
        timeout: seconds (None = no limit); raises TimeoutError when exceeded.
        check: raise JobFailed (an IcedemError carrying the job's problem) when a job
               ended failed or dismissed, StudyFailed when a study did.
        job_id: the earlier name of the first argument (wait(job_id=7) still works).
        """
        if job_or_study is None:
            if job_id is None:
                raise TypeError("wait() needs a job id, a job or a study")
            job_or_study = job_id
        is_study = isinstance(job_or_study, dict) and (
            "counts" in job_or_study
            or any(l.get("rel") == "self" and l.get("href", "").startswith("/v1/studies/")
                   for l in job_or_study.get("links", [])))
        ident = job_or_study["id"] if isinstance(job_or_study, dict) else job_or_study
        fetch = self.study if is_study else self.job
        what = "study" if is_study else "job"
        if progress is True:
            progress = _ProgressPrinter()
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            doc = fetch(ident)
            if progress:
                progress(doc)
            if doc["status"] in TERMINAL_STATUSES:
                if check and doc["status"] != "successful":
                    raise StudyFailed(doc) if is_study else JobFailed(doc)
                return doc
            if deadline is not None and time.monotonic() >= deadline:
                raise TimeoutError("%s %s still %s (%.0f%%) after %s s"
                                   % (what, ident, doc["status"], 100 * doc["progress"], timeout))
            time.sleep(poll_s)

    # -- studies ----------------------------------------------------------------------

    def submit_study(self, study, seeds=None, idempotency_key=None):
        """Submits a study and returns the study dict (docs/studies.md).

        study: a study request dict ({"base": {...}, "axes": [{"path": "/ice/concentration",
               "values": [...]}], ...}), a study preset's name ("table3"), or JSON text.
        seeds: a count or a list of seeds; given, it replaces the request's "seeds".
        idempotency_key: as for submit(): a repeat returns the first study, with
               "replayed": True.
        """
        if isinstance(study, bytes):
            study = study.decode("utf-8")
        if isinstance(study, str):
            study = json.loads(study) if study.lstrip().startswith("{") else {"preset": study}
        else:
            study = dict(study)
        if seeds is not None:
            study["seeds"] = seeds if isinstance(seeds, int) else list(seeds)
        headers = {"Content-Type": "application/json"}
        if idempotency_key:
            headers["Idempotency-Key"] = idempotency_key
        _, res_headers, raw = self._request("POST", "/v1/studies",
                                            json.dumps(study).encode("utf-8"), headers)
        doc = json.loads(raw.decode("utf-8"))
        if res_headers.get("Idempotent-Replayed", "").lower() == "true":
            doc["replayed"] = True
        return doc

    def study(self, study_id):
        """The study: status, counts (jobs per status), jobs, progress, eta_s, definition."""
        return self._json("GET", "/v1/studies/%s" % _id(study_id))

    def studies(self, limit=None):
        """Iterates over the studies, newest first, following the pages' `next` links."""
        yield from self._pages("/v1/studies", [("limit", limit)], "studies")

    def cancel_study(self, study_id):
        """Dismisses the study's accepted and running jobs; returns the study."""
        return self._json("DELETE", "/v1/studies/%s" % _id(study_id))

    def study_jobs(self, study_id, limit=None):
        """Iterates over the study's jobs (GET /v1/jobs?study=ID)."""
        yield from self._pages("/v1/jobs", [("study", _id(study_id)), ("limit", limit)], "jobs")

    def study_results_json(self, study_id):
        """The results document as the service gives it: {"fields", "seeds", "exposure_s",
        "confidence", "channels", "rows": [{"point", "jobs", "maxima", "stats", ...}]}."""
        return self._json("GET", "/v1/studies/%s/results" % _id(study_id))

    def study_results(self, study_id):
        """The results as a list of flat dicts, one per point (flatten_study_results):
        {"/ice/concentration": 0.3, "jobs": [...], "ice_load_n.mean": ..., ...}."""
        return flatten_study_results(self.study_results_json(study_id))

    def study_results_frame(self, study_id):
        """study_results() as a pandas DataFrame, one row per point. Raises ImportError
        when pandas is not installed."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("study_results_frame() needs pandas, which is not installed "
                              "(pip install pandas, or Debian's python3-pandas); "
                              "study_results() gives the same rows as dicts") from e
        rows = self.study_results(study_id)
        return pandas.DataFrame(rows, columns=list(rows[0]) if rows else None)

    def study_results_csv(self, study_id):
        """The results as CSV text: one row per point, the columns of study_results()."""
        return self._request("GET", "/v1/studies/%s/results" % _id(study_id),
                             query=[("format", "csv")])[2].decode("utf-8")

    def study_plot_svg(self, study_id, x, y="ice_load_n"):
        """The SVG plot of channel y (ice_load_n, mooring_load_n, offset_m, ...) against
        the varied field x (its JSON Pointer): each point's mean and its spread."""
        return self._request("GET", "/v1/studies/%s/plot.svg" % _id(study_id),
                             query=[("x", x), ("y", y)])[2].decode("utf-8")

    # -- results ------------------------------------------------------------------------

    def summary(self, job_id):
        return self._json("GET", "/v1/jobs/%s/summary" % job_id)

    @staticmethod
    def _series_query(channels, from_s, to_s, every, fmt):
        if channels is not None and not isinstance(channels, str):
            channels = ",".join(channels)
        return [("channels", channels), ("from_s", from_s), ("to_s", to_s), ("every", every),
                ("format", fmt)]

    def series(self, job_id, channels=None, from_s=None, to_s=None, every=None):
        """The series as {channel: [values...]} in channel order (all columns of equal
        length; a non-finite value is None). Units: Client.series_json()["units"]."""
        return self.series_json(job_id, channels, from_s, to_s, every)["data"]

    def series_json(self, job_id, channels=None, from_s=None, to_s=None, every=None):
        """The full JSON series document: {"channels", "units", "samples", "data"}."""
        doc = self._json("GET", "/v1/jobs/%s/series" % job_id,
                         query=self._series_query(channels, from_s, to_s, every, "json"))
        doc["data"] = {name: doc["data"][name] for name in doc["channels"]}
        return doc

    def series_csv(self, job_id, channels=None, from_s=None, to_s=None, every=None):
        """The series as CSV text (header row = channel names)."""
        return self._request("GET", "/v1/jobs/%s/series" % job_id,
                             headers={"Accept": "text/csv"},
                             query=self._series_query(channels, from_s, to_s, every, "csv"))[2].decode("utf-8")

    def frame_svg(self, job_id, k=0):
        """Frame k (0-based) as SVG text."""
        return self._request("GET", "/v1/jobs/%s/frames/%d.svg" % (job_id, k))[2].decode("utf-8")
