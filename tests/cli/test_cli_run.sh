#!/usr/bin/env bash
# The command line end to end on a bundled still: PNG and JPEG output of the input's
# size, byte-identical PNGs for the same seed, the debug stages, --gpu-info. Exits 77
# (CTest SKIP) when no GPU context can be made.
set -u
HEDCUT=$1 CLIPS=$2 OUT=$3
rm -rf "$OUT"; mkdir -p "$OUT"
if ! info=$("$HEDCUT" --gpu-info 2>&1); then echo "SKIP: $info"; exit 77; fi
echo "$info"
. "$(dirname "$0")/../checks.sh"
pngsize() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'; }

check "--gpu-info names a renderer" grep -q "renderer:" <<<"$info"
check "hedcut writes a PNG" "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/a.png" --debug-dir "$OUT/debug"
check "PNG output has the input's size" test "$(pngsize "$OUT/a.png")" = "$(pngsize "$CLIPS/chelsea.png")"
check "same seed gives a byte-identical PNG" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/b.png' && cmp -s '$OUT/a.png' '$OUT/b.png'"
check "another seed gives another PNG" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/c.png' --seed 9 && ! cmp -s '$OUT/a.png' '$OUT/c.png'"
check "JPEG output by extension" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/a.jpg' && [ \"\$(head -c 3 '$OUT/a.jpg' | od -An -tx1 | tr -d ' ')\" = ffd8ff ]"
for f in 01-tone 02-lines 03-features 04-field-lic 05-stripes-t0 06-stripes-t1 07-grid 08-output; do
  check "debug stage $f.png" test -s "$OUT/debug/$f.png"
