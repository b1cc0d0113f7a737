#!/usr/bin/env bash
# Bad input and bad options: one line "hedcut: error: <file or option>: <reason>", exit 1
# (2 for usage errors), and no output file left behind. None of these needs a GPU.
set -u
HEDCUT=$1 CLIPS=$2 OUT=$3
rm -rf "$OUT"; mkdir -p "$OUT"
fails=0 passes=0

# expect CODE PATTERN ARGS...: exit code CODE, exactly one stderr line matching PATTERN,
# and no out.png left in $OUT.
expect() {
  local code=$1 pattern=$2; shift 2
  rm -f "$OUT/out.png"
  "$HEDCUT" "$@" >"$OUT/stdout" 2>"$OUT/stderr"
  local rc=$? lines
  lines=$(wc -l <"$OUT/stderr")
  if [ "$rc" -ne "$code" ] || [ "$lines" -ne 1 ] || ! grep -qE "$pattern" "$OUT/stderr" || [ -e "$OUT/out.png" ] ||
     ls -a "$OUT" | grep -q '\.tmp-'; then
    echo "FAIL: hedcut $* -> exit $rc, $lines stderr line(s):"; sed 's/^/    /' "$OUT/stderr"
    fails=$((fails + 1))
  else
    echo "ok:   hedcut $* -> exit $rc: $(cat "$OUT/stderr")"
    passes=$((passes + 1))
  fi
}

: >"$OUT/empty.png"
echo "not an image" >"$OUT/text.jpg"
head -c 3000 "$CLIPS/chelsea.png" >"$OUT/truncated.png"
printf '\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\1\0\0\0\1\0\0\x08\x02\0\0\0' >"$OUT/huge.png"  # 65536 x 65536 header

expect 1 "^hedcut: error: $OUT/missing.png: no such file" "$OUT/missing.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/empty.png: empty file" "$OUT/empty.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/text.jpg: not an image" "$OUT/text.jpg" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/truncated.png: cannot decode" "$OUT/truncated.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/huge.png: 65536x65536 exceeds the limit" "$OUT/huge.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $CLIPS/chelsea.png: 451x300 exceeds the limit of 1000 pixels \(--max-pixels\)$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --max-pixels 1000
expect 2 "^hedcut: error: --work-spacing: must be 0 \(the picture's own pixels\) or a spacing of 2 to 64 px$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --work-spacing 1
expect 1 "^hedcut: error: $CLIPS/city.mp4: must be 0 .* 2 to 64 px \(--work-spacing\)$" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --work-spacing 1
expect 2 "^hedcut: error: $OUT/out.png: a folder of inputs needs an output folder" "$OUT" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/missing.mp4: no such file" "$OUT/missing.mp4" -o "$OUT/out.mp4"
expect 2 "^hedcut: error: $OUT/out.png: a video input needs a video output" "$CLIPS/city.mp4" -o "$OUT/out.png"
expect 2 "^hedcut: error: --crf: Value 60 not in range" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --crf 60
expect 1 "^hedcut: error: $OUT/no/such/dir/out.png: cannot write here" "$CLIPS/chelsea.png" -o "$OUT/no/such/dir/out.png"
expect 1 "^hedcut: error: $OUT/out.webp: unsupported output type '.webp' \(use .png, .jpg, .jpeg, .tif, .tiff, .svg or .pdf\)" "$CLIPS/chelsea.png" -o "$OUT/out.webp"
expect 2 "^hedcut: error: --spacing: Value 1 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spacing 1
expect 2 "^hedcut: error: --spacing: Value 65 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spacing 65
expect 2 "^hedcut: error: --iterations: Value -1 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --iterations -1
expect 2 "^hedcut: error: --iterations: Value 101 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --iterations 101
expect 2 "^hedcut: error: --isophotes: Value 5 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --isophotes 5
expect 2 "^hedcut: error: --spacing: (Value six|Failed)" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spacing six
expect 2 "^hedcut: error: --window: round is not one of paper\|split$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --window round
expect 2 "^hedcut: error: .*--frobnicate" "$CLIPS/chelsea.png" -o "$OUT/out.png" --frobnicate
expect 2 "^hedcut: error: --output: missing" "$CLIPS/chelsea.png"
expect 2 "^hedcut: error: input: missing" -o "$OUT/out.png"

