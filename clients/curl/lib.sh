# Shared by the curl scripts in this folder: source it after setting ICEDEM_SCRIPT
# (the script's name, for messages) and `work` (a scratch directory). Needs curl and
# python3. Reads ICEDEM_URL (default http://127.0.0.1:8080).

URL=${ICEDEM_URL:-http://127.0.0.1:8080}
URL=${URL%/}

# ICEDEM_TOKEN, when set, goes out as `Authorization: Bearer ...` on every request
# (servers started with --tokens). curl reads the header from a private file, so the
# token never appears on a command line (ps).
AUTH_ARGS=()
if [ -n "${ICEDEM_TOKEN:-}" ]; then
  (umask 077 && printf 'Authorization: Bearer %s\n' "$ICEDEM_TOKEN" >"$work/auth.header")
  AUTH_ARGS=(-H "@$work/auth.header")
fi

# show_problem FILE: prints a problem+json body (or a failed job's problem, or any
# other error body) readably on stderr.
show_problem() {
  python3 - "$1" >&2 <<'PY' || cat "$1" >&2
import json, sys
raw = open(sys.argv[1], encoding="utf-8", errors="replace").read()
try:
    p = json.loads(raw)
except ValueError:
    print(raw.strip() or "(empty answer)")
    sys.exit(0)
if not isinstance(p, dict):
    print(raw.strip()); sys.exit(0)
p = p.get("problem", p)  # a failed job carries its problem
print("%s %s (%s): %s" % (p.get("status", ""), p.get("title", ""), p.get("type", ""), p.get("detail", "")))
for e in p.get("errors", []):
    print("  %s: %s" % (e.get("path"), e.get("message")))
PY
}

# request METHOD PATH OUTFILE [curl args...]: prints the HTTP status code; on a
# transport failure explains and exits 1.
request() {
  local method=$1 path=$2 out=$3
  shift 3
  local code
  if ! code=$(curl -sS -X "$method" -o "$out" -w '%{http_code}' "${AUTH_ARGS[@]}" "$@" "$URL$path" 2>"$work/curl.err"); then
    echo "$ICEDEM_SCRIPT: cannot reach $URL ($(tr -d '\n' <"$work/curl.err")); is 'icedem serve' running?" >&2
    exit 1
  fi
  echo "$code"
}

# fetch WANT METHOD PATH OUTFILE WHAT [curl args...]: request(), and when the status
# is not WANT, says "WHAT gave HTTP <code>" with the service's problem and exits 1.
fetch() {
  local want=$1 method=$2 path=$3 out=$4 what=$5
  shift 5
  local code
  code=$(request "$method" "$path" "$out" "$@")
  if [ "$code" != "$want" ]; then
    echo "$ICEDEM_SCRIPT: $what gave HTTP $code:" >&2
    show_problem "$out"
    exit 1
  fi
}

# json FILE EXPR: evaluates a Python expression on the JSON document `d`.
json() { python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"; }

# follow POLL WIDTH PAUSE_S WHAT HINT: calls the function POLL (with the seconds waited
# so far) every PAUSE_S seconds until the `status` it sets is final (successful,
# failed, dismissed). POLL also sets `line`, what to show, and `key`: on a terminal
# the line is rewritten in place (WIDTH columns), otherwise it is printed whenever the
# key changes. After TIMEOUT_S seconds says "WHAT still <status> ...; it goes on
# (HINT)" and exits 1.
follow() {
  local poll=$1 width=$2 pause=$3 what=$4 hint=$5
  local tty=0 start=$SECONDS last=""
  [ -t 2 ] && tty=1
  while true; do
    "$poll" $((SECONDS - start))
    if [ "$tty" = 1 ]; then
      printf '\r%-*s' "$width" "$line" >&2
    elif [ "$key" != "$last" ]; then
      echo "$line" >&2
    fi
    last=$key
    case "$status" in
      successful | failed | dismissed) break ;;
    esac
    if [ $((SECONDS - start)) -ge "$TIMEOUT_S" ]; then
      [ "$tty" = 1 ] && echo >&2
      echo "$ICEDEM_SCRIPT: $what still $status after $TIMEOUT_S s; it goes on ($hint)" >&2
      exit 1
    fi
    sleep "$pause"
  done
  if [ "$tty" = 1 ]; then echo >&2; fi
}

# usage: prints the calling script's header comment (from its second line to the
# first line that is not a comment).
usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }
