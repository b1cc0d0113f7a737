#!/usr/bin/env bash
# The subcommands held to the main conversion's contract: a missing file, an empty one, a
# file of the wrong type, NaN and an out-of-range value each give one line
# "hedcut: error: <file or option>: <reason>" (the name never empty) and a non-zero exit.
# No GPU needed: every case is refused before any conversion.
#   test_subcommands.sh HEDCUT CLIPS OUT
set -u
HEDCUT=$1 CLIPS=$2 OUT=$3
rm -rf "$OUT"; mkdir -p "$OUT"
fails=0 passes=0
: >"$OUT/empty.mp4"; : >"$OUT/empty.png"; : >"$OUT/empty.json"
echo "not a clip" >"$OUT/text.mp4"; echo "not json" >"$OUT/text.json"
# refused NAME-PATTERN ARGS...: a non-zero exit, exactly one stderr line, naming what it says.
refused() {
  local pattern=$1; shift
  timeout -k 5 60 "$HEDCUT" "$@" >"$OUT/stdout" 2>"$OUT/stderr"
  local rc=$? lines
  lines=$(wc -l <"$OUT/stderr")
  if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ "$lines" -eq 1 ] && grep -qE "^hedcut: error: $pattern" "$OUT/stderr" &&
     ! grep -qE '^hedcut: error: :' "$OUT/stderr"; then
    passes=$((passes + 1))
  else
    echo "FAIL: hedcut $* -> exit $rc, $lines line(s):"; sed 's/^/    /' "$OUT/stderr"; fails=$((fails + 1))
  fi
}
C=$CLIPS
# metrics
refused "$OUT/nope.mp4: no such file" metrics "$OUT/nope.mp4" "$C/city.mp4"
refused "$OUT/empty.mp4: empty file" metrics "$OUT/empty.mp4" "$C/city.mp4"
refused "$OUT/text.mp4: " metrics "$OUT/text.mp4" "$C/city.mp4"
# Frames too small for the flow (DIS takes none under 12 px on both sides): the input
# named, OpenCV's reason in one line (it was "hedcut: error: : OpenCV(4.6.0) ...dis_flow.cpp...").
mkdir -p "$OUT/tiny"
for i in 1 2 3; do printf 'P5\n4 4\n255\n%s' "$(head -c 16 /dev/zero | tr '\0' 'A')" >"$OUT/tiny/$i.pgm"; done
refused "$OUT/tiny/%d.pgm: the --flow dis-fine yardstick cannot be taken on its frames: The input image must have" \
  metrics "$OUT/tiny/%d.pgm" "$OUT/tiny/%d.pgm"
refused "(--spacing|-d): " metrics "$C/city.mp4" "$C/city.mp4" -d nan
refused "--every: " metrics "$C/city.mp4" "$C/city.mp4" --every 0
# diff
refused "$OUT/nope.png: no such file" diff "$OUT/nope.png" "$C/chelsea.png"
refused "$OUT/empty.png: empty file" diff "$OUT/empty.png" "$C/chelsea.png"
refused "$OUT/text.mp4: " diff "$OUT/text.mp4" "$C/city.mp4"
refused "--blur: not a finite number" diff "$C/chelsea.png" "$C/chelsea.png" --blur nan
refused "--mean: " diff "$C/chelsea.png" "$C/chelsea.png" --mean 1e9
# plan
refused "$OUT/nope.mp4: " plan "$OUT/nope.mp4" --segments 2 -o "$OUT/p1"
refused "$OUT/empty.mp4: empty file" plan "$OUT/empty.mp4" --segments 2 -o "$OUT/p2"
refused "$OUT/text.mp4: " plan "$OUT/text.mp4" --segments 2 -o "$OUT/p3"
refused "--segment-seconds: not a finite number" plan "$C/city.mp4" --segment-seconds nan -o "$OUT/p4"
refused "--segments: " plan "$C/city.mp4" --segments 0 -o "$OUT/p5"
# run-segment and join
for sub in run-segment join; do
  extra=(--index 0); [ $sub = join ] && extra=(-o "$OUT/joined.mp4")
  refused "$OUT/nope.json: " $sub "$OUT/nope.json" "${extra[@]}"
  refused "$OUT/empty.json: " $sub "$OUT/empty.json" "${extra[@]}"
  refused "$OUT/text.json: not a hedcut manifest" $sub "$OUT/text.json" "${extra[@]}"
done
# A plan's conversion options are read through the option table when a segment runs (no
# command line is rebuilt): an option edited into a manifest is refused as on the command
# line, and one naming an input or output is not taken.
"$HEDCUT" plan "$C/city.mp4" --segments 2 -o "$OUT/plan" -- --spacing 7 >/dev/null 2>&1
python3 - "$OUT/plan/manifest.json" "$OUT/plan/bad.json" "$OUT/plan/named.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
m["args"] = ["--spacing", "nan"]
json.dump(m, open(sys.argv[2], "w"))
m["args"] = ["other.mp4"]
json.dump(m, open(sys.argv[3], "w"))
PY
refused "run-segment: a conversion option: " run-segment "$OUT/plan/bad.json" --index 0
refused "$OUT/plan/named.json: its conversion options name an input or an output" run-segment "$OUT/plan/named.json" --index 0
test ! -e "$OUT/plan/parts/part-00000.mp4" || { echo "FAIL: a refused segment wrote its part"; fails=$((fails + 1)); }
refused "--index: " run-segment "$OUT/text.json" --index nan
refused "--index: " run-segment "$OUT/text.json" --index -1
echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
