#!/usr/bin/env bash
# The coherence suite (docs/coherence.md): real clips from Debian packages, each
# converted warm and --cold, measured by `hedcut metrics` with a flow the warm start does
# not use and that is stronger than it (DIS past its medium preset, at full resolution;
# Farneback beside it as a cross-check of another method), and a table of the
# results written to docs/coherence.md, with the per-frame curves as PNGs in
# docs/images/. Also the long-clip check: grid figures at frame 1 and frame 300.
#   bench/coherence.sh [BUILD_DIR]
# METRICS=path/to/hedcut measures with another build's `metrics` (to judge an older
# build by the current yardstick); REUSE=1 keeps outputs already converted.
# Needs network access to Debian's archive for `apt-get download` (once; the clips are
# cached in BUILD_DIR/coherence/). Takes about 15 minutes on a 2-core CPU.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
ROOT=$PWD
C="$ROOT/$B/coherence"
H="$ROOT/$B/hedcut"
MK="$ROOT/$B/tests/hedcut-make-clip"
M=${METRICS:-$H}
# shellcheck source=bench/suite_clips.sh
. "$ROOT/bench/suite_clips.sh"

{
  echo "| clip | frames | raw MAE warm / cold | raw floor ÷ cold | raw, Farneback | blurred MAE: input, warm (÷ input), cold (÷ input) | blurred floor ÷ input | blurred ÷ input, Farneback, warm / cold | tone PSNR warm − cold | cuts skipped |"
  echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
} > "$C/table.md"
for entry in "${CLIPS[@]}"; do
  IFS='|' read -r name src args what <<<"$entry"
  make_suite_clip "$entry"
  if [ "${REUSE:-0}" != 1 ] || [ ! -f "$C/out/$name-cold.mkv" ]; then
    rm -f "$C/out/$name-warm.mkv" "$C/out/$name-cold.mkv"
    "$H" "$clip" -o "$C/out/$name-warm.mkv" -y --quiet
    "$H" "$clip" -o "$C/out/$name-cold.mkv" -y --quiet --cold
  fi
  "$M" metrics "$clip" "$C/out/$name-warm.mkv" "$C/out/$name-cold.mkv" --labels warm,cold \
    --plot "$ROOT/docs/images/coherence-$name.png" --every 1000 "${motion[@]}" > "$C/out/$name.json"
  "$M" metrics "$clip" "$C/out/$name-warm.mkv" "$C/out/$name-cold.mkv" --labels warm,cold --flow farneback \
    --every 1000 > "$C/out/$name-farneback.json"
  python3 - "$C/out/$name.json" "$C/out/$name-farneback.json" "$name" "$what" >> "$C/table.md" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); f = json.load(open(sys.argv[2]))
w, c = j["outputs"]
fw, fc = f["outputs"]
inp = j["input_e_warp"]["mae_blurred_sigma3"]
ratio = w["e_warp"]["mae_raw"] / c["e_warp"]["mae_raw"]
fratio = fw["e_warp"]["mae_raw"] / fc["e_warp"]["mae_raw"]
floor = w["resampling_floor"]
print(f"| {sys.argv[3]}: {sys.argv[4]} | {j['frames']} | **{ratio:.2f}** ({w['e_warp']['mae_raw']:.4f} / {c['e_warp']['mae_raw']:.4f}) "
      f"| {floor['mae_raw'] / c['e_warp']['mae_raw']:.2f} | {fratio:.2f} "
      f"| {inp:.4f}, {w['e_warp']['mae_blurred_sigma3']:.4f} (**{w['blurred_over_input']:.1f}×**), {c['e_warp']['mae_blurred_sigma3']:.4f} ({c['blurred_over_input']:.1f}×) "
      f"| {floor['mae_blurred_sigma3'] / inp:.1f}× "
      f"| {fw['blurred_over_input']:.1f}× / {fc['blurred_over_input']:.1f}× "
      f"| {w['tone_psnr_db'] - c['tone_psnr_db']:+.2f} dB ({w['tone_psnr_db']:.1f} / {c['tone_psnr_db']:.1f}) | {j['scene_cuts_skipped']} |")
PY
  echo "== $name done" >&2
done

