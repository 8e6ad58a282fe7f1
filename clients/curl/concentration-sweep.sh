#!/usr/bin/env bash
# The paper's concentration sweep for the moored floater: ice concentration 0.2 to
# 0.9 in steps of 0.1, everything else as the kulluk preset. Submits the eight jobs
# at once (the service runs them on its workers), follows them, and writes a table
# of the maximum ice and mooring loads. Needs only curl and python3.
#
#   clients/curl/concentration-sweep.sh            # reduced: 600 m x 500 m field, 1200 s
#                                                  # (2.2 s of CPU in all: ~2 s on 2 workers)
#   FULL=1 clients/curl/concentration-sweep.sh     # the paper's: full 1560 m x 1180 m field,
#                                                  # 3000 s (73 s of CPU: ~1 min on 2 workers)
#   (release build; docs/api.md, "Clients", has the measurement)
#
# Environment:
#   ICEDEM_URL   the service (default http://127.0.0.1:8080)
#   FULL         1 for the paper's full field and duration
#   OUT          the table, tab-separated (default concentration-sweep.tsv); a Markdown
#                version of it is printed on standard output
#   SWEEP_TAG    part of the jobs' Idempotency-Keys: running the sweep again with the
#                same tag gets the same jobs back instead of queuing new ones; change
#                it to run them again (default: none)
#   TIMEOUT_S    give up waiting after this many seconds (default 7200)
#
# Exit status: 0 when every job succeeded; 1 with the problem text otherwise.
set -euo pipefail

ICEDEM_SCRIPT=concentration-sweep
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=clients/curl/lib.sh
. "$(dirname "$0")/lib.sh"
FULL=${FULL:-0}
OUT=${OUT:-concentration-sweep.tsv}
SWEEP_TAG=${SWEEP_TAG:-}
TIMEOUT_S=${TIMEOUT_S:-7200}
CONCENTRATIONS="0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9"