done
check "--debug-dir output equals the output" cmp -s "$OUT/debug/08-output.png" "$OUT/a.png"
check "no temporary files left" bash -c "! ls -a '$OUT' '$OUT/debug' | grep -q 'tmp-'"
check "--help tells the options" bash -c "'$HEDCUT' --help | grep -q -- '--spacing' && '$HEDCUT' --help | grep -q -- '--no-lines'"
check "--version" bash -c "'$HEDCUT' --version | grep -q '^hedcut '"
# libavformat is loaded at its first use (video/avformat_lazy.cpp): a still, which never
# calls it, must not pay for loading it and its dependencies at start-up.
LD_DEBUG=files "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/lazy.png" --loglevel warning 2>"$OUT/ld.log"
check "a still draws without loading libavformat" bash -c "grep -q 'libavcodec' '$OUT/ld.log' && ! grep -q 'libavformat' '$OUT/ld.log' && cmp -s '$OUT/lazy.png' '$OUT/a.png'"
# Where it cannot be loaded (HEDCUT_AVFORMAT_LIBRARY names another file), a still is drawn
# as ever and a video fails with one line naming the file and the library.
check "a still draws where libavformat cannot be loaded" bash -c "HEDCUT_AVFORMAT_LIBRARY=libhedcut-none.so '$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/nofmt.png' --loglevel warning && cmp -s '$OUT/nofmt.png' '$OUT/a.png'"
HEDCUT_AVFORMAT_LIBRARY=libhedcut-none.so "$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/nofmt.mp4" --frames 2 2>"$OUT/nofmt.err"; rc=$?
check "a video where libavformat cannot be loaded: exit 1 (rc $rc)" test $rc = 1
check "  ... one line naming the file and the library" bash -c "[ \"\$(wc -l <'$OUT/nofmt.err')\" = 1 ] && grep -q '^hedcut: error: $CLIPS/city.mp4: cannot load libhedcut-none.so' '$OUT/nofmt.err' && [ ! -e '$OUT/nofmt.mp4' ]"
# Tiles: the still drawn in parts of 128 px draws what it draws whole, a few dots wide
# (tests/gpu/test_tiles.cpp measures the seams).
check "--gpu-tile draws the still in tiles" "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/tiled.png" --gpu-tile 128 --loglevel warning
check "tiles draw what the whole still draws" "$HEDCUT" diff "$OUT/a.png" "$OUT/tiled.png" --blur 3 --mean 0.5 --max 40
# Pipelines: - is stdin for a still and stdout for its PNG.
check "-o - writes the PNG to stdout" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o - >'$OUT/stdout.png' && cmp -s '$OUT/stdout.png' '$OUT/a.png'"
check "- reads the still from stdin" bash -c "'$HEDCUT' - -o '$OUT/stdin.png' <'$CLIPS/chelsea.png' && cmp -s '$OUT/stdin.png' '$OUT/a.png'"
check "in a shell pipeline" bash -c "cat '$CLIPS/chelsea.png' | '$HEDCUT' - -o - | cmp -s - '$OUT/a.png'"
# Batches: several inputs or a folder into an output folder, past a bad file.
mkdir -p "$OUT/batch-in"
cp "$CLIPS/chelsea.png" "$CLIPS/coffee.png" "$OUT/batch-in/"
head -c 2000 "$CLIPS/coffee.png" >"$OUT/batch-in/broken.png"
"$HEDCUT" "$OUT/batch-in" -o "$OUT/batch-out/" 2>"$OUT/batch.err"; rc=$?
check "a folder batch goes past a bad file: exit 1 (rc $rc)" test $rc = 1
check "a folder batch: the good ones written" bash -c "cmp -s '$OUT/batch-out/chelsea.png' '$OUT/a.png' && [ -s '$OUT/batch-out/coffee.png' ] && [ ! -e '$OUT/batch-out/broken.png' ]"
check "a folder batch: names the bad file and counts" bash -c "grep -q 'error: $OUT/batch-in/broken.png: cannot decode' '$OUT/batch.err' && grep -q '^hedcut: error: 1 of 3 inputs failed' '$OUT/batch.err'"
check "several inputs into a folder: exit 0" "$HEDCUT" "$CLIPS/chelsea.png" "$CLIPS/coffee.png" -o "$OUT/batch2/" --loglevel warning
check "several inputs: each named after its input" bash -c "cmp -s '$OUT/batch2/chelsea.png' '$OUT/a.png' && [ -s '$OUT/batch2/coffee.png' ]"
mkdir -p "$OUT/batch-one"
cp "$CLIPS/coffee.png" "$OUT/batch-one/"
check "a folder of one: counted as one input" bash -c "'$HEDCUT' '$OUT/batch-one' -o '$OUT/batch-one-out/' 2>&1 | grep -qx 'hedcut: 1 input converted'"
# A batch's output types: its stills as SVG for a plotter (the still's own SVG), its
# clips as GIF; refused for one input, whose output's extension says its type.
"$HEDCUT" "$CLIPS/chelsea.png" "$CLIPS/coffee.png" "$CLIPS/city.mp4" -o "$OUT/batch-as/" --stills-as svg --clips-as gif \
  --frames 3 --loglevel warning 2>"$OUT/batch-as.err"; rc=$?