# The long clip: 320 frames of the static street camera, pure stippling, grid figures
# at frame 1 and frame 300 (the kept grid must not drift into blobs or stretched cells).
long="$C/clips/long.mkv"
[ -f "$long" ] || "$MK" "$VTEST" "$long" --video --width 384 --height 288 --frames 320 --fps 10 --crf 18 >/dev/null
if [ "${REUSE:-0}" != 1 ] || [ ! -f "$C/out/long-warm.mkv" ]; then
  rm -f "$C/out/long-warm.mkv"
  "$H" "$long" -o "$C/out/long-warm.mkv" -y --quiet --smax 100 --no-lines
fi
"$M" metrics "$long" "$C/out/long-warm.mkv" --every 299 > "$C/out/long.json"
python3 - "$C/out/long.json" > "$C/long.md" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))["outputs"][0]["grid"]
a, b = g[0], g[-1]
print("| frame | alignment (median °) | spacing CV | dots measured |")
print("| --- | --- | --- | --- |")
for x in (a, b):
    print(f"| {x['frame']} | {x['alignment_median_deg']:.2f} | {x['spacing_cv']:.3f} | {x['dots_measured']} |")
print(f"\nChange from frame {a['frame']} to {b['frame']}: alignment {100*(b['alignment_median_deg']/a['alignment_median_deg']-1):+.1f} %, "
      f"spacing CV {100*(b['spacing_cv']/a['spacing_cv']-1):+.1f} %.")
PY
# The floor on a pure pan (docs/coherence.md): a still panned by a sub-pixel step, and
# beside hedcut's warm and cold runs a perfect output, the hedcut of the still rendered
# at 4 x the size (d = 24), panned by 4 x the step and area-averaged down to the clip's
# size: dots that move exactly with the picture and are antialiased exactly. What the
# yardstick charges it is what any output of this look is charged at best.
F="$C/floor"
mkdir -p "$F"
STILL="$ROOT/clips/chelsea.png"
PAN="--frames 30 --fps 25 --crf 0"
[ -f "$C/clips/still-pan.motion.json" ] || rm -f "$C/clips/still-pan.mkv"
[ -f "$C/clips/still-pan.mkv" ] || "$MK" "$STILL" "$C/clips/still-pan.mkv" --width 320 --height 240 --dx 0.37 --dy 0.21 $PAN \
  --motion "$C/clips/still-pan.motion.json" >/dev/null
if [ "${REUSE:-0}" != 1 ] || [ ! -f "$F/ideal.mkv" ]; then
  "$MK" "$STILL" "$F/big%04d.png" --scale 4 --width 1804 --height 1200 --frames 1 --dx 0 >/dev/null
  "$H" "$F/big0001.png" -o "$F/big-hedcut.png" -y --quiet -d 24 --smax 100 --no-lines
  "$MK" "$F/big-hedcut.png" "$F/big.mkv" --width 1280 --height 960 --dx 1.48 --dy 0.84 $PAN >/dev/null
  "$MK" "$F/big.mkv" "$F/ideal.mkv" --video --width 320 --height 240 $PAN >/dev/null
  "$H" "$C/clips/still-pan.mkv" -o "$F/warm.mkv" -y --quiet --smax 100 --no-lines --crf 0
  "$H" "$C/clips/still-pan.mkv" -o "$F/cold.mkv" -y --quiet --smax 100 --no-lines --crf 0 --cold
fi
"$M" metrics "$C/clips/still-pan.mkv" "$F/ideal.mkv" "$F/warm.mkv" "$F/cold.mkv" --labels ideal,warm,cold \
  --every 1000 --motion "$C/clips/still-pan.motion.json" > "$F/floor.json"
python3 - "$F/floor.json" > "$C/floor.md" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
inp = j["input_e_warp"]
cold = j["outputs"][2]["e_warp"]["mae_raw"]
print("| output | raw MAE (÷ cold) | blurred MAE (÷ input) | floor: raw (÷ cold), blurred (÷ input) | tone PSNR |")
print("| --- | --- | --- | --- | --- |")
print(f"| input | {inp['mae_raw']:.4f} | {inp['mae_blurred_sigma3']:.4f} | | |")
for o in j["outputs"]:
    e, f = o["e_warp"], o["resampling_floor"]
    print(f"| {o['label']} | {e['mae_raw']:.4f} ({e['mae_raw'] / cold:.2f}) | {e['mae_blurred_sigma3']:.4f} ({o['blurred_over_input']:.1f}×) "
          f"| {f['mae_raw']:.4f} ({f['mae_raw'] / cold:.2f}), {f['mae_blurred_sigma3']:.4f} ({f['mae_blurred_sigma3'] / inp['mae_blurred_sigma3']:.1f}×) | {o['tone_psnr_db']:.1f} dB |")
