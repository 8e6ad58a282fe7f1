#!/bin/sh
# The `icedem run` cases of docs/performance.md ("Runs of the kulluk preset"): the preset
# at 50% and 90% for 3000 s, and its field grown to 1,010 and 101,000 floes at 50%
# for 120 s (the field's length and width scaled, floe size and density kept), the
# large one also with numerics.spatial_order. Each case is a scenario file written
# from `icedem presets kulluk` (no frames) and run once as a whole process; the line
# printed gives its floes, steps, CPU and wall seconds (/usr/bin/time), the run's own
# stepping rate (summary numerics) and its floe-steps per CPU second.
#
# The cases of "Threads inside a step: where they pay": c90-300 (c = 0.9 for 300 s),
# f10k and f30k (10,100 floes for 120 s, 30,300 for 60 s) and their -ordered forms.
# THREADS=N in the environment runs every case with --threads N (default 1).
#
#   bench/preset_runs.sh [ICEDEM] [CASE ...]
#   (cases: c50 c90 f1k f100k f100k-ordered c90-300 f10k f10k-ordered f30k f30k-ordered)
set -eu
ICEDEM=${1:-build/release/server/icedem}
[ $# -gt 0 ] && shift
CASES=${*:-c50 c90 f1k f100k f100k-ordered}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
"$ICEDEM" presets kulluk > "$DIR/kulluk.json"
for c in $CASES; do
  python3 - "$DIR/kulluk.json" "$c" > "$DIR/$c.json" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
case = sys.argv[2]
s["output"]["frames"] = 0
# The preset's field holds 681.1 floes (by the cost estimate); grow it in both
# directions to the floe count asked for.
base = case[: -len("-ordered")] if case.endswith("-ordered") else case
grow = {"f1k": (1010, 120), "f100k": (101000, 120), "f10k": (10100, 120), "f30k": (30300, 60)}
if case == "c50":
    pass
elif case == "c90":
    s["ice"]["concentration"] = 0.9
elif case == "c90-300":
    s["ice"]["concentration"] = 0.9
    s["duration_s"] = 300
elif base in grow and case != "f1k-ordered":
    floes, duration_s = grow[base]
    f = math.sqrt(floes / 681.096)
    s["ice"]["field_length_m"] *= f
    s["ice"]["field_width_m"] *= f
    s["duration_s"] = duration_s
    s["numerics"]["spatial_order"] = case.endswith("-ordered")
else:
    sys.exit("unknown case " + case)
json.dump(s, sys.stdout)
PY
  /usr/bin/time -f "%U %S %e" -o "$DIR/$c.time" "$ICEDEM" run "$DIR/$c.json" --out "$DIR/$c.out" \
    --no-limits --threads "${THREADS:-1}" > /dev/null 2>&1
  python3 - "$DIR/$c.out/summary.json" "$DIR/$c.time" "$c" <<'PY'
import json, sys
n = json.load(open(sys.argv[1]))["numerics"]
user, sys_s, wall = (float(x) for x in open(sys.argv[2]).read().split()[-3:])
cpu = user + sys_s
print(f"{sys.argv[3]:14s} floe-steps {n['floe_steps']:.4g}  steps {n['steps']}  cpu {cpu:.2f} s  "
      f"wall {wall:.2f} s  "
      f"stepping {n['floe_steps_per_s'] / 1e6:.2f} M floe-steps/s  "
      f"whole process {n['floe_steps'] / cpu / 1e6:.2f} M floe-steps per CPU s")
PY
done