# Non-finite numbers pass every range check unless refused (NaN compares false).
expect 2 "^hedcut: error: --smax: not a finite number: nan" "$CLIPS/chelsea.png" -o "$OUT/out.png" --smax nan
expect 2 "^hedcut: error: --delta: not a finite number: inf" "$CLIPS/chelsea.png" -o "$OUT/out.png" --delta inf
expect 2 "^hedcut: error: --tone-sigma: not a finite number: 1e999" "$CLIPS/chelsea.png" -o "$OUT/out.png" --tone-sigma 1e999
expect 2 "^hedcut: error: --start: not a finite number: nan" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --start nan
expect 2 "^hedcut: error: --field-blend: not a finite number: -inf" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --field-blend -inf
expect 2 "^hedcut: error: --frames: Value 0 not in range" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --frames 0
echo '{"spacng": 8}' >"$OUT/misspelt.json"
expect 2 '^hedcut: error: --preset: "spacng" is not an option' "$CLIPS/chelsea.png" -o "$OUT/out.png" --preset "$OUT/misspelt.json"
echo '{"spacing": 8' >"$OUT/cut.json"
expect 2 "^hedcut: error: --preset: not valid JSON" "$CLIPS/chelsea.png" -o "$OUT/out.png" --preset "$OUT/cut.json"
echo '{"spacing": 99}' >"$OUT/range.json"
expect 2 "^hedcut: error: --spacing: .*99" "$CLIPS/chelsea.png" -o "$OUT/out.png" --preset "$OUT/range.json"
expect 2 "^hedcut: error: .*nowhere.json" "$CLIPS/chelsea.png" -o "$OUT/out.png" --preset "$OUT/nowhere.json"
expect 2 "^hedcut: error: --x264-preset: .*nonsense" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --x264-preset nonsense
expect 2 "^hedcut: error: --loglevel: .*loud" "$CLIPS/chelsea.png" -o "$OUT/out.png" --loglevel loud
# Options for the other kind of input are refused, not ignored.
expect 2 "^hedcut: error: --crf: applies to video only, and $CLIPS/chelsea.png is a still image" "$CLIPS/chelsea.png" -o "$OUT/out.png" --crf 20
expect 2 "^hedcut: error: --start: applies to video only" "$CLIPS/chelsea.png" -o "$OUT/out.png" --start 1
expect 2 "^hedcut: error: --cold: applies to video only" "$CLIPS/chelsea.png" -o "$OUT/out.png" --cold
expect 2 "^hedcut: error: --debug-dir: applies to stills only" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --debug-dir "$OUT/d"
expect 2 "^hedcut: error: .*-y.*excludes|^hedcut: error: .*excludes" "$CLIPS/chelsea.png" -o "$OUT/out.png" -y -n
expect 2 "^hedcut: error: --spacing excludes --dots-across" "$CLIPS/chelsea.png" -o "$OUT/out.png" -d 8 --dots-across 40
expect 2 "^hedcut: error: --dots-across: Value 1 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --dots-across 1
expect 2 "^hedcut: error: --adaptive-spacing: not MIN,MAX with 0.25 <= MIN <= MAX <= 1: 0.1,1" "$CLIPS/chelsea.png" -o "$OUT/out.png" --adaptive-spacing 0.1,1
expect 2 "^hedcut: error: --adaptive-spacing: not MIN,MAX .*: 0.9,0.5" "$CLIPS/chelsea.png" -o "$OUT/out.png" --adaptive-spacing 0.9,0.5
expect 2 "^hedcut: error: --adaptive-spacing: not MIN,MAX .*: 0.5" "$CLIPS/chelsea.png" -o "$OUT/out.png" --adaptive-spacing 0.5
expect 2 "^hedcut: error: .*x.svg: SVG and PDF output draw the hedcut style only" "$CLIPS/chelsea.png" -o "$OUT/x.svg" --style mosaic
expect 2 "^hedcut: error: .*x.svg: a clip's SVG or PDF frames need a numbered name" "$CLIPS/city.mp4" -o "$OUT/x.svg"
# A sequence's folder is made as a batch's is; one that cannot be is named.
: >"$OUT/afile"
expect 1 "^hedcut: error: .*afile/sub: cannot make the folder for the frames" "$CLIPS/city.mp4" -o "$OUT/afile/sub/%04d.svg"
# A run that fails before its first frame takes away the folders it made for the frames
# (and only those): the folder that was there before stays.
mkdir -p "$OUT/kept"
expect 1 "^hedcut: error: $OUT/missing.mp4: no such file" "$OUT/missing.mp4" -o "$OUT/kept/made/deeper/%04d.png"
if [ -d "$OUT/kept" ] && [ ! -e "$OUT/kept/made" ]; then
  echo "ok:   a failed sequence run leaves no folder it made"; passes=$((passes + 1))