check "--stills-as svg --clips-as gif: a folder of SVGs and a GIF (rc $rc)" bash -c "[ $rc = 0 ] &&
  [ \"\$(ls '$OUT/batch-as' | tr '\n' ' ')\" = 'chelsea.svg city.gif coffee.svg ' ] &&
  head -c 300 '$OUT/batch-as/chelsea.svg' | grep -q '<svg' && [ \"\$(head -c 6 '$OUT/batch-as/city.gif')\" = GIF89a ]"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/svg-ref.svg" --loglevel warning
check "  ... each SVG the one a single run writes" cmp -s "$OUT/batch-as/chelsea.svg" "$OUT/svg-ref.svg"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/one-as.png" --stills-as svg 2>"$OUT/one-as.err"; rc=$?
check "--stills-as on one input: exit 2, one line, nothing written" bash -c "[ $rc = 2 ] && [ \$(wc -l <'$OUT/one-as.err') = 1 ] &&
  grep -q '^hedcut: error: --stills-as: names the types of a batch' '$OUT/one-as.err' && [ ! -e '$OUT/one-as.png' ]"
check "--stills-as gif: not a still's type, exit 2" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' '$CLIPS/coffee.png' -o '$OUT/as-bad/' --stills-as gif 2>&1 | grep -q 'stills-as'; [ \${PIPESTATUS[0]} = 2 ]"
check "a batch keeps existing outputs without -y" bash -c "! '$HEDCUT' '$CLIPS/chelsea.png' '$CLIPS/coffee.png' -o '$OUT/batch2/' 2>/dev/null"
# JSON presets: keys are the long option names; the command line overrides them.
echo '{"spacing": 8, "smax": 4}' >"$OUT/p.json"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/preset.png" --preset "$OUT/p.json" --loglevel warning
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/options.png" --spacing 8 --smax 4 --loglevel warning
check "a preset gives the same bytes as its options" cmp -s "$OUT/preset.png" "$OUT/options.png"
check "a preset changes the output" bash -c "! cmp -s '$OUT/preset.png' '$OUT/a.png'"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/override.png" --preset "$OUT/p.json" -d 6 --smax 3 --loglevel warning
check "options on the command line override the preset" cmp -s "$OUT/override.png" "$OUT/a.png"
# --dots-across: the spacing from the input's size (chelsea is 300 px on its shorter side).
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/across50.png" --dots-across 50 --loglevel warning
check "--dots-across 50 on a 300-px side is -d 6" cmp -s "$OUT/across50.png" "$OUT/a.png"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/across25.png" --dots-across 25 --loglevel warning
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/d12.png" -d 12 --loglevel warning
check "--dots-across 25 on a 300-px side is -d 12" cmp -s "$OUT/across25.png" "$OUT/d12.png"
# The default spacing follows the picture: max(6, shorter side / 100). A 1400 x 933 picture
# (chelsea's hedcut drawn larger) gets d = 9; a preset's spacing counts as given.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/large.png" --width 1400 --loglevel warning
"$HEDCUT" "$OUT/large.png" -o "$OUT/big-default.png" --loglevel warning
"$HEDCUT" "$OUT/large.png" -o "$OUT/big-d9.png" -d 9 --loglevel warning
"$HEDCUT" "$OUT/large.png" -o "$OUT/big-d6.png" -d 6 --loglevel warning
check "the default spacing of a 933-px side is 9" cmp -s "$OUT/big-default.png" "$OUT/big-d9.png"
check "  ... not the paper's 6" bash -c "! cmp -s '$OUT/big-default.png' '$OUT/big-d6.png'"
echo '{"spacing": 6}' >"$OUT/d6.json"
"$HEDCUT" "$OUT/large.png" -o "$OUT/big-preset6.png" --preset "$OUT/d6.json" --loglevel warning
check "  ... a preset's spacing is kept" cmp -s "$OUT/big-preset6.png" "$OUT/big-d6.png"
check "--help says the rule" bash -c "'$HEDCUT' --help | grep -q 'shorter side / 100'"
# Named looks (presets/, found by name): newspaper is the paper backdrop with round dots
# at the default spacing (a hundred dots across a large picture). A preset's --dots-across
# gives way to a -d on the command line.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/news.png" --preset newspaper --loglevel warning
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/news-opts.png" --background paper --enhance-dots --loglevel warning
check "--preset newspaper is --background paper --enhance-dots" cmp -s "$OUT/news.png" "$OUT/news-opts.png"
echo '{"dots-across": 40}' >"$OUT/across40.json"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/across40-d8.png" --preset "$OUT/across40.json" -d 8 --loglevel warning
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/plain-d8.png" -d 8 --loglevel warning
check "  ... a preset's --dots-across gives way to -d 8 on the command line" cmp -s "$OUT/across40-d8.png" "$OUT/plain-d8.png"
for look in engraving stipple mosaic; do
  check "--preset $look draws" "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/look-$look.png" --preset "$look" --loglevel warning
  check "  ... its own look" bash -c "! cmp -s '$OUT/look-$look.png' '$OUT/a.png'"
done
# A mostly dark picture gets a hint naming --auto-levels (chelsea's hedcut drawn very
# dark, as a low-key frame would be); with --auto-levels, none.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/dark.png" --gamma 0.3 --loglevel warning
"$HEDCUT" "$OUT/dark.png" -o "$OUT/dark-out.png" 2>"$OUT/dark.err"
check "a mostly dark still: one hint naming --auto-levels" bash -c "grep -c '^hedcut: hint: .*dark.png: [0-9]* % of it is darker .*--auto-levels' '$OUT/dark.err' | grep -qx 1"
"$HEDCUT" "$OUT/dark.png" -o "$OUT/dark-lv.png" --auto-levels 2>"$OUT/dark-lv.err"
check "  ... none with --auto-levels, nor for chelsea itself" bash -c "! grep -q hint '$OUT/dark-lv.err' && ! '$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/light.png' 2>&1 | grep -q hint"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/d12abs.png" -d 12 --smax 3 --loglevel warning
check "an absolute --smax wins over the relative default" bash -c "! cmp -s '$OUT/d12abs.png' '$OUT/d12.png'"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/d12rel.png" -d 12 --smax 6 --loglevel warning
check "--smax 6 at d 12 is the relative default" cmp -s "$OUT/d12rel.png" "$OUT/d12.png"
# Ink and paper colours: black on white is the gray output; others give an RGB PNG (IHDR
# colour type, byte 25: 0 gray, 2 RGB).
pngType() { od -An -tu1 -j25 -N1 "$1" | tr -d ' '; }
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/bw.png" --ink '#000' --paper white --loglevel warning
check "--ink #000 --paper white is the default gray output" cmp -s "$OUT/bw.png" "$OUT/a.png"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/navy.png" --ink navy --paper '#f5ecd7' --loglevel warning
check "other colours give an RGB PNG" test "$(pngType "$OUT/navy.png")" = 2
check "the gray output is a gray PNG" test "$(pngType "$OUT/a.png")" = 0
echo '{"ink": "sepia", "paper": "cream"}' >"$OUT/colours.json"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/sepia-preset.png" --preset "$OUT/colours.json" --loglevel warning
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/sepia.png" --ink sepia --paper cream --loglevel warning
check "colours in a preset are the options' bytes" cmp -s "$OUT/sepia-preset.png" "$OUT/sepia.png"
# Tile mosaics: colour output, also in video.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/mosaic.png" --style mosaic --loglevel warning
check "--style mosaic writes an RGB PNG" test "$(pngType "$OUT/mosaic.png")" = 2
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/mosaic2.png" --style mosaic --tile-gap 2 --loglevel warning
check "--tile-gap changes the mosaic" bash -c "! cmp -s '$OUT/mosaic.png' '$OUT/mosaic2.png'"
mkdir -p "$OUT/mosaic-clip"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/mosaic-clip/%04d.png" --style mosaic --frames 3 --loglevel warning
check "a mosaic clip's frames are RGB" test "$(pngType "$OUT/mosaic-clip/0003.png")" = 2
# Dot-shape enhancement: a different still; on video the warm start runs with it.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/enhance.png" --enhance-dots --loglevel warning
check "--enhance-dots changes the output" bash -c "! cmp -s '$OUT/enhance.png' '$OUT/a.png'"
mkdir -p "$OUT/enhance-clip"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/enhance-clip/%04d.png" --enhance-dots --frames 3 --loglevel warning
check "an enhanced clip writes its frames" test -s "$OUT/enhance-clip/0003.png"
# Tone-adaptive spacing: a range of 1,1 is the fixed spacing, to the byte (with the
# full-resolution start, which adaptive spacing takes in place of the coarse one); the
# default range (the option alone, after the input) differs from it, and from 0.35,1.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/adapt11.png" --adaptive-spacing 1,1 --loglevel warning
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/fullstart.png" --coarse-iterations 0 --loglevel warning
check "--adaptive-spacing 1,1 is the fixed spacing's output" cmp -s "$OUT/adapt11.png" "$OUT/fullstart.png"
check "the coarse start (the default) differs from the full-resolution start" bash -c "! cmp -s '$OUT/fullstart.png' '$OUT/a.png'"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/adapt.png" --adaptive-spacing --loglevel warning
check "--adaptive-spacing changes the output" bash -c "! cmp -s '$OUT/adapt.png' '$OUT/a.png'"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/adapt35.png" --adaptive-spacing 0.35,1 --loglevel warning
check "--adaptive-spacing 0.35,1 differs from 0.5,1" bash -c "! cmp -s '$OUT/adapt35.png' '$OUT/adapt.png'"
mkdir -p "$OUT/adapt-clip"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/adapt-clip/%04d.png" --adaptive-spacing --frames 3 --loglevel warning
check "an adaptive-spacing clip writes its frames" test -s "$OUT/adapt-clip/0003.png"
# SVG output: a document with the three groups, written whole under its name.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/vector.svg" --loglevel warning
check "an .svg output is an SVG document" grep -q '^<svg xmlns="http://www.w3.org/2000/svg"' "$OUT/vector.svg"
for g in hatching dots lines; do
  check "the SVG has the $g group" grep -q "<g id=\"$g\"" "$OUT/vector.svg"
done
check "the SVG ends" grep -q '^</svg>$' "$OUT/vector.svg"
# PDF by extension; the print size is the page, and the SVG's size in mm.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/vector.pdf" --loglevel warning
check "a .pdf output is a PDF document" bash -c "head -c 5 '$OUT/vector.pdf' | grep -q '^%PDF-'"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/print.svg" --print-size 150x100mm --loglevel warning
check "--print-size sets the SVG's size in mm (the largest inside it)" grep -q 'width="150mm" height="99.78mm" viewBox="0 0 451 300"' "$OUT/print.svg"
# The plotter's order: every group's pen-up travel reported, never longer after.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/plot.svg" --plot-order --dot-style spiral --pen-width 1.5 2>"$OUT/plot.err"
check "--plot-order reports the pen-up travel" grep -q "pen-up travel, in all" "$OUT/plot.err"
check "--plot-order never lengthens the travel" awk '/pen-up travel/ { n++; b = $(NF-4); a = $(NF-1); if (/in all/) { b = $(NF-6); a = $(NF-3) } if (a + 0 > b + 0) bad = 1 } END { exit !(n == 4 && !bad) }' "$OUT/plot.err"
check "--dot-style spiral draws dots as pen strokes, not circles" bash -c "grep -q 'stroke-linecap=\"round\"' '$OUT/plot.svg' && ! grep -q '<circle' '$OUT/plot.svg'"
check "the plot's SVG has the same groups" bash -c "grep -q '<g id=\"dots\"' '$OUT/plot.svg' && grep -q '<g id=\"hatching\"' '$OUT/plot.svg' && grep -q '<g id=\"lines\"' '$OUT/plot.svg'"
# For a plotter: on an A4 page with a 0.3 mm pen, the SVG parses, its groups are Inkscape
# layers labelled in pen order, it has no paper rectangle (the pen draws on the paper),
# and the picture sits inside the page's 10 mm margins.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/a4.svg" --page A4 --pen-width 0.3mm --plot-order --loglevel warning
check "--page A4 --pen-width 0.3mm --plot-order: labelled layers, no paper, the picture inside the margins" python3 - "$OUT/a4.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
S, I = "{http://www.w3.org/2000/svg}", "{http://www.inkscape.org/namespaces/inkscape}"
root = ET.parse(sys.argv[1]).getroot()
assert root.get("width") == "210mm" and root.get("height") == "297mm", (root.get("width"), root.get("height"))
layers = [(g.get(I + "groupmode"), g.get(I + "label")) for g in root.findall(S + "g")]
assert layers == [("layer", "1-dots"), ("layer", "2-hatching"), ("layer", "3-lines")], layers
assert not list(root.iter(S + "rect")), "a paper rectangle"
# The feature lines as centreline strokes, not filled outlines.
lines = [g for g in root.findall(S + "g") if g.get(I + "label") == "3-lines"][0]
paths = list(lines.iter(S + "path"))
assert paths and all(p.get("fill") == "none" and p.get("stroke") for p in paths), "filled lines"
x, y, w, h = map(float, root.get("viewBox").split())
mm = w / 210.0  # viewBox units a millimetre
assert abs(-x / mm - 10.0) < 0.05 and -y / mm > 10.0, (x / mm, y / mm)
PY
# The pen's strokes joined where they meet: at least half the pen-downs gone on each
# bundled still, and with a pen speed a plot time before and after.
for still in chelsea coffee; do
  "$HEDCUT" "$CLIPS/$still.png" -o "$OUT/joined-$still.svg" --page A4 --pen-width 0.3mm --plot-order --pen-speed 25 2>"$OUT/joined.err"
  check "$still: --plot-order joins the strokes: half the pen-downs or fewer ($(grep -o '[0-9]* pen-downs -> [0-9]*' "$OUT/joined.err"))" \
    awk '/^  plot: / { b = $2; a = $5; ok = (a > 0 && 2 * a <= b) } END { exit !ok }' "$OUT/joined.err"
  check "$still: --pen-speed gives the plot time" grep -qE '^  plot time at 25 mm/s .*: [0-9]+:[0-9]{2}:[0-9]{2} -> [0-9]+:[0-9]{2}:[0-9]{2}$' "$OUT/joined.err"
done
# Engraving's hatching: one family along the flow, whose width carries the tone: a
# different picture of the same tone (within 1 dB of the crossed), and in the SVG under
# half the hatching runs.
"$HEDCUT" "$CLIPS/coffee.png" -o "$OUT/cross.png" --loglevel warning
"$HEDCUT" "$CLIPS/coffee.png" -o "$OUT/along.png" --hatching along --loglevel warning
check "--hatching along draws another picture" bash -c "! cmp -s '$OUT/cross.png' '$OUT/along.png'"
tone() { "$HEDCUT" metrics "$CLIPS/coffee.png" "$1" 2>/dev/null | sed -n 's/.*"tone_psnr_db": \([0-9.]*\).*/\1/p' | head -1; }
tc=$(tone "$OUT/cross.png"); ta=$(tone "$OUT/along.png")
check "--hatching along keeps the tone: $ta dB against $tc dB" awk -v a="$ta" -v c="$tc" 'BEGIN { exit !(a > 0 && c - a < 1.0) }'
"$HEDCUT" "$CLIPS/coffee.png" -o "$OUT/cross.svg" --loglevel warning
"$HEDCUT" "$CLIPS/coffee.png" -o "$OUT/along.svg" --hatching along --loglevel warning
nc=$(grep -c '[0-9]Z"/>' "$OUT/cross.svg"); na=$(grep -c '[0-9]Z"/>' "$OUT/along.svg")  # each run a filled outline
check "--hatching along: one family in the SVG ($na runs against $nc)" test "$na" -gt 0 -a $((2 * na)) -lt "$nc"
# The single-line style: the dots as one stroke in the dots layer; a raster refuses it.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/tsp.svg" --style tsp --loglevel warning
check "--style tsp: the dots layer is one stroke" python3 - "$OUT/tsp.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
S, I = "{http://www.w3.org/2000/svg}", "{http://www.inkscape.org/namespaces/inkscape}"
dots = [g for g in ET.parse(sys.argv[1]).getroot().findall(S + "g") if g.get(I + "label") == "1-dots"][0]
assert not list(dots.iter(S + "circle")), "circles"
assert len(list(dots.iter(S + "path"))) == 1, len(list(dots.iter(S + "path")))
PY
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/tsp.png" --style tsp 2>"$OUT/tsp.err"; rc=$?
check "--style tsp on a PNG: exit 2, one line naming --style" bash -c "[ $rc = 2 ] && [ \$(wc -l <'$OUT/tsp.err') = 1 ] && grep -q '^hedcut: error: --style: tsp' '$OUT/tsp.err' && [ ! -e '$OUT/tsp.png' ]"
# The ink budget: with a pen the dark areas' ink is said, and --max-ink keeps it under.
"$HEDCUT" "$CLIPS/coffee.png" -o "$OUT/ink.svg" --page A4 --pen-width 0.3mm --max-ink 0.7 2>"$OUT/ink.err"
check "--max-ink 0.7: the dark areas inked 70 % or less ($(grep -o '[0-9]* % of the dark' "$OUT/ink.err"))" \
  awk '/^  ink: / { ok = ($2 + 0 <= 70 && /trimmed/) } END { exit !ok }' "$OUT/ink.err"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/layers.svg" --layers dots,lines --loglevel warning
check "--layers dots,lines writes those layers alone" bash -c "grep -q 'inkscape:label=\"1-dots\"' '$OUT/layers.svg' && grep -q 'inkscape:label=\"3-lines\"' '$OUT/layers.svg' && ! grep -q 'hatching\|<rect' '$OUT/layers.svg'"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/clear.png" --paper none --loglevel warning
check "--paper none: an RGBA PNG (colour type 6)" python3 -c "import sys; d = open('$OUT/clear.png', 'rb').read(26); sys.exit(0 if d[25] == 6 else 1)"
# Output size: a raster drawn at the size asked.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/big.png" --width 1353 --loglevel warning
check "--width 1353 gives 1353 x 900" test "$(pngsize "$OUT/big.png")" = "1353 900"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/small.png" --width 200 --loglevel warning
check "--width 200 gives 200 x 133 (area-averaged down)" test "$(pngsize "$OUT/small.png")" = "200 133"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/print.png" --print-size 10cm --dpi 254 --loglevel warning
check "--print-size 10cm --dpi 254 gives 1000 x 665" test "$(pngsize "$OUT/print.png")" = "1000 665"
check "that PNG records 254 dpi (pHYs: 10000 px/m, unit metre)" python3 -c "
import sys; d = open('$OUT/print.png', 'rb').read(); i = d.find(b'pHYs')
sys.exit(0 if i > 0 and int.from_bytes(d[i + 4:i + 8], 'big') == 10000 and d[i + 12] == 1 else 1)"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/print.jpg" --print-size A5 --dpi 120 --loglevel warning
check "--print-size A5 --dpi 120 gives a JPEG that records 120 dpi" python3 -c "
import sys; d = open('$OUT/print.jpg', 'rb').read(18)
sys.exit(0 if d[6:10] == b'JFIF' and d[13] == 1 and d[14] * 256 + d[15] == 120 else 1)"
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/print.tif" --print-size 10cm --dpi 254 --loglevel warning
check "--print-size 10cm --dpi 254 as TIFF: the PNG's pixels, and 254 dpi in its tags" bash -c "
  '$HEDCUT' diff '$OUT/print.png' '$OUT/print.tif' --max 0 --mean 0 >/dev/null && python3 -c \"
import struct, sys; d = open('$OUT/print.tif', 'rb').read()
assert d[:4] == b'II*\\0'
ifd = struct.unpack_from('<I', d, 4)[0]
tags = {}
for e in range(struct.unpack_from('<H', d, ifd)[0]):
    tag, typ, n, v = struct.unpack_from('<HHII', d, ifd + 2 + 12 * e)
    tags[tag] = struct.unpack_from('<II', d, v) if typ == 5 else v & 0xFFFF if typ == 3 else v
x, y = tags[282], tags[283]
sys.exit(0 if x[0] / x[1] == 254 and y[0] / y[1] == 254 and tags[296] == 2 and tags[256] == 1000 else 1)\""
# A clip's frames as SVG and as PDF, one file each, numbered from 1.
mkdir -p "$OUT/svg-frames" "$OUT/pdf-frames"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/svg-frames/%04d.svg" --frames 3 --loglevel warning
check "a clip's SVG frames: 3 files" bash -c "[ -s '$OUT/svg-frames/0001.svg' ] && [ -s '$OUT/svg-frames/0003.svg' ] && [ ! -e '$OUT/svg-frames/0004.svg' ]"
check "each SVG frame is whole" bash -c "for f in '$OUT'/svg-frames/*.svg; do grep -q '<g id=\"dots\"' \"\$f\" && tail -1 \"\$f\" | grep -q '^</svg>$' || exit 1; done"
check "the SVG frames differ (the clip moves)" bash -c "! cmp -s '$OUT/svg-frames/0001.svg' '$OUT/svg-frames/0003.svg'"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/pdf-frames/f%d.pdf" --frames 2 --loglevel warning
check "a clip's PDF frames" bash -c "head -c 5 '$OUT/pdf-frames/f2.pdf' | grep -q '^%PDF-' && [ ! -e '$OUT/pdf-frames/f3.pdf' ]"
# Tone controls: identity settings are the default bytes; each control changes the output.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/tone-id.png" --contrast 1 --gamma 1 --background keep --loglevel warning
check "--contrast 1 --gamma 1 --background keep is the default output" cmp -s "$OUT/tone-id.png" "$OUT/a.png"
for opt in "--contrast 1.5" "--gamma 1.8" "--auto-levels" "--background paper"; do
  # shellcheck disable=SC2086
  "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/tone.png" $opt -y --loglevel warning
  check "$opt changes the output" bash -c "! cmp -s '$OUT/tone.png' '$OUT/a.png'"
done
# --max-pixels at exactly the picture's size takes it (it was called corrupt: libav counts
# the decoder's padded rows against its own limit); one less refuses it.
check "--max-pixels equal to the size converts it" "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/limit.png" -y --max-pixels 135300 --loglevel warning
check "--max-pixels one less refuses it" bash -c "! '$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/limit.png' -y --max-pixels 135299 2>/dev/null"
# A batch whose inputs share a stem writes each under its whole name, none lost.
mkdir -p "$OUT/stems"; cp "$CLIPS/chelsea.png" "$OUT/stems/a.png"
"$HEDCUT" "$OUT/stems/a.png" "$OUT/a.jpg" "$CLIPS/coffee.png" -o "$OUT/stems-out/" -y --loglevel warning
check "a batch with stems that meet: every input its own output" bash -c "[ \$(ls '$OUT/stems-out' | wc -l) = 3 ] && [ -e '$OUT/stems-out/a.png.png' ] && [ -e '$OUT/stems-out/a.jpg.png' ] && [ -e '$OUT/stems-out/coffee.png' ]"
mkdir -p "$OUT/two"; cp "$CLIPS/chelsea.png" "$OUT/two/x.png"; cp "$CLIPS/chelsea.png" "$OUT/x.png"
"$HEDCUT" "$OUT/stems/a.png" "$OUT/two/x.png" "$OUT/x.png" -o "$OUT/collide/" -y --loglevel warning 2>"$OUT/collide.err"; rc=$?
check "a batch whose names still meet is refused before it starts (rc $rc)" bash -c "[ $rc = 2 ] && grep -q 'would be written here' '$OUT/collide.err' && [ ! -e '$OUT/collide/a.png' ]"
# An output name at the file system's limit on a name (255 bytes here) is written: its
# temporary, longer by ".tmp-PID", is shortened instead (it failed: "File name too long").
long=$(printf 'n%.0s' $(seq 1 251))
check "an output name at the limit is written" "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/$long.png" -y --loglevel warning
check "an output name at the limit: the file, no temporary" bash -c "[ -e '$OUT/$long.png' ] && ! ls -a '$OUT' | grep -q 'tmp-'"
# Transparent pixels are drawn as paper (flattened onto white), and said so; they were ink.
python3 - "$OUT/alpha.png" <<'PY'
import struct, sys, zlib
w, h = 96, 64
rows = b"".join(b"\0" + b"".join((bytes((0, 0, 0, 0)) if x < 48 else bytes(((x * 5) % 256, (y * 4) % 256, 128, 255))) for x in range(w)) for y in range(h))
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
open(sys.argv[1], "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
PY
"$HEDCUT" "$OUT/alpha.png" -o "$OUT/alpha-out.png" -y 2>"$OUT/alpha.err"
check "transparent pixels: said so" grep -q "alpha.png: its transparent pixels are drawn as paper" "$OUT/alpha.err"
python3 - "$OUT/alpha-out.png" >"$OUT/alpha-left.txt" <<'PY'
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
w, h = struct.unpack(">II", d[16:24]); bitdepth, ctype = d[24], d[25]
idat, i = b"", 8
while i < len(d):
    n = struct.unpack(">I", d[i:i + 4])[0]; t = d[i + 4:i + 8]
    if t == b"IDAT": idat += d[i + 8:i + 8 + n]
    i += 12 + n
raw = zlib.decompress(idat); bpp = {0: 1, 2: 3}[ctype]; stride = w * bpp
prev, dark = bytearray(stride), 0
for y in range(h):
    f, row = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for x in range(stride):
        a = row[x - bpp] if x >= bpp else 0; b = prev[x]; c = prev[x - bpp] if x >= bpp else 0
        p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
        row[x] = (row[x] + [0, a, b, (a + b) // 2, a if pa <= pb and pa <= pc else (b if pb <= pc else c)][f]) & 255
    dark += sum(1 for x in range(0, 40 * bpp, bpp) if row[x] < 128)
    prev = row
print(dark)
PY
check "transparent pixels: the left half is paper ($(cat "$OUT/alpha-left.txt") dark pixels)" test "$(cat "$OUT/alpha-left.txt")" -lt 20
summary
