#!/usr/bin/env bash
# A long series leaves the server streamed (Transfer-Encoding: chunked, a piece at a
# time) and its bytes are those `icedem run` writes for the same job (CSV); the JSON
# form holds the same numbers; If-None-Match gets 304 and HEAD the head only. A short
# selection still goes out whole with Content-Length.
set -euo pipefail
icedem=$1
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 60 s of a small field sampled every 5 ms: 12,001 rows, about 2 MB of CSV.
"$icedem" presets kulluk | python3 -c '
import json, sys
j = json.load(sys.stdin)
j["duration_s"] = 60
j["output"] = {"interval_s": 0.005, "frames": 0, "line_tensions": False}
j["ice"]["field_length_m"] = 400
j["ice"]["field_width_m"] = 400
json.dump(j, sys.stdout)' >"$work/job.json"
"$icedem" run "$work/job.json" --out "$work/run" >/dev/null 2>&1 || fail "icedem run exited $?"

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
"$icedem" serve --port "$port" --db :memory: --workers 1 --quiet >"$work/out" 2>"$work/err" &
pid=$!
base="http://127.0.0.1:$port"
for _ in $(seq 100); do curl -fsS "$base/v1/health" >/dev/null 2>&1 && break; sleep 0.05; done
loc=$(curl -fsS -D - -o /dev/null -X POST -H 'Content-Type: application/json' \
  --data-binary @"$work/job.json" "$base/v1/jobs" | tr -d '\r' | awk 'tolower($1)=="location:"{print $2}')
[ -n "$loc" ] || fail "no Location from the POST"
for _ in $(seq 600); do
  st=$(curl -fsS "$base$loc" | python3 -c 'import json,sys; print(json.load(sys.stdin)["status"])')
  [ "$st" = successful ] && break
  [ "$st" = failed ] && fail "the job failed"
  sleep 0.1
done
[ "$st" = successful ] || fail "the job did not finish: $st"

curl -fsS -D "$work/csv.h" "$base$loc/series?format=csv" -o "$work/series.csv"
tr -d '\r' <"$work/csv.h" | grep -qi '^transfer-encoding: chunked' || fail "CSV not chunked: $(cat "$work/csv.h")"
cmp -s "$work/series.csv" "$work/run/series.csv" || fail "the streamed CSV differs from icedem run's"
curl -fsS -D "$work/json.h" "$base$loc/series" -o "$work/series.json"
tr -d '\r' <"$work/json.h" | grep -qi '^transfer-encoding: chunked' || fail "JSON not chunked"
python3 - "$work/series.json" "$work/run/series.csv" <<'PY' || fail "the JSON and CSV numbers differ"
import csv, json, sys
doc = json.load(open(sys.argv[1]))
rows = list(csv.reader(open(sys.argv[2])))
head, body = rows[0], rows[1:]
assert doc["channels"] == head and doc["samples"] == len(body) == 12001, (doc["channels"], doc["samples"])
for c, name in enumerate(head):
    assert doc["data"][name] == [float(r[c]) for r in body], name
PY
tag=$(tr -d '\r' <"$work/json.h" | awk 'tolower($1)=="etag:"{print $2}')
code=$(curl -s -o /dev/null -w '%{http_code}' -H "If-None-Match: $tag" "$base$loc/series")
[ "$code" = 304 ] || fail "If-None-Match gave $code"
head_tag=$(curl -s -I "$base$loc/series" | tr -d '\r' | awk 'tolower($1)=="etag:"{print $2}')
[ -n "$tag" ] && [ "$head_tag" = "$tag" ] || fail "HEAD's ETag '$head_tag' is not GET's '$tag'"
curl -fsS -D "$work/small.h" "$base$loc/series?channels=t_s&every=1000" -o "$work/small.json"
tr -d '\r' <"$work/small.h" | grep -qi '^content-length:' || fail "a short selection was not sent whole"
echo "PASS"