else echo "FAIL: a failed sequence run left $(ls -R "$OUT/kept" | tr '\n' ' ')"; fails=$((fails + 1)); fi
# Vector and output-size options: each bad one named, before any work.
expect 2 "^hedcut: error: --dot-style: spiral draws dots with a pen: give its width \(--pen-width\)" "$CLIPS/chelsea.png" -o "$OUT/x.svg" --dot-style spiral
expect 2 "^hedcut: error: --pen-width: in mm needs a print size" "$CLIPS/chelsea.png" -o "$OUT/x.svg" --pen-width 0.3mm
expect 2 "^hedcut: error: --pen-width: '0' is not a width" "$CLIPS/chelsea.png" -o "$OUT/x.svg" --pen-width 0
expect 2 "^hedcut: error: --plot-order: applies to SVG and PDF output only" "$CLIPS/chelsea.png" -o "$OUT/out.png" --plot-order
expect 2 "^hedcut: error: --dpi: needs a print size" "$CLIPS/chelsea.png" -o "$OUT/out.png" --dpi 300
expect 2 "^hedcut: error: --print-size: '10' needs a unit: mm, cm or in" "$CLIPS/chelsea.png" -o "$OUT/out.png" --print-size 10
expect 2 "^hedcut: error: --duration: Value 0 not in range" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --duration 0
expect 2 "^hedcut: error: --duration: " "$CLIPS/chelsea.png" -o "$OUT/out.png" --duration 2
expect 2 "^hedcut: error: --width: 20000 x 13304 is over the limit of 40000000 pixels" "$CLIPS/chelsea.png" -o "$OUT/out.png" --width 20000
expect 2 "^hedcut: error: --style: mosaic is drawn at the input's size only" "$CLIPS/chelsea.png" -o "$OUT/out.png" --style mosaic --width 900
# Vector and plotter options (docs/vector.md), refused before any work.
expect 2 "^hedcut: error: --paper: none needs a PNG, TIFF, SVG or PDF output: $OUT/out.jpg is a JPEG" "$CLIPS/chelsea.png" -o "$OUT/out.jpg" --paper none
expect 2 "^hedcut: error: --paper: none needs a clip's SVG or PDF frames" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --paper none
expect 2 "^hedcut: error: --page: 'B9' is not a page" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --page B9
expect 2 "^hedcut: error: --margin: needs a page" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --margin 1cm
expect 2 "^hedcut: error: --margin: leaves no room on the page" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --page A5 --margin 80mm
expect 2 "^hedcut: error: --print-size: does not fit inside the page's margins" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --page A5 --print-size 20cm
expect 2 "^hedcut: error: --pen-speed: needs a print size or a page" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --plot-order --pen-speed 25
expect 2 "^hedcut: error: --layers: 'dots,ink' is not a comma list" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --layers dots,ink
expect 2 "^hedcut: error: --style: tsp draws the dots as a pen's one line" "$CLIPS/chelsea.png" -o "$OUT/out.png" --style tsp
expect 2 "^hedcut: error: --width: Value 0 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --width 0
expect 1 "^hedcut: error: .*x.eps: unsupported output type '.eps' \(use \.png, .*, \.svg or \.pdf\)" "$CLIPS/chelsea.png" -o "$OUT/x.eps"
expect 2 "^hedcut: error: --enhance-iterations: Value 21 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --enhance-dots --enhance-iterations 21
expect 2 "^hedcut: error: --ink: not a colour" "$CLIPS/chelsea.png" -o "$OUT/out.png" --ink '#12345g'
expect 2 "^hedcut: error: --paper: not a colour" "$CLIPS/chelsea.png" -o "$OUT/out.png" --paper purple-ish
expect 2 "^hedcut: error: --gamma: Value 0 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --gamma 0
expect 2 "^hedcut: error: --background: grey is not one of keep\|paper$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --background grey
expect 2 "^hedcut: error: --warm-flow: mediun is not one of .* \(did you mean medium\?\)$" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --warm-flow mediun
# A mistyped option is named, with the nearest one; a text file is told as what it is,
# whatever the output (it was "a video input needs a video output").
expect 2 "^hedcut: error: --spaceing: no such option \(did you mean --spacing\?\)$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spaceing 8
expect 2 "^hedcut: error: --blurr: no such option \(did you mean --blur\?\)$" diff "$CLIPS/chelsea.png" "$CLIPS/chelsea.png" --blurr 2
expect 2 "^hedcut: error: metric: no such file or subcommand \(did you mean the subcommand metrics\?\)$" metric "$CLIPS/city.mp4" "$CLIPS/city.mp4"
expect 2 "^hedcut: error: --zzzzzz: no such option$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --zzzzzz
expect 2 "^hedcut: error: --preset: no preset file or named look newspapr \(the looks: engraving\|mosaic\|newspaper\|stipple\); did you mean newspaper\?$" "$CLIPS/chelsea.png" -o "$OUT/out.png" --preset newspapr
expect 2 "^hedcut: error: --spacing excludes --dots-across$" "$CLIPS/chelsea.png" -o "$OUT/out.png" -d 8 --dots-across 40
echo "# a text file" >"$OUT/notes.md"
expect 1 "^hedcut: error: $OUT/notes.md: is neither a picture \(PNG, JPEG, BMP, TIFF, WebP, PNM\) nor a video libav can read" "$OUT/notes.md" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/notes.md: is neither a picture" "$OUT/notes.md" -o "$OUT/out.mp4"
# Tiles (--gpu-tile) where the still must be drawn whole, or on video.
expect 2 "^hedcut: error: --gpu-tile: cannot be used here: SVG and PDF output" "$CLIPS/chelsea.png" -o "$OUT/out.svg" --gpu-tile 200
expect 2 "^hedcut: error: --gpu-tile: cannot be used here: the debug views" "$CLIPS/chelsea.png" -o "$OUT/out.png" --gpu-tile 200 --debug-dir "$OUT/dbg"
expect 2 "^hedcut: error: --gpu-tile: cannot be used here: the mosaic style" "$CLIPS/chelsea.png" -o "$OUT/out.png" --gpu-tile 200 --style mosaic
expect 2 "^hedcut: error: --gpu-tile: cannot be used here: a larger output size" "$CLIPS/chelsea.png" -o "$OUT/out.png" --gpu-tile 200 --width 900
expect 2 "^hedcut: error: --gpu-tile: applies to stills only" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --gpu-tile 200
expect 2 "^hedcut: error: --gpu-tile: not 0 or 16 to 1048576: 8" "$CLIPS/chelsea.png" -o "$OUT/out.png" --gpu-tile 8

