#!/usr/bin/env bash
# hedcut-preview: without a display it says so in one line and exits 1; under an Xvfb
# server that the test starts itself, --screenshot saves the window's contents, which
# must match the headless CLI's output of the same input and settings (tolerance: at
# most 1 level anywhere, mean at most 0.01; the blit copies the view texture, so they are
# equal in practice). Exit 77 (SKIP) without Xvfb or a GL 4.5 context for a window.
#   test_preview.sh PREVIEW HEDCUT CLIPS OUT
set -u
PREVIEW=$1 HEDCUT=$2 CLIPS=$3 OUT=$4
rm -rf "$OUT"; mkdir -p "$OUT"
. "$(dirname "$0")/../checks.sh"

env -u DISPLAY -u WAYLAND_DISPLAY "$PREVIEW" "$CLIPS/chelsea.png" 2>"$OUT/nodisplay.err"; rc=$?
check "no display: exit 1, one line saying so (rc $rc)" \
  bash -c "[ $rc = 1 ] && [ \$(wc -l <'$OUT/nodisplay.err') = 1 ] && grep -q 'no display' '$OUT/nodisplay.err'"

command -v Xvfb >/dev/null || { echo "SKIP: no Xvfb"; exit 77; }
# A free display number, and the server gone when the test ends.
for n in $(seq 90 120); do [ -e "/tmp/.X$n-lock" ] || break; done
Xvfb ":$n" -screen 0 1280x1024x24 -nolisten tcp >"$OUT/xvfb.log" 2>&1 &
xpid=$!
trap 'kill $xpid 2>/dev/null; wait $xpid 2>/dev/null' EXIT
for _ in $(seq 1 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
export DISPLAY=":$n"

shot() {  # name, preview options...
  local name=$1; shift
  timeout 120 "$PREVIEW" "$CLIPS/chelsea.png" --screenshot "$OUT/$name.png" "$@" 2>"$OUT/$name.err"
}
shot default; rc=$?
if [ $rc != 0 ] && grep -q "no OpenGL 4.5" "$OUT/default.err"; then echo "SKIP: $(cat "$OUT/default.err")"; exit 77; fi
check "screenshot written (rc $rc)" test $rc = 0 -a -s "$OUT/default.png"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/cli.png" --quiet
check "the screenshot matches the headless output" "$HEDCUT" diff "$OUT/cli.png" "$OUT/default.png" --max 1 --mean 0.01
shot d8 -d 8 --smax 4 --no-lines
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/cli-d8.png" --quiet -d 8 --smax 4 --no-lines
check "with options, the same as the CLI with them" "$HEDCUT" diff "$OUT/cli-d8.png" "$OUT/d8.png" --max 1 --mean 0.01
check "and unlike the default" bash -c "! '$HEDCUT' diff '$OUT/cli.png' '$OUT/d8.png' --max 1 --mean 0.01 >/dev/null 2>&1"
# The colours and --dots-across, as the CLI takes them (they were black on white, and
# refused).
shot colour --ink sepia --paper cream
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/cli-colour.png" --quiet --ink sepia --paper cream
check "--ink sepia --paper cream: the CLI's colours" "$HEDCUT" diff "$OUT/cli-colour.png" "$OUT/colour.png" --max 1 --mean 0.01
check "  ... and not black on white" bash -c "! '$HEDCUT' diff '$OUT/cli.png' '$OUT/colour.png' --max 1 --mean 0.01 >/dev/null 2>&1"
shot across --dots-across 25
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/cli-across.png" --quiet --dots-across 25
check "--dots-across 25: the CLI's spacing" "$HEDCUT" diff "$OUT/cli-across.png" "$OUT/across.png" --max 1 --mean 0.01
# v: before (the input) and after.
shot before --keys v
shot input --view 1
check "v shows the input" "$HEDCUT" diff "$OUT/input.png" "$OUT/before.png" --max 0 --mean 0
shot after --keys vv
check "  ... and v again the output" "$HEDCUT" diff "$OUT/cli.png" "$OUT/after.png" --max 1 --mean 0.01
# A picture larger than the screen opens a window that fits it (90 % of 1280 x 1024), the
# whole picture in view; its default spacing is the CLI's (max(6, side / 100)).
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/large.png" --width 2000 --quiet
timeout 120 "$PREVIEW" "$OUT/large.png" --screenshot "$OUT/large-shot.png" 2>"$OUT/large.err"
"$HEDCUT" "$OUT/large.png" -o "$OUT/large-cli.png" --quiet --width 1152
check "a 2000-px picture: a 1152-px window, the CLI's picture in it" "$HEDCUT" diff "$OUT/large-cli.png" "$OUT/large-shot.png" --blur 2 --mean 4 --max 80
# A preset saved at the default spacing leaves the spacing out, so that it keeps following
# each picture's size; a spacing changed by a key is kept.
shot autosaved --save-preset "$OUT/auto.json"
check "a preset at the default spacing leaves it out" bash -c "! grep -q spacing '$OUT/auto.json'"
shot keysaved --keys "+" --save-preset "$OUT/plus.json"
check "  ... one changed by + keeps it (d = 7)" grep -q '"spacing": 7' "$OUT/plus.json"
# The mosaic style's output view is its colour picture, as the CLI writes it.
shot mosaic --style mosaic
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/cli-mosaic.png" --quiet --style mosaic
check "the mosaic's screenshot is the CLI's mosaic" "$HEDCUT" diff "$OUT/cli-mosaic.png" "$OUT/mosaic.png" --max 1 --mean 0.01
check "and unlike the hedcut" bash -c "! '$HEDCUT' diff '$OUT/cli.png' '$OUT/mosaic.png' --max 1 --mean 0.01 >/dev/null 2>&1"
# A preset round trip: the preview saves its settings, hedcut loads them: the same bytes.
shot saved -d 8 --smax 4 --no-lines --save-preset "$OUT/saved.json"
check "the preview saves a preset" test -s "$OUT/saved.json"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/from-preset.png" --quiet --preset "$OUT/saved.json"
check "the saved preset gives the CLI the same bytes as the options" cmp -s "$OUT/from-preset.png" "$OUT/cli-d8.png"
shot loaded --preset "$OUT/saved.json"
check "the preview loads a preset" "$HEDCUT" diff "$OUT/cli-d8.png" "$OUT/loaded.png" --max 1 --mean 0.01
# The coarse start's passes (what the t key changes on a still) travel in the preset too.
shot coarse3 --coarse-iterations 3 --save-preset "$OUT/coarse3.json"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/from-coarse3.png" --quiet --preset "$OUT/coarse3.json"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/cli-coarse3.png" --quiet --coarse-iterations 3
check "a preset keeps the coarse start's passes" cmp -s "$OUT/from-coarse3.png" "$OUT/cli-coarse3.png"
check "which change the output" bash -c "! cmp -s '$OUT/cli-coarse3.png' '$OUT/cli.png'"
# A clip plays as it converts; its screenshot is the last frame, as the CLI writes it.
timeout 120 "$PREVIEW" "$CLIPS/city.mp4" --screenshot "$OUT/clip.png" -o "$OUT/clip.mkv" 2>"$OUT/clip.err"; rc=$?
check "a clip: converted while shown (rc $rc)" bash -c "[ $rc = 0 ] && grep -q '75 frames written' '$OUT/clip.err' && [ -s '$OUT/clip.mkv' ]"
mkdir -p "$OUT/seq"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/seq/%04d.png" --quiet
check "a clip: the screenshot is the CLI's last frame" "$HEDCUT" diff "$OUT/seq/0075.png" "$OUT/clip.png" --max 1 --mean 0.01
shot field --view 4
check "the field view is another picture" bash -c "! '$HEDCUT' diff '$OUT/cli.png' '$OUT/field.png' --max 64 --mean 20 >/dev/null 2>&1"
"$PREVIEW" "$OUT/missing.png" --screenshot "$OUT/x.png" 2>"$OUT/missing.err"; rc=$?
check "a missing input: exit 1, naming it" bash -c "[ $rc = 1 ] && grep -q 'missing.png' '$OUT/missing.err'"

summary