if [ $# -gt 0 ]; then
  usage
  exit 2
fi

# One scenario per concentration, and an Idempotency-Key from its content.
python3 - "$FULL" "$SWEEP_TAG" "$work" $CONCENTRATIONS <<'PY'
import hashlib, json, sys
full, tag, work, concentrations = sys.argv[1] == "1", sys.argv[2], sys.argv[3], sys.argv[4:]
for c in concentrations:
    scenario = {"type": "moored", "ice": {"concentration": float(c)},
                "output": {"interval_s": 1.0, "frames": 0}}
    if not full:
        # A smaller field and a shorter drift: the floater sees most of the field go
        # by, and the c = 0.9 job takes 0.45 s of CPU instead of 25 s.
        scenario["duration_s"] = 1200
        scenario["ice"].update({"field_length_m": 600, "field_width_m": 500})
    body = json.dumps(scenario, sort_keys=True)
    open("%s/job-%s.json" % (work, c), "w").write(body)
    digest = hashlib.sha256((tag + body).encode()).hexdigest()[:20]
    open("%s/key-%s" % (work, c), "w").write("concentration-sweep-" + digest)
PY

if [ "$FULL" = 1 ]; then
  echo "concentration sweep (full 1560 m x 1180 m field, 3000 s) on $URL"
else
  echo "concentration sweep (reduced: 600 m x 500 m field, 1200 s; FULL=1 for the paper's) on $URL"
fi

for c in $CONCENTRATIONS; do
  fetch 201 POST /v1/jobs "$work/submit-$c.json" "submitting the job for c = $c" \
    -H 'Content-Type: application/json' -H "Idempotency-Key: $(cat "$work/key-$c")" \
    --data-binary @"$work/job-$c.json"
done
# The job ids, in the order of $CONCENTRATIONS.
read -r -a ids < <(python3 - "$work" $CONCENTRATIONS <<'PY'
import json, sys
print(" ".join(json.load(open("%s/submit-%s.json" % (sys.argv[1], c)))["id"] for c in sys.argv[2:]))
PY
)
echo "jobs: ${ids[*]}"

# Follow every job until all have finished: fetch each unfinished job, then read them
# all with one python3 (which prints the status line, and "PENDING n" last).
tty=0
[ -t 2 ] && tty=1
start=$SECONDS
last=""
while true; do
  k=0
  for c in $CONCENTRATIONS; do
    id=${ids[$k]}
    k=$((k + 1))
    [ -f "$work/done-$id" ] && continue
    fetch 200 GET "/v1/jobs/$id" "$work/job-$id.json" "polling job $id"
  done
  python3 - "$work" "$CONCENTRATIONS" "${ids[@]}" >"$work/status" <<'PY'
import json, sys
work, concentrations, ids = sys.argv[1], sys.argv[2].split(), sys.argv[3:]
line, pending = [], 0
for n, job_id in enumerate(ids):
    d = json.load(open("%s/job-%s.json" % (work, job_id)))
    status = d["status"]
    if status in ("successful", "failed", "dismissed"):
        open("%s/done-%s" % (work, job_id), "w").write(status)
    else:
        pending += 1
    mark = {"successful": "ok", "accepted": "queued",
            "running": "%d%%" % int(100 * d["progress"])}.get(status, status)
    line.append("c=%s %s" % (concentrations[n], mark))
print("  ".join(line))
print("PENDING", pending)
PY
  line=$(head -1 "$work/status")
  pending=$(tail -1 "$work/status" | cut -d' ' -f2)
  if [ "$tty" = 1 ]; then
    printf '\r%s  (%d s)  ' "$line" "$((SECONDS - start))" >&2
  elif [ "$pending" = 0 ] || { [ "$line" != "$last" ] && [ $((SECONDS - ${lastprint:-0})) -ge 10 ]; }; then
    echo "$line  ($((SECONDS - start)) s)" >&2  # without a terminal: at most every 10 s
    last=$line
    lastprint=$SECONDS
  fi
  [ "$pending" = 0 ] && break
  if [ $((SECONDS - start)) -ge "$TIMEOUT_S" ]; then
    [ "$tty" = 1 ] && echo >&2
    echo "concentration-sweep: jobs still running after $TIMEOUT_S s: ${ids[*]}" >&2
    exit 1
  fi
  sleep 1
done
[ "$tty" = 1 ] && echo >&2

# The summaries of the successful jobs, then the table.
failed=0
k=0
for c in $CONCENTRATIONS; do
  id=${ids[$k]}
  k=$((k + 1))
  if [ "$(cat "$work/done-$id")" != successful ]; then
    echo "concentration-sweep: job $id (c = $c) is $(cat "$work/done-$id"):" >&2
    show_problem "$work/job-$id.json"
    failed=1
    continue
  fi
  fetch 200 GET "/v1/jobs/$id/summary" "$work/summary-$id.json" "the summary of job $id"
done
python3 - "$work" "$OUT" "$CONCENTRATIONS" "${ids[@]}" <<'PY'
import json, os, sys
work, out, concentrations, ids = sys.argv[1], sys.argv[2], sys.argv[3].split(), sys.argv[4:]
rows = []
for n, job_id in enumerate(ids):
    path = "%s/summary-%s.json" % (work, job_id)
    if os.path.exists(path):
        s = json.load(open(path))
        rows.append((concentrations[n], "%.0f" % s["ice_load"]["max_n"],
                     "%.0f" % s["mooring_load"]["max_n"], job_id))
with open(out, "w") as f:
    f.write("concentration\tmax_ice_load_n\tmax_mooring_load_n\tjob\n")
    for r in rows:
        f.write("\t".join(r) + "\n")
print("table: %s" % out)
print("| concentration | max ice load (N) | max mooring load (N) | job |")
print("|---:|---:|---:|---:|")
for r in rows:
    print("| %s | %s | %s | %s |" % r)
PY
exit "$failed"