# Video limits before any allocation or GPU work.
expect 1 "^hedcut: error: $CLIPS/city.mp4: 320x180 exceeds the limit of 1000 pixels a frame \(--max-pixels\)" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --max-pixels 1000
expect 1 "^hedcut: error: $CLIPS/city.mp4: the start, 99 s, is past the end of the clip \(duration [0-9.]+ s\) \(--start\)" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --start 99
# Headers of every still format give the size before decoding.
printf 'BM\0\0\0\0\0\0\0\0\x36\0\0\0\x28\0\0\0\0\0\1\0\0\0\1\0\1\0\x18\0\0\0\0\0' >"$OUT/huge.bmp"   # 65536 x 65536
printf 'RIFF\0\0\0\0WEBPVP8X\x0a\0\0\0\0\0\0\0\xff\xff\0\xff\xff\0' >"$OUT/huge.webp"            # 65536 x 65536
printf 'II*\0\x08\0\0\0\x02\0\0\1\4\0\1\0\0\0\0\0\1\0\1\1\4\0\1\0\0\0\0\0\1\0' >"$OUT/huge.tif"   # 65536 x 65536
printf 'P6\n# a comment\n70000 70000\n255\n' >"$OUT/huge.ppm"
expect 1 "^hedcut: error: $OUT/huge.bmp: 65536x65536 exceeds the limit" "$OUT/huge.bmp" -o "$OUT/out.png"
# Formats hedcut does not read never reach OpenCV's readers (GDCM aborted on a damaged
# DICOM file: a fuzzer finding).
{ head -c 128 /dev/zero; printf 'DICM'; head -c 64 /dev/zero; } >"$OUT/scan.png"
expect 1 "^hedcut: error: $OUT/scan.png: an image format hedcut does not read" "$OUT/scan.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/huge.webp: 65536x65536 exceeds the limit" "$OUT/huge.webp" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/huge.tif: 65536x65536 exceeds the limit" "$OUT/huge.tif" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/huge.ppm: 70000x70000 exceeds the limit" "$OUT/huge.ppm" -o "$OUT/out.png"

