#!/bin/sh
# Regression check for api/: the answers (resolved documents, every 422 message and
# path) of a corpus of requests, and `icedem presets NAME`, from two builds must be
# byte-identical. Usage:
#   check_corpus.sh OLD_CORPUS_BIN OLD_ICEDEM NEW_CORPUS_BIN NEW_ICEDEM
# where *_CORPUS_BIN is scenario_corpus.cc built against that tree's icedem_api.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in moored towed impact; do
  echo "{\"type\": \"$t\"}" >"$work/$t.req"
done
printf '{"type": "moored"}\n' >"$work/m.jsonl"
"$1" "$work/m.jsonl" | sed 1d >"$work/moored.json"
printf '{"type": "towed"}\n' >"$work/t.jsonl"
"$1" "$work/t.jsonl" | sed 1d >"$work/towed.json"
printf '{"type": "impact"}\n' >"$work/i.jsonl"
"$1" "$work/i.jsonl" | sed 1d >"$work/impact.json"
python3 "$here/make_requests.py" "$work/moored.json" "$work/towed.json" "$work/impact.json" \
  >"$work/requests.jsonl"
for side in old new; do
  if [ "$side" = old ]; then bin=$1 cli=$2; else bin=$3 cli=$4; fi
  "$bin" "$work/requests.jsonl" >"$work/$side.txt"
  "$cli" presets >>"$work/$side.txt"
  for p in kulluk hsva timco; do "$cli" presets "$p" >>"$work/$side.txt"; done
done
echo "$(wc -l <"$work/requests.jsonl") requests, $(wc -c <"$work/old.txt") bytes of answers"
if cmp -s "$work/old.txt" "$work/new.txt"; then
  echo "corpus identical"
else
  diff "$work/old.txt" "$work/new.txt" | head -40
  echo "corpus DIFFERS"
  exit 1
fi
