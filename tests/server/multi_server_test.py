#!/usr/bin/env python3
"""Three `icedem serve --store postgresql://...` on one throwaway PostgreSQL cluster,
behind Debian's nginx with deploy/nginx/icedem.conf (its ports and paths templated):

1. 8 client threads submit 300 short jobs through nginx (each with its own
   Idempotency-Key, retried on a refused or broken connection and on 502/503);
   one server is killed (SIGKILL) while it runs jobs. Every accepted job ends
   successful with its full results (summary, every series channel at full length,
   every frame), one job per key, one result row each; the killed server's running
   jobs were finished by the survivors (attempts 2), after their lease expired.
2. The database restarts (immediate stop, 4 s down, start) while jobs run: the
   servers stay up, ready turns 503 and live stays 200, a submission through nginx
   gets 503 with Retry-After; once it is back the servers reconnect by themselves
   (ready 200) and every job completes.

Skipped (exit 77) where PostgreSQL (initdb under /usr/lib/postgresql/*/bin) or nginx
is absent. As root (CI), PostgreSQL runs as Debian's `postgres` user.

usage: multi_server_test.py PATH/TO/icedem PATH/TO/deploy/nginx/icedem.conf
"""
import concurrent.futures
import datetime
import glob
import http.client
import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "cli"))
sys.path.insert(0, os.path.join(HERE, "..", "deploy"))
from icedem_server import Server, _started  # noqa: E402
from nginx_config import nginx_binary, render  # noqa: E402

ICEDEM, NGINX_CONF = sys.argv[1], sys.argv[2]
SKIP = 77
JOBS, CLIENTS = 300, 8
LEASE_S = 3.0
WORKERS = 2
# A short job: a small field for 10 s, 21 samples per channel, 2 frames.
DURATION_S, INTERVAL_S, FRAMES = 10.0, 0.5, 2
LONG_S = 300.0  # phase 2's jobs (a whole number of output intervals)
JOB = {"type": "moored", "duration_s": DURATION_S,
       "output": {"interval_s": INTERVAL_S, "frames": FRAMES},
       "ice": {"field_length_m": 300, "field_width_m": 300}}


