#!/usr/bin/env python3
"""`icedem study`: a small sweep run locally gives the results table of its runs: each
maximum equals the same job's `icedem run` summary, the table does not depend on the
thread count, the report and plots are written, and a bad study is refused with its
path.

    study_test.py ICEDEM
"""
import json
import os
import subprocess
import sys
import tempfile

ICEDEM = sys.argv[1]
BASE = {"type": "moored", "duration_s": 40, "output": {"interval_s": 1.0, "frames": 0},
        "ice": {"field_length_m": 400, "field_width_m": 400}}
STUDY = {"name": "c sweep", "base": BASE,
         "axes": [{"path": "/ice/concentration", "values": [0.3, 0.6]}], "seeds": [4, 9],
         "exposure_s": 3600}
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "sweep.json")
    with open(path, "w") as f:
        json.dump(STUDY, f)
    tables = []
    for threads in ["1", "2"]:
        out = os.path.join(tmp, "out" + threads)
        r = subprocess.run([ICEDEM, "study", path, "--out", out, "--threads", threads],
                           capture_output=True, text=True, timeout=300)
        check(r.returncode == 0, f"study --threads {threads} exit {r.returncode}: {r.stderr}")
        with open(os.path.join(out, "results.json")) as f:
            tables.append(f.read())
        for name in ["study.json", "results.csv", "report.md",
                     "plots/ice_concentration-ice_load_n.svg"]:
            check(os.path.exists(os.path.join(out, name)), f"{name} not written")
    check(tables[0] == tables[1], "the table differs between 1 and 2 threads")
    table = json.loads(tables[0])
    check(len(table["rows"]) == 2, f"rows: {len(table['rows'])}")
    check(table["seeds"] == [4, 9], f"seeds: {table['seeds']}")
    # Point 1 (c = 0.6), seed 9: the same job by `icedem run`.
    job = json.loads(json.dumps(BASE))
    job["ice"]["concentration"] = 0.6
    job["seed"] = 9
    job_path = os.path.join(tmp, "job.json")
    with open(job_path, "w") as f:
        json.dump(job, f)
    r = subprocess.run([ICEDEM, "run", job_path, "--out", os.path.join(tmp, "job")],
                       capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"run exit {r.returncode}: {r.stderr}")
    with open(os.path.join(tmp, "job", "summary.json")) as f:
        summary = json.load(f)
    row = table["rows"][1]
    check(row["point"] == {"/ice/concentration": 0.6}, f"point: {row['point']}")
    check(row["maxima"]["ice_load_n"][1] == summary["ice_load"]["max_n"],
          f"ice maximum {row['maxima']['ice_load_n'][1]} != run's {summary['ice_load']['max_n']}")
    check(row["maxima"]["offset_m"][1] == summary["offset"]["max_m"], "offset maximum")
    stats = row["stats"]["ice_load_n"]
    maxima = row["maxima"]["ice_load_n"]
    check(abs(stats["mean"] - sum(maxima) / 2) <= 1e-9 * abs(stats["mean"]), "mean")
    check(abs(row["exposure_over_run"] - 3600 / 40) < 1e-12, "exposure over run")
    # A bad study: exit 2, the path of the bad value on stderr, nothing run.
    bad = dict(STUDY, axes=[{"path": "/ice/concentration", "values": [0.3, 2]}])
    r = subprocess.run([ICEDEM, "study", "-"], input=json.dumps(bad), capture_output=True,
                       text=True, timeout=60)
    check(r.returncode == 2, f"bad study exit {r.returncode}")
    check("/axes/0/values/1" in r.stderr, f"bad study stderr: {r.stderr}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ok")