# Nothing lost: the input is never the output, and an existing output is kept without -y.
cp "$CLIPS/chelsea.png" "$OUT/in.png"
ln -sf "$OUT/in.png" "$OUT/link.png"
keeps() {  # keeps CODE PATTERN FILE ARGS...: exit CODE, one line, FILE unchanged
  local code=$1 pattern=$2 file=$3; shift 3
  local before; before=$(md5sum <"$file")
  "$HEDCUT" "$@" >"$OUT/stdout" 2>"$OUT/stderr"
  local rc=$?
  if [ "$rc" -eq "$code" ] && [ "$(wc -l <"$OUT/stderr")" -eq 1 ] && grep -qE "$pattern" "$OUT/stderr" &&
     [ "$(md5sum <"$file")" = "$before" ]; then
    echo "ok:   hedcut $* -> exit $rc, $file kept: $(cat "$OUT/stderr")"; passes=$((passes + 1))
  else
    echo "FAIL: hedcut $* -> exit $rc:"; sed 's/^/    /' "$OUT/stderr"; fails=$((fails + 1))
  fi
}
keeps 2 "^hedcut: error: $OUT/in.png: is the input" "$OUT/in.png" "$OUT/in.png" -o "$OUT/in.png" -y
keeps 2 "^hedcut: error: $OUT/link.png: is the input" "$OUT/in.png" "$OUT/in.png" -o "$OUT/link.png" -y
keeps 2 "^hedcut: error: $OUT/in.png: is the input" "$OUT/in.png" "$OUT/link.png" -o "$OUT/in.png" -y
echo "an earlier result" >"$OUT/existing.png"
keeps 1 "^hedcut: error: $OUT/existing.png: exists \(-y replaces it\)" "$OUT/existing.png" "$CLIPS/chelsea.png" -o "$OUT/existing.png"
keeps 1 "^hedcut: error: $OUT/existing.png: exists, and -n never replaces it" "$OUT/existing.png" "$CLIPS/chelsea.png" -o "$OUT/existing.png" -n
echo "an earlier clip" >"$OUT/existing.mp4"
keeps 1 "^hedcut: error: $OUT/existing.mp4: exists \(-y replaces it\)" "$OUT/existing.mp4" "$CLIPS/city.mp4" -o "$OUT/existing.mp4"
mkdir -p "$OUT/seq"; echo "frame one" >"$OUT/seq/0001.png"
keeps 1 "^hedcut: error: $OUT/seq/0001.png: exists \(-y replaces it\)" "$OUT/seq/0001.png" "$CLIPS/city.mp4" -o "$OUT/seq/%04d.png"
# Every frame file under a sequence's pattern counts, not only the first; a % is a pattern
# only as %d or %0Nd in an image's name (io/sequence_name.h): an .mp4 with "%d" in its name
# is checked under its exact name, and "%%" is a literal %.
mkdir -p "$OUT/seq3"; echo "frame three" >"$OUT/seq3/0003.png"
keeps 1 "^hedcut: error: $OUT/seq3/0003.png: exists \(-y replaces it\)" "$OUT/seq3/0003.png" "$CLIPS/city.mp4" -o "$OUT/seq3/%04d.png"
echo "a clip" >"$OUT/50%done.mp4"
keeps 1 "^hedcut: error: $OUT/50%done.mp4: exists \(-y replaces it\)" "$OUT/50%done.mp4" "$CLIPS/city.mp4" -o "$OUT/50%done.mp4"
echo "a frame" >"$OUT/seq/a%b0001.png"
keeps 1 "^hedcut: error: $OUT/seq/a%b0001.png: exists \(-y replaces it\)" "$OUT/seq/a%b0001.png" "$CLIPS/city.mp4" -o "$OUT/seq/a%%b%04d.png"
# A folder whose entries the file system fails on (a symbolic-link loop): each is said and
# passed over, no crash (it was an uncaught std::filesystem_error, exit 134).
mkdir -p "$OUT/loops"; ln -sf b "$OUT/loops/a"; ln -sf a "$OUT/loops/b"
"$HEDCUT" "$OUT/loops" -o "$OUT/loops-out/" 2>"$OUT/stderr"; rc=$?
if [ $rc -eq 1 ] && [ "$(grep -c 'passed over: Too many levels of symbolic links' "$OUT/stderr")" = 2 ] &&
   grep -q "^hedcut: error: $OUT/loops: no inputs to convert" "$OUT/stderr"; then
  echo "ok:   a folder of link loops: each passed over, exit 1"; passes=$((passes + 1))