def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class PgCluster:
    """initdb into a temporary folder, a free port, the socket in that folder."""

    def __init__(self):
        bins = sorted(glob.glob("/usr/lib/postgresql/*/bin/initdb"),
                      key=lambda p: int(p.split("/")[4]) if p.split("/")[4].isdigit() else 0)
        self.bin = os.path.dirname(bins[-1]) if bins else None
        self.run_as = []
        self.dir = None
        self.started = False

    def why_not(self):
        if self.bin is None:
            return "PostgreSQL is not installed (scripts/setup.sh --test installs it)"
        if os.geteuid() == 0:
            try:
                pwd.getpwnam("postgres")
            except KeyError:
                return "running as root and there is no 'postgres' user to run PostgreSQL as"
            self.run_as = ["runuser", "-u", "postgres", "--"]
        return None

    def start_first(self):
        self.dir = tempfile.mkdtemp(prefix="icedem-multi-pg-")
        if self.run_as:
            pw = pwd.getpwnam("postgres")
            os.chown(self.dir, pw.pw_uid, pw.pw_gid)
        self.port = free_port()
        self.data = os.path.join(self.dir, "data")
        subprocess.run([*self.run_as, f"{self.bin}/initdb", "-D", self.data, "-U", "postgres",
                        "-A", "trust", "-E", "UTF8", "--no-locale", "--no-sync"],
                       check=True, capture_output=True, timeout=120)
        self.start()

    def pg_ctl(self, *args):
        return subprocess.run([*self.run_as, f"{self.bin}/pg_ctl", "-D", self.data, *args],
                              capture_output=True, text=True, timeout=120)

    def start(self):
        # fsync off is safe here (an immediate stop kills the processes, not the
        # machine: what reached the kernel survives), synchronous_commit off is not: a
        # commit then returns before its WAL leaves the server's memory, and the
        # immediate stop of phase 2 lost jobs the service had answered 201 for.
        opts = (f"-p {self.port} -k {self.dir} -c listen_addresses='' -c fsync=off "
                "-c full_page_writes=off -c max_connections=100")
        r = self.pg_ctl("-w", "-t", "60", "-l", os.path.join(self.dir, "log"), "-o", opts, "start")
        assert r.returncode == 0, f"pg_ctl start: {r.stdout}{r.stderr}"
        self.started = True

    def stop(self, mode="immediate"):
        if self.started:
            self.pg_ctl("-m", mode, "-w", "stop")
            self.started = False

    def url(self):
        return f"postgresql://postgres@/postgres?host={self.dir}&port={self.port}"

    def sql(self, query):
        """Rows of a query (tab-separated fields) through psql."""
        psql = os.path.join(self.bin, "psql")
        r = subprocess.run([psql, "-X", "-At", "-F", "\t", "-h", self.dir, "-p", str(self.port),
                            "-U", "postgres", "-d", "postgres", "-c", query],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, f"psql {query}: {r.stderr}"
        return [line.split("\t") for line in r.stdout.splitlines() if line]

    def remove(self):
        self.stop()
        if self.dir:
            shutil.rmtree(self.dir, ignore_errors=True)


def request(port, method, path, body=None, headers=None, timeout=30):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        h = {"Content-Type": "application/json"} if body is not None else {}
        h.update(headers or {})
        conn.request(method, path, body=json.dumps(body).encode() if body is not None else None,
                     headers=h)
        r = conn.getresponse()
        return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    finally:
        conn.close()


class Stats:
    def __init__(self):
        self.lock = threading.Lock()
        self.retries = {}  # status or "conn" -> count

    def count(self, what):
        with self.lock:
            self.retries[what] = self.retries.get(what, 0) + 1


def submit(port, key, seed, stats, deadline, duration_s=DURATION_S, ice=None):
    """POST through nginx until 201 (or the deadline): the job's id. Retries a refused
    or broken connection and 502/503 with the same key (replayed, never a second job)."""
    body = dict(JOB, seed=seed, duration_s=duration_s)
    if ice is not None:
        body["ice"] = ice
    while True:
        assert time.monotonic() < deadline, f"{key}: not accepted in time ({stats.retries})"
        try:
            status, hdrs, data = request(port, "POST", "/v1/jobs", body,
                                         {"Idempotency-Key": key}, timeout=15)
        except (OSError, http.client.HTTPException):
            stats.count("conn")
            time.sleep(0.2)
            continue
        if status == 201:
            return int(json.loads(data)["id"])
        assert status in (502, 503), f"{key}: POST answered {status}: {data[:300]!r}"
        if status == 503:
            assert "retry-after" in hdrs, f"{key}: a 503 without Retry-After"
        stats.count(status)
        time.sleep(0.2)


def get_json(port, path, timeout=30):
    status, _, data = request(port, "GET", path, timeout=timeout)
    return status, (json.loads(data) if data and status == 200 else None)


def wait_all(port, ids, timeout):
    """Polls the jobs through nginx until every one is finished; returns them by id."""
    deadline = time.monotonic() + timeout
    done = {}
    pending = set(ids)
    while pending:
        assert time.monotonic() < deadline, \
            f"{len(pending)} jobs unfinished after {timeout}s, e.g. {sorted(pending)[:5]}"
        for jid in sorted(pending):
            try:
                status, job = get_json(port, f"/v1/jobs/{jid}", timeout=10)
            except (OSError, http.client.HTTPException):
                break
            if status == 200 and job["status"] in ("successful", "failed", "dismissed"):
                done[jid] = job
                pending.discard(jid)
        if pending:
            time.sleep(0.3)
    return done


def stamp_s(iso):
    return datetime.datetime.strptime(iso, "%Y-%m-%dT%H:%M:%S.%fZ").replace(
        tzinfo=datetime.timezone.utc).timestamp()


def check_results(port, pg, jobs):
    """Every job successful with its full results; one result row per job in the store."""
    for jid, job in jobs.items():
        assert job["status"] == "successful", f"job {jid}: {job['status']} {job.get('message')}"
        status, summary = get_json(port, f"/v1/jobs/{jid}/summary")
        assert status == 200 and summary, f"job {jid}: summary {status}"
        status, series = get_json(port, f"/v1/jobs/{jid}/series")
        assert status == 200, f"job {jid}: series {status}"
        lengths = {name: len(v) for name, v in series["data"].items()}
        samples = int(round(job["scenario"]["duration_s"] / INTERVAL_S)) + 1
        assert series["samples"] == samples and len(lengths) == len(series["channels"]) > 1 \
            and set(lengths.values()) == {samples}, f"job {jid}: series {lengths}, not {samples}"
        for k in range(FRAMES):
            status, _, svg = request(port, "GET", f"/v1/jobs/{jid}/frames/{k}.svg")
            assert status == 200 and b"<svg" in svg[:300], f"job {jid}: frame {k}: {status}"
    ids = ",".join(str(j) for j in jobs)
    rows = pg.sql(f"SELECT (SELECT count(*) FROM job_summaries WHERE job_id IN ({ids})),"
                  f" (SELECT count(DISTINCT job_id) FROM job_series WHERE job_id IN ({ids})),"
                  f" (SELECT count(*) FROM job_frames WHERE job_id IN ({ids}))")
    summaries, with_series, frames = (int(x) for x in rows[0])
    assert summaries == len(jobs), f"{summaries} summary rows for {len(jobs)} jobs"
    assert with_series == len(jobs), f"{with_series} jobs with series for {len(jobs)}"
    assert frames == FRAMES * len(jobs), f"{frames} frame rows for {len(jobs)} jobs"


def metric(port, name):
    status, _, data = request(port, "GET", "/metrics", timeout=10)
    assert status == 200
    for line in data.decode().splitlines():
        if line.startswith(name + " "):
            return float(line.split()[-1])
    return 0.0


def main():
    pg = PgCluster()
    why = pg.why_not()
    nginx = nginx_binary()
    if why is None and nginx is None:
        why = "nginx is not installed (scripts/setup.sh --test installs it)"
    if why:
        print(f"SKIP: {why}")
        return SKIP
    prefix = tempfile.mkdtemp(prefix="icedem-multi-nginx-")
    os.chmod(prefix, 0o755)
    nginx_proc = None
    try:
        pg.start_first()
        log(f"PostgreSQL on {pg.dir} port {pg.port}")
        servers = []
        for k in (1, 2, 3):
            s = Server(ICEDEM, "unused")
            s.argv = [ICEDEM, "serve", "--port", "0", "--store", pg.url(), "--workers",
                      str(WORKERS), "--lease-seconds", str(LEASE_S), "--server-id", f"s{k}",
                      "--quiet"]
            servers.append(s.start(timeout=60))
        ports = [s.port for s in servers]
        nport = free_port()
        conf = os.path.join(prefix, "nginx.conf")
        with open(conf, "w") as f:
            f.write(render(open(NGINX_CONF).read(), nport, ports, prefix))
        nginx_proc = subprocess.Popen([nginx, "-p", prefix + "/", "-c", conf, "-g", "daemon off;"],
                                      stderr=open(os.path.join(prefix, "stderr"), "w"))
        _started.append(nginx_proc)
        deadline = time.monotonic() + 20
        while True:
            try:
                if request(nport, "GET", "/v1/health/ready", timeout=2)[0] == 200:
                    break
            except OSError:
                pass
            assert time.monotonic() < deadline and nginx_proc.poll() is None, \
                open(os.path.join(prefix, "stderr")).read()
            time.sleep(0.1)
        log(f"3 servers on ports {ports}, nginx on {nport}")

        # ---- 1. 300 jobs from 8 threads, one server killed in the middle ----
        stats = Stats()
        t0 = time.monotonic()
        submit_deadline = t0 + 60
        keys = [f"multi-{k}" for k in range(JOBS)]
        accepted = {}
        killed = {}

        def client(c):
            for k in range(c, JOBS, CLIENTS):
                accepted[keys[k]] = submit(nport, keys[k], 1000 + k, stats, submit_deadline)

        def killer():
            # Once a third of the jobs are in and s2 has runs going (its workers are busy
            # while the queue is long): kill it, and read what it held from the store.
            # s2 is stopped (SIGSTOP) before the store is read, so that what it holds
            # cannot change between the read and the kill: a short job read as running
            # could otherwise finish in between, and the server would die holding nothing
            # (the CI run of 2aeac43 failed so). While it holds nothing it is let go on.
            while len(accepted) < JOBS // 3:
                time.sleep(0.02)
            s2 = servers[1].proc
            deadline = time.monotonic() + 20
            while True:
                s2.send_signal(signal.SIGSTOP)
                held = pg.sql("SELECT count(*) FROM jobs WHERE status = 'running' "
                              "AND lease_owner LIKE 's2/%'")
                if int(held[0][0]) > 0 or time.monotonic() > deadline:
                    break
                s2.send_signal(signal.SIGCONT)
                time.sleep(0.05)
            s2.send_signal(signal.SIGKILL)
            s2.wait()
            killed["at"] = time.time()
            # Read again after the kill: a commit s2 had already sent when it was stopped
            # may still land, and only what stays running was stranded.
            killed["jobs"] = {int(r[0]): r[1] for r in pg.sql(
                "SELECT id, lease_expiry FROM jobs WHERE status = 'running' "
                "AND lease_owner LIKE 's2/%'")}

        with concurrent.futures.ThreadPoolExecutor(CLIENTS + 1) as pool:
            futures = [pool.submit(client, c) for c in range(CLIENTS)] + [pool.submit(killer)]
            for fu in futures:
                fu.result()
        t_submitted = time.monotonic() - t0
        log(f"{len(accepted)} accepted in {t_submitted:.1f}s; retries {stats.retries}; "
            f"s2 killed holding jobs {sorted(killed['jobs'])}")
        assert len(accepted) == JOBS
        ids = list(accepted.values())
        assert len(set(ids)) == JOBS, "two keys got one job, or a key two jobs"
        assert killed["jobs"], "s2 ran nothing when it was killed"
        jobs = wait_all(nport, ids, timeout=150)
        elapsed = time.monotonic() - t0
        log(f"all {JOBS} finished {elapsed:.1f}s after the first submission "
            f"({JOBS / elapsed:.1f} jobs/s through nginx, 3 then 2 servers x {WORKERS} workers)")
        stored = int(pg.sql("SELECT count(*) FROM jobs")[0][0])
        assert stored == JOBS, f"the store holds {stored} jobs for {JOBS} keys"
        check_results(nport, pg, jobs)
        for jid, expiry in killed["jobs"].items():
            j = jobs[jid]
            assert j["attempts"] >= 2, f"job {jid} of the killed server: attempts {j['attempts']}"
            assert stamp_s(j["finished"]) >= stamp_s(expiry) - 0.05, \
                f"job {jid} finished at {j['finished']}, before its lease ran out ({expiry})"
        others = [jid for jid in ids if jid not in killed["jobs"]]
        twice = [jid for jid in others if jobs[jid]["attempts"] != 1]
        assert not twice, f"jobs the killed server did not hold ran again: {twice[:10]}"
        survivors = [servers[0], servers[2]]
        runs = sum(metric(s.port, 'icedem_job_runs_total{outcome="successful"}') for s in survivors)
        assert runs >= len(killed["jobs"]), f"survivors ran {runs} jobs"
        log(f"phase 1 ok: survivors finished s2's {len(killed['jobs'])} jobs after its lease; "
            f"survivors ran {runs:.0f} of {JOBS}")

        # ---- 2. the database restarts while jobs run ----
        # Longer runs, so that some are still unfinished when the database goes, submitted
        # from the 8 clients at once: a dense pack (90% over the default field, some 1,200
        # floes) for LONG_S, about a second of simulation each in the release build and
        # more under the sanitizers. (Not the short job run longer: its small field drifts
        # empty, so that 200 times its duration took 8 ms, and the batch could be done
        # before the count below.)
        batch = {}
        stats2 = Stats()
        with concurrent.futures.ThreadPoolExecutor(CLIENTS) as pool:
            futures = {f"restart-{k}": pool.submit(submit, nport, f"restart-{k}", 5000 + k,
                                                   stats2, time.monotonic() + 30, LONG_S,
                                                   {"concentration": 0.9})
                       for k in range(20)}
            batch = {key: fu.result() for key, fu in futures.items()}
        ids_sql = ",".join(str(j) for j in batch.values())
        unfinished = int(pg.sql(f"SELECT count(*) FROM jobs WHERE id IN ({ids_sql}) "
                                "AND status IN ('accepted', 'running')")[0][0])
        assert unfinished > 0, "the batch was done before the database stopped: no test"
        pg.stop("immediate")
        log(f"database stopped (immediate) with {unfinished} of {len(batch)} jobs unfinished")
        down_until = time.monotonic() + 4
        saw_ready_503 = False
        while time.monotonic() < down_until:
            status, hdrs, data = request(nport, "POST", "/v1/jobs", dict(JOB, seed=1),
                                         {"Idempotency-Key": "while-down"}, timeout=15)
            assert status == 503, f"a submission with the database down answered {status}: {data!r}"
            assert hdrs.get("retry-after", "").isdigit(), f"503 without Retry-After: {hdrs}"
            for s in survivors:
                assert s.alive(), f"{s.argv[-2]} died with the database down:\n{s.output()}"
                assert request(s.port, "GET", "/v1/health/live", timeout=5)[0] == 200
                saw_ready_503 |= request(s.port, "GET", "/v1/health/ready", timeout=10)[0] == 503
            time.sleep(0.3)
        assert saw_ready_503, "ready never said 503 with the database down"
        pg.start()
        t_back = time.monotonic()
        log("database started again")
        for s in survivors:
            while request(s.port, "GET", "/v1/health/ready", timeout=10)[0] != 200:
                assert time.monotonic() < t_back + 30, "a server did not reconnect within 30 s"
                time.sleep(0.1)
        log(f"both servers ready {time.monotonic() - t_back:.1f}s after the database came back")
        after = {f"after-{k}": submit(nport, f"after-{k}", 9000 + k, stats2, time.monotonic() + 30)
                 for k in range(10)}
        ids2 = list(batch.values()) + list(after.values())
        jobs2 = wait_all(nport, ids2, timeout=120)
        check_results(nport, pg, jobs2)
        for s in survivors:
            assert s.alive(), s.output()
        rerun = sum(1 for j in jobs2.values() if j["attempts"] > 1)
        log(f"phase 2 ok: {len(ids2)} jobs complete across the database restart "
            f"({rerun} ran again after losing their lease; submissions retried: {stats2.retries})")
        for s in survivors:
            assert s.stop() == 0, s.output()
        print(f"PASS: {JOBS} jobs through nginx on 3 servers, one killed; a database restart")
        return 0
    finally:
        if nginx_proc and nginx_proc.poll() is None:
            nginx_proc.send_signal(signal.SIGQUIT)
            try:
                nginx_proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                nginx_proc.kill()
        for p in _started:
            if p.poll() is None:
                p.kill()
                p.wait()
        pg.remove()
        shutil.rmtree(prefix, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
