#!/usr/bin/env bash
# Seams of a segmented run (docs/segments.md, issue 39): real footage (the coherence
# suite's street camera, OpenCV's vtest.avi, scaled to 384 x 288, 288 frames at 10 fps)
# planned in 3 segments, each setting's parts made by run-segment and joined, against one
# conversion of the whole clip (--joinable --no-audio, as the parts are); all judged in
# one `hedcut metrics` call (the dis-fine yardstick, both ways). Prints, per setting, the
# whole clip's raw warping error as a multiple of the single run's, the worst pair's
# multiple of the same pair, and the pairs within 20 frames of a cut and the rest apart.
#   bench/seams.sh [--build DIR] [--frames N] [--segments N] "PLAN OPTIONS" ...
# e.g. bench/seams.sh "--fade 16" "--warmup 48 --fade 16" "--fade 0"
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
B=build FRAMES=288 SEGMENTS=3
SETTINGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) B=$2; shift 2 ;;
    --frames) FRAMES=$2; shift 2 ;;
    --segments) SEGMENTS=$2; shift 2 ;;
    *) SETTINGS+=("$1"); shift ;;
  esac
done
[ ${#SETTINGS[@]} -gt 0 ] || SETTINGS=("--fade 16" "--fade 0")
C="$ROOT/$B/coherence"
H="$ROOT/$B/hedcut"
MK="$ROOT/$B/tests/hedcut-make-clip"
# shellcheck source=bench/suite_clips.sh
. "$ROOT/bench/suite_clips.sh"
clip="$C/clips/seams-$FRAMES.mkv"
[ -f "$clip" ] || "$MK" "$VTEST" "$clip" --video --width 384 --height 288 --frames "$FRAMES" --fps 10 --crf 18 >/dev/null
T=$(mktemp -d)
[ -n "${KEEP:-}" ] && echo "keeping $T" >&2 || trap 'rm -rf "$T"' EXIT
"$H" "$clip" -o "$T/single.mp4" -y --joinable --no-audio --quiet
outs=("$T/single.mp4") labels=(single)
cuts=""
k=0
for s in "${SETTINGS[@]}"; do
  dir="$T/plan-$k"
  # shellcheck disable=SC2086
  "$H" plan "$clip" --segments "$SEGMENTS" -o "$dir" $s >/dev/null 2>&1
  n=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['segments']))" "$dir/manifest.json")
  start=$(date +%s.%N)
  for i in $(seq 0 $((n - 1))); do "$H" run-segment "$dir/manifest.json" --index "$i" --quiet; done
  "$H" join "$dir/manifest.json" -o "$T/joined-$k.mp4" -y 2>/dev/null
  echo "$s: segments and join in $(python3 -c "import sys; print(round(float(sys.argv[2]) - float(sys.argv[1]), 1))" "$start" "$(date +%s.%N)") s" >&2
  cuts=$(python3 -c "import json,sys; print(','.join(str(g['start_frame']) for g in json.load(open(sys.argv[1]))['segments'][1:]))" "$dir/manifest.json")
  outs+=("$T/joined-$k.mp4")
  labels+=("$(echo "${s//--/}" | tr -s " " "_")")
  k=$((k + 1))
done
"$H" metrics "$clip" "${outs[@]}" --labels "${labels[@]}" > "$T/metrics.json"
python3 - "$T/metrics.json" "$cuts" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
cuts = [int(c) for c in sys.argv[2].split(",") if c]
outs = m["outputs"]
base = {p["frame"]: p["mae_raw"] for p in outs[0]["per_pair"]}
print(f"cuts at frames {cuts}; single run: raw E_warp {outs[0]['e_warp']['mae_raw']:.5f}, "
      f"blurred / input {outs[0]['blurred_over_input']:.2f}, tone {outs[0]['tone_psnr_db']:.2f} dB")
print("| setting | whole clip | worst pair | within 20 frames of a cut | elsewhere | blurred ÷ input | tone PSNR |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for o in outs[1:]:
    pairs = {p["frame"]: p["mae_raw"] for p in o["per_pair"]}
    near = [f for f in pairs if any(abs(f - c) <= 20 for c in cuts)]
    far = [f for f in pairs if f not in near]
    ratio = lambda fs: sum(pairs[f] for f in fs) / max(sum(base[f] for f in fs), 1e-12)
    worst = max(pairs, key=lambda f: pairs[f] / max(base[f], 1e-12))
    print(f"| {o['label']} | {o['e_warp']['mae_raw'] / outs[0]['e_warp']['mae_raw']:.3f} | "
          f"{pairs[worst] / base[worst]:.1f} (frame {worst}) | {ratio(near):.3f} | {ratio(far):.3f} | "
          f"{o['blurred_over_input']:.2f}× | {o['tone_psnr_db']:.2f} dB |")
PY
