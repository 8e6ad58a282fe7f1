#!/usr/bin/env bash
# Submit an icedem study (a sweep and its seeds, docs/studies.md), follow it until every
# job has finished, and download its results table and plots. Needs only curl and python3.
#
#   clients/curl/study.sh study.json results/    # results/results.json, results.csv and
#                                                # plot-<field>.svg for each varied field
#   clients/curl/study.sh - results/ < study.json
#
# A study file, e.g. the concentration sweep of the paper on a reduced field:
#   {"base": {"type": "moored", "duration_s": 1200,
#             "ice": {"field_length_m": 600, "field_width_m": 500}},
#    "axes": [{"path": "/ice/concentration", "values": [0.2, 0.4, 0.6, 0.8]}],
#    "seeds": 3}
# or a study preset: {"preset": "table3", "seeds": 1}.
#
# Environment:
#   ICEDEM_URL       the service (default http://127.0.0.1:8080)
#   ICEDEM_TOKEN     a bearer token, for servers started with --tokens
#   IDEMPOTENCY_KEY  sent with the submission: running the script again with the same
#                    key and file follows the first study instead of queuing a new one
#   TIMEOUT_S        give up waiting after this many seconds (default 7200)
#
# Exit status: 0 when every job of the study succeeded; 1 with the service's problem
# text otherwise (the results of a failed study are still downloaded); 2 on usage.
set -euo pipefail

ICEDEM_SCRIPT=study
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# shellcheck source=clients/curl/lib.sh
. "$(dirname "$0")/lib.sh"
TIMEOUT_S=${TIMEOUT_S:-7200}

if [ $# -ne 2 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  usage
  exit 2
fi
if [ "$1" = "-" ]; then
  cat >"$work/study.json"
else
  [ -r "$1" ] || { echo "study: cannot read $1" >&2; exit 2; }
  cp "$1" "$work/study.json"
fi
out_dir=$2

key_args=()
[ -n "${IDEMPOTENCY_KEY:-}" ] && key_args=(-H "Idempotency-Key: $IDEMPOTENCY_KEY")
fetch 201 POST /v1/studies "$work/st.json" "submitting the study" \
  -H 'Content-Type: application/json' "${key_args[@]}" --data-binary @"$work/study.json"
id=$(json "$work/st.json" 'd["id"]')
echo "study $id: $(json "$work/st.json" 'd["jobs"]') jobs, $URL/v1/studies/$id"

# Follow it: the status, the jobs done, the progress and the service's ETA.
# poll SECONDS: for follow (lib.sh); without a terminal a line when a job finishes or
# the status changes (the ETA left out of the key).
poll() {
  local progress
  fetch 200 GET "/v1/studies/$id" "$work/st.json" "polling study $id"
  read -r status progress < <(json "$work/st.json" '"%s %d of %d jobs done, %d%%%s" % (d["status"],
    sum(d["counts"].get(k, 0) for k in ("successful", "failed", "dismissed")), d["jobs"],
    int(100 * d["progress"]), "" if d["status"] in ("successful", "failed", "dismissed") else
    ", ETA unknown" if d["eta_s"] is None else ", ETA %.0f s" % d["eta_s"])')
  line="study $id: $status, $progress ($1 s)"
  key=${line%%, ETA*}
}
follow poll 78 1 "study $id" "DELETE $URL/v1/studies/$id to dismiss it"

mkdir -p "$out_dir"
fetch 200 GET "/v1/studies/$id/results" "$work/results.json" "the results"
fetch 200 GET "/v1/studies/$id/results?format=csv" "$work/results.csv" "the results as CSV"
mv "$work/results.json" "$work/results.csv" "$out_dir/"  # only complete answers land there
echo "results: $out_dir/results.json, $out_dir/results.csv"

# One plot per varied field (its pointer, /ice/concentration, becomes
# plot-ice-concentration.svg); a plot the service refuses is said so and skipped.
json "$out_dir/results.json" '"\n".join(d["fields"])' >"$work/fields"
while read -r field; do
  [ -n "$field" ] || continue
  name=$(printf '%s' "${field#/}" | tr '/' '-' | tr -c 'A-Za-z0-9_.-' '_')
  query=$(python3 -c 'import sys, urllib.parse; print(urllib.parse.quote(sys.argv[1], safe=""))' "$field")
  code=$(request GET "/v1/studies/$id/plot.svg?x=$query" "$work/plot.svg")
  if [ "$code" = 200 ]; then
    mv "$work/plot.svg" "$out_dir/plot-$name.svg"
    echo "plot:    $out_dir/plot-$name.svg"
  else
    echo "study: no plot against $field (HTTP $code):" >&2
    show_problem "$work/plot.svg"
  fi
done <"$work/fields"

if [ "$status" != successful ]; then
  counts=$(json "$work/st.json" '", ".join("%d %s" % (n, s) for s, n in sorted(d["counts"].items()) if n)')
  echo "study: study $id is $status ($counts); its failed jobs: $URL/v1/jobs?study=$id&status=failed" >&2
  exit 1
fi
