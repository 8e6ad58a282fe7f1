#!/usr/bin/env python3
"""Submit a small moored job to icedem, wait for it, print its maxima and first rows.

    icedem serve &                                  # in another terminal
    python3 clients/python/example.py               # or ICEDEM_URL=http://host:port ...

Exits 1 with the service's problem text when something goes wrong.
"""

import os
import sys

# The module beside this file; an installed one (pip install ./clients/python) does as well.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from icedem_client import Client, IcedemError  # noqa: E402

# The Kulluk-like floater of the reference case, in a smaller field for 5 minutes of
# drift: it runs in about a second. Everything not given takes the kulluk preset's value.
SCENARIO = {
    "type": "moored",
    "duration_s": 300,
    "ice": {"concentration": 0.6, "field_length_m": 400, "field_width_m": 400},
    "output": {"interval_s": 1.0, "frames": 3},
}


def show_progress(job):
    line = "\rjob %s: %-10s %3.0f%%" % (job["id"], job["status"], 100 * job["progress"])
    sys.stderr.write(line)
    if job["status"] in ("successful", "failed", "dismissed"):
        sys.stderr.write("\n")
    sys.stderr.flush()


def main():
    client = Client()  # $ICEDEM_URL or http://127.0.0.1:8080
    try:
        job = client.submit(SCENARIO)
        print("submitted job %s (%s/v1/jobs/%s)" % (job["id"], client.base_url, job["id"]))
        client.wait(job["id"], progress=show_progress, timeout=600)
        summary = client.summary(job["id"])
        print("max ice load:     %12.0f N" % summary["ice_load"]["max_n"])
        print("max mooring load: %12.0f N" % summary["mooring_load"]["max_n"])
        print("max offset:       %12.3f m" % summary["offset"]["max_m"])
        print("floes:            %12d" % summary["ice_field"]["floes"])
        channels = ["t_s", "ice_global_n", "mooring_global_n", "offset_x_m"]
        columns = client.series(job["id"], channels=channels)
        print("\nfirst rows of the series (%d samples):" % len(columns["t_s"]))
        print("  ".join("%16s" % c for c in channels))
        for row in list(zip(*(columns[c] for c in channels)))[:5]:
            print("  ".join("%16.6g" % v for v in row))
    except IcedemError as e:
        print("icedem: %s" % e, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
