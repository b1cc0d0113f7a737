#!/usr/bin/env bash
# The frame budget (issue 35): for warm video frames on real footage, each pass's wall and
# CPU time (--timings), the flow's and the codecs' threads, fps and peak memory, one JSON
# line a case and program, then tables. With --base, an older build runs each case right
# after this one, so that the two are compared on the same afternoon (this VM drifts).
#   bench/frame_budget.sh [--base PROGRAM] [--cores N] [--only CASE,...] [BUILD_DIR]
# --cores N runs everything under `taskset` on the first N cores.
# Cases: face-720 (a close-up head, handheld, 720 x 528, 60 frames), dog-1080 (a face,
# phone video, 1920 x 1080, 16 frames), street-720 (a static camera, pedestrians) and
# pan-720 (a handheld pan), from the coherence suite's sources (bench/suite_clips.sh), and
# still-720 (a static shot: a still held for 40 frames, encoded as the others are).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
B=build BASE="" CORES="" ONLY=""
while [ $# -gt 0 ]; do
  case "$1" in
    --base) BASE=$2; shift 2 ;;
    --cores) CORES=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    *) B=$1; shift ;;
  esac
done
C="$ROOT/$B/coherence"
H="$ROOT/$B/hedcut"
MK="$ROOT/$B/tests/hedcut-make-clip"
# shellcheck source=bench/suite_clips.sh
. "$ROOT/bench/suite_clips.sh"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
RUN=()
[ -n "$CORES" ] && RUN=(taskset -c "0-$((CORES - 1))")

# name | source | make-clip arguments
CASES=(
  "face-720|$COCKATOO|--width 720 --height 528 --frames 60 --fps 20"
  "dog-1080|$DOG|--width 1920 --height 1080 --frames 16 --fps 30"
  "street-720|$VTEST|--width 720 --height 528 --frames 40 --fps 10"
  "pan-720|$OFFICE|--width 720 --height 528 --frames 36 --fps 30"
  "still-720|$ROOT/clips/chelsea.png|--width 720 --height 528 --frames 40 --fps 25 --scale 2 --dx 0 --dy 0"
)
info=$("$H" --gpu-info)
renderer=$(sed -n 's/^renderer: *//p' <<<"$info")
OUTJ="$T/budget.jsonl"
: > "$OUTJ"
for entry in "${CASES[@]}"; do
  IFS='|' read -r name src args <<<"$entry"
  if [ -n "$ONLY" ] && [[ ",$ONLY," != *",$name,"* ]]; then continue; fi
  clip="$C/clips/budget-$name.mkv"
  # A clip is cut from its footage; the static shot is a still held (make-clip's own frames).
  video=--video
  [[ "$src" == *.png ]] && video=
  # shellcheck disable=SC2086
  [ -f "$clip" ] || "$MK" "$src" "$clip" $video --crf 18 $args >/dev/null
  progs=("$H")
  [ -n "$BASE" ] && progs+=("$BASE")
  for prog in "${progs[@]}"; do
    label=$([ "$prog" = "$H" ] && echo this || echo base)
    # As a user runs it (fps, peak memory, CPU seconds), then the passes, synchronous.
    # Both builds at the paper's spacing: the default spacing now follows the picture's size
    # (d = 11 at 1080 rows), whose frames cost more than at d = 6, the older build's default.
    free=$( { "${RUN[@]}" /usr/bin/time -f 'time %e %U %S %M' "$prog" "$clip" -o "$T/out.mp4" -y --spacing 6; } 2>&1)
    timed=$("${RUN[@]}" "$prog" "$clip" -o "$T/out.mp4" -y --spacing 6 --timings --quiet 2>&1)
    python3 - "$name" "$label" "$prog" "$renderer" "${CORES:-all}" <<PY >> "$OUTJ"
import json, re, sys
name, label, prog, renderer, cores = sys.argv[1:]
free = """$free"""
timed = """$timed"""
m = re.search(r"(\d+) frames in ([\d.]+) s \(([\d.]+) fps\)(.*)", free)
t = re.search(r"^time ([\d.]+) ([\d.]+) ([\d.]+) (\d+)$", free, re.M)
passes = {}
for line in timed.splitlines():
    p = re.match(r"\s+(\S.*?)\s+([\d.]+) ms/frame(?:\s+\(CPU\s+([\d.]+) ms\))?$", line)
    if p: passes[p.group(1)] = [float(p.group(2))] + ([float(p.group(3))] if p.group(3) else [])
threads, wall = {}, None
th = re.search(r"CPU by thread, ms/frame over ([\d.]+) ms of wall time a frame: (.*) total", timed)
if th:
    wall = float(th.group(1))
    for g, ms in re.findall(r"(\S+) ([\d.]+) \(\d+ %\)", th.group(2)): threads[g] = float(ms)
ref = re.search(r"refined ([\d.]+) %.*?(?:match ran on ([\d.]+) %, the row averages on ([\d.]+) %)?$", timed, re.M)
carry = re.search(r"tone changed in ([\d.]+) %.*?computed ([\d.]+) %.*?(\d+) were kept whole", timed)
print(json.dumps({"case": name, "run": label, "program": prog, "cores": cores, "frames": int(m.group(1)),
                  "fps": float(m.group(3)), "wall_s": float(t.group(1)), "cpu_s": float(t.group(2)) + float(t.group(3)),
                  "peak_rss_kib": int(t.group(4)), "flow": (re.search(r"flow (\S+)", m.group(4)) or [None, None])[1],
                  "passes_ms": passes, "thread_cpu_ms": threads, "timed_wall_ms": wall,
                  "refined_pct": [float(x) for x in ref.groups() if x] if ref else None,
                  "carry_pct_kept": [float(carry.group(1)), float(carry.group(2)), int(carry.group(3))] if carry else None,
                  "renderer": renderer}))
PY
    tail -1 "$OUTJ"
  done
done
python3 - "$OUTJ" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print("\n| case | run | fps | CPU s | peak RSS MiB | flow |")
print("| --- | --- | --- | --- | --- | --- |")
for r in rows:
    print(f"| {r['case']} | {r['run']} | {r['fps']:.2f} | {r['cpu_s']:.1f} | {r['peak_rss_kib'] / 1024:.0f} | {r['flow']} |")
for r in rows:
    if r["run"] != "this": continue
    cpu = [v[1] for v in r["passes_ms"].values() if len(v) > 1]
    tot = sum(r["thread_cpu_ms"].values()) if r["thread_cpu_ms"] else 0
    print(f"\n{r['case']} ({r['run']}), ms a warm frame: wall, CPU, share of all CPU")
    print("| pass | wall | CPU | share |")
    print("| --- | --- | --- | --- |")
    for k, v in r["passes_ms"].items():
        share = f"{100 * v[1] / tot:.1f} %" if len(v) > 1 and tot else ""
        print(f"| {k} | {v[0]:.1f} | {v[1] if len(v) > 1 else '':} | {share} |")
    for g, ms in r["thread_cpu_ms"].items():
        print(f"| threads: {g} | | {ms:.1f} | {100 * ms / tot:.1f} % |")
    if r["timed_wall_ms"]: print(f"| all | {r['timed_wall_ms']:.1f} | {tot:.1f} | {tot / r['timed_wall_ms']:.2f} cores busy |")
PY