PY
# Against the exact motion of the two rendered clips (no flow in the yardstick at all):
# each output's warping error with that motion and its dots' own motion (hedcut metrics
# --motion).
python3 - "$C/out/turn.json" "$F/floor.json" > "$C/known.md" <<'PY'
import json, sys
print("| clip, output | blurred MAE, exact motion (÷ input) | raw MAE, exact motion | dot residual p50 / p90 / p99 (px) | dot ink change p50 / p90 / p99 | dots lost |")
print("| --- | --- | --- | --- | --- | --- |")
for path, clip in zip(sys.argv[1:], ["turn", "still pan"]):
    for o in json.load(open(path))["outputs"]:
        k = o["known_motion"]; r, i = k["dot_residual_px"], k["dot_ink_change"]
        print(f"| {clip}, {o['label']} | {k['e_warp']['mae_blurred_sigma3']:.5f} ({k['blurred_over_input']:.1f}×) | {k['e_warp']['mae_raw']:.4f} "
              f"| {r['p50']:.3f} / {r['p90']:.3f} / {r['p99']:.3f} | {100 * i['p50']:.1f} / {100 * i['p90']:.1f} / {100 * i['p99']:.1f} % "
              f"| {100 * k['dots_lost_share']:.0f} % |")
PY
# A perfect output of the turn clip (docs/coherence.md, "A perfect output of the turn"):
# chelsea magnified four times the clip's 1.2, drawn at d = 24 (tone sigma and MBA cell
# four times theirs), turned as the clip is at 1280 x 960 and area-averaged down to its
# 320 x 240: dots that move exactly with the picture, judged beside the suite's warm and
# cold outputs.
T="$C/turn-ideal"
mkdir -p "$T"
if [ "${REUSE:-0}" != 1 ] || [ ! -f "$T/ideal.mkv" ]; then
  "$MK" "$STILL" "$T/big%04d.png" --scale 4.8 --width 2165 --height 1440 --frames 1 --dx 0 >/dev/null
  "$H" "$T/big0001.png" -o "$T/big-hedcut.png" -y --quiet -d 24 --tone-sigma 6 --mba-cell 128
  "$MK" "$T/big-hedcut.png" "$T/big.mkv" --width 1280 --height 960 --frames 60 --fps 25 --spin 1.5 --dx 0 --scale 1 \
    --x0 192 --y0 96 --crf 0 >/dev/null
  "$MK" "$T/big.mkv" "$T/ideal.mkv" --video --width 320 --height 240 --frames 60 --fps 25 --crf 0 >/dev/null
fi
"$M" metrics "$C/clips/turn.mkv" "$T/ideal.mkv" "$C/out/turn-warm.mkv" "$C/out/turn-cold.mkv" --labels perfect,warm,cold \
  --every 1000 --motion "$C/clips/turn.motion.json" > "$T/turn-ideal.json"
python3 - "$T/turn-ideal.json" > "$C/turn-ideal.md" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
cold = j["outputs"][2]["e_warp"]["mae_raw"]
print("| output | raw MAE (÷ cold) | blurred MAE, dis-fine (÷ input) | blurred, exact motion (÷ input) | dot residual p50 / p90 / p99 (px) | tone PSNR |")
print("| --- | --- | --- | --- | --- | --- |")
for o in j["outputs"]:
    e, k = o["e_warp"], o["known_motion"]; r = k["dot_residual_px"]
    print(f"| {o['label']} | {e['mae_raw']:.4f} ({e['mae_raw'] / cold:.2f}) | {e['mae_blurred_sigma3']:.4f} ({o['blurred_over_input']:.2f}×) "
          f"| {k['e_warp']['mae_blurred_sigma3']:.5f} ({k['blurred_over_input']:.2f}×) | {r['p50']:.3f} / {r['p90']:.3f} / {r['p99']:.3f} "
          f"| {o['tone_psnr_db']:.1f} dB |")
PY
cat "$C/table.md"; echo; cat "$C/long.md"; echo; cat "$C/floor.md"; echo; cat "$C/known.md"; echo; cat "$C/turn-ideal.md"
