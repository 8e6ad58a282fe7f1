#!/usr/bin/env bash
# Submit one icedem job, follow its progress, download its series as CSV and print
# the summary's maxima. Needs only curl and python3.
#
#   clients/curl/submit-and-wait.sh                 # a small built-in moored job (seconds)
#   clients/curl/submit-and-wait.sh my-job.json     # your scenario (see docs/api.md)
#   clients/curl/submit-and-wait.sh - < my-job.json # from standard input
#
# Environment:
#   ICEDEM_URL   the service (default http://127.0.0.1:8080)
#   OUT_DIR      where the CSV series and summary JSON go (default: .)
#   TIMEOUT_S    give up waiting after this many seconds (default 3600)
#
# Exit status: 0 when the job succeeded; 1 with the service's problem text on any
# error (invalid scenario, failed or dismissed job, unreachable service); 2 on usage.
set -euo pipefail

ICEDEM_SCRIPT=submit-and-wait
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=clients/curl/lib.sh
. "$(dirname "$0")/lib.sh"
OUT_DIR=${OUT_DIR:-.}
TIMEOUT_S=${TIMEOUT_S:-3600}

if [ $# -gt 1 ] || [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then
  usage
  exit 2
fi

# A moored job on the Kulluk-like floater in a 400 m x 400 m field, 5 minutes of drift.
if [ $# -eq 0 ]; then
  cat >"$work/scenario.json" <<'JSON'
{
  "type": "moored",
  "duration_s": 300,
  "ice": {"concentration": 0.6, "field_length_m": 400, "field_width_m": 400},
  "output": {"interval_s": 1.0, "frames": 3}
}
JSON
elif [ "$1" = "-" ]; then
  cat >"$work/scenario.json"
else
  [ -r "$1" ] || { echo "submit-and-wait: cannot read $1" >&2; exit 2; }
  cp "$1" "$work/scenario.json"
fi

fetch 201 POST /v1/jobs "$work/job.json" "submitting the job" \
  -H 'Content-Type: application/json' --data-binary @"$work/scenario.json"
id=$(json "$work/job.json" 'd["id"]')
echo "submitted job $id: $URL/v1/jobs/$id"

# poll SECONDS: the job's status and progress (for follow, lib.sh); without a
# terminal a line per status change or 10%.
poll() {
  fetch 200 GET "/v1/jobs/$id" "$work/job.json" "polling job $id"
  local percent
  read -r status percent < <(json "$work/job.json" '"%s %d" % (d["status"], int(100 * d["progress"]))')
  line="job $id: $status $percent% ($1 s)"
  key="$status $((percent / 10))"
}
follow poll 60 0.5 "job $id" "DELETE $URL/v1/jobs/$id to cancel"

if [ "$status" != successful ]; then
  if [ "$(json "$work/job.json" '"problem" in d')" = True ]; then
    echo "submit-and-wait: job $id is $status:" >&2
    show_problem "$work/job.json"
  else
    echo "submit-and-wait: job $id is $status ($(json "$work/job.json" 'd["message"]')); it has no result" >&2
  fi
  exit 1
fi

mkdir -p "$OUT_DIR"
csv="$OUT_DIR/icedem-job-$id-series.csv"
summary="$OUT_DIR/icedem-job-$id-summary.json"
fetch 200 GET "/v1/jobs/$id/series" "$work/series.csv" "the series" -H 'Accept: text/csv'
mv "$work/series.csv" "$csv"  # only a complete answer becomes the CSV
fetch 200 GET "/v1/jobs/$id/summary" "$summary" "the summary"

echo "series:  $csv ($(($(wc -l <"$csv") - 1)) rows)"
echo "summary: $summary"
python3 - "$summary" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
def load(name, label):
    if name in s:
        print("%-18s %14.0f N  (mean %.0f N, p99 %.0f N)" % (label, s[name]["max_n"], s[name]["mean_n"], s[name]["p99_n"]))
load("ice_load", "max ice load:")
load("mooring_load", "max mooring load:")
load("tow_load", "max tow load:")
if "offset" in s:
    print("%-18s %14.3f m" % ("max offset:", s["offset"]["max_m"]))
if "impact" in s:
    print("impacts: %d, F = %.4g E^%.3f (MN, GJ)" % (len(s["impact"]["impacts"]), s["impact"]["coefficient"], s["impact"]["exponent"]))
PY