else echo "FAIL: a folder of link loops: exit $rc:"; sed 's/^/    /' "$OUT/stderr"; fails=$((fails + 1)); fi

# A manifest's paths stay inside its plan's folder, and a missing key or a wrong type names
# the manifest and the key (not the JSON library's words). Refused before any work.
mkdir -p "$OUT/plan"
manifest() {  # manifest SEGMENT-JSON: a plan's manifest with that one segment
  printf '{"hedcut_manifest": 1, "input": "%s", "input_bytes": 1, "frames": 10, "size": [320, 180], "encoder": {"crf": 18, "preset": "fast"}, "args": [], "segments": [%s]}\n' \
    "$CLIPS/city.mp4" "$1" >"$OUT/plan/manifest.json"
}
seg='"start_frame": 0, "frames": 10, "warmup": 0, "cut": "start", "start_pts": 0, "start_seconds": 0'
for part in ../climbed.mp4 /tmp/absolute.mp4 parts/../../climbed.mp4; do
  manifest "{$seg, \"part\": \"$part\"}"
  expect 1 "^hedcut: error: $OUT/plan/manifest.json: \"segments\[0\]\.part\" names .*, outside the plan's folder" run-segment "$OUT/plan/manifest.json" --index 0
done
check_gone() { if [ ! -e "$OUT/climbed.mp4" ]; then passes=$((passes + 1)); else echo "FAIL: a part outside the plan was written"; fails=$((fails + 1)); fi; }
check_gone
manifest "{$seg, \"part\": \"parts/p.mp4\", \"head\": \"../h.mkv\"}"
expect 1 "segments\[0\]\.head\" names \.\./h\.mkv, outside the plan's folder" run-segment "$OUT/plan/manifest.json" --index 0
manifest "{$seg}"
expect 1 "^hedcut: error: $OUT/plan/manifest.json: not a hedcut manifest: no key \"segments\[0\]\.part\"" run-segment "$OUT/plan/manifest.json" --index 0
manifest "{$seg, \"part\": 7}"
expect 1 "^hedcut: error: $OUT/plan/manifest.json: not a hedcut manifest: \"segments\[0\]\.part\" is not a string" join "$OUT/plan/manifest.json" -o "$OUT/joined.mp4"

# stdin's errors name "-", not hedcut's buffer of it; a TMPDIR that is no folder is said so.
expect 1 "^hedcut: error: -: empty file \(0 bytes\)$" - -o "$OUT/out.png" </dev/null
head -c 100 "$CLIPS/chelsea.png" >"$OUT/cut.png"
expect 1 "^hedcut: error: -: cannot decode" - -o "$OUT/out.png" <"$OUT/cut.png"
TMPDIR=/nonexistent expect 1 "^hedcut: error: TMPDIR: /nonexistent: not a folder hedcut can buffer stdin in" - -o "$OUT/out.png" <"$CLIPS/chelsea.png"

# --loglevel quiet says nothing, even the error; the exit code still tells.
"$HEDCUT" "$OUT/missing.png" -o "$OUT/out.png" --loglevel quiet 2>"$OUT/stderr"; rc=$?
if [ $rc -eq 1 ] && [ ! -s "$OUT/stderr" ]; then echo "ok:   --loglevel quiet: exit 1, silent"; passes=$((passes + 1))
else echo "FAIL: --loglevel quiet: exit $rc"; fails=$((fails + 1)); fi

# No GPU context (glvnd pointed at no vendor): one line naming each EGL platform tried.
export __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json
expect 1 "^hedcut: error: GPU: no OpenGL 4.5 context: EGL device: .*; EGL surfaceless: " "$CLIPS/chelsea.png" -o "$OUT/out.png"
unset __EGL_VENDOR_LIBRARY_FILENAMES

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
