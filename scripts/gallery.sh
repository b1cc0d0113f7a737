#!/usr/bin/env bash
# The gallery (docs/gallery.md): every style and the effect of the main parameters on
# crops of the bundled stills, made by this build, so the pictures stay true to the code.
#   scripts/gallery.sh [BUILD_DIR]
# Writes docs/images/gallery/*.png and docs/gallery.md.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
H="$B/hedcut"
MK="$B/tests/hedcut-make-clip"
G=docs/images/gallery
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
rm -rf "$G"
mkdir -p "$G"

# The inputs: the cat's eyes at the still's own scale, the coffee cup at half size.
"$MK" clips/chelsea.png "$T/eyes%04d.png" --width 240 --height 160 --x0 110 --y0 50 --frames 1 --dx 0 >/dev/null
"$MK" clips/coffee.png "$T/cup%04d.png" --width 240 --height 200 --scale 0.5 --frames 1 --dx 0 >/dev/null

rows=()
# render NAME INPUT CAPTION OPTIONS...
render() {
  local name=$1 in=$2 caption=$3
  shift 3
  "$H" "$T/${in}0001.png" -o "$G/$name.png" -y --quiet "$@"
  rows+=("$name|$caption|$*")
}

render default eyes "the paper's defaults: dots, hatching where dark, feature lines"
render stipple eyes "pure stippling" --smax 100
render hatch eyes "pure hatching" --smax 0
render nolines eyes "no feature lines" --no-lines
render d4 eyes "spacing d = 4" -d 4
render d8 eyes "spacing d = 8" -d 8
render d12 eyes "spacing d = 12 (s_max and line width follow d)" -d 12
render d12abs eyes "d = 12 with the old absolute s_max of 3 px" -d 12 --smax 3
render smax03 eyes "less hatching: s_max = 0.3 d" --smax-rel 0.3
render smax045 eyes "more hatching: s_max = 0.45 d" --smax-rel 0.45
render q0 eyes "no isophotes in the feature map (q = 0): the field follows the lines only" -q 0
render q4 eyes "four isophote levels (q = 4)" -q 4
render nosmooth eyes "without the phase smoothing after synthesis" --phase-smoothing 0
render enhance eyes "dot-shape enhancement (§6.4): dots re-centred in their Voronoi cells" --enhance-dots
render enhancestip eyes "pure stippling with dot-shape enhancement (compare: pure stippling)" --smax 100 --enhance-dots
render adaptive eyes "tone-adaptive spacing (§5.2, §7.2): a denser grid in dark tone" --adaptive-spacing 0.5,1
render adaptive2 eyes "tone-adaptive spacing from 0.35 d at black" --adaptive-spacing 0.35,1
render paperwin eyes "the paper's full stripe window" --window paper
render contrast eyes "contrast 1.6" --contrast 1.6
render gamma eyes "gamma 1.8 (lighter mid-tones)" --gamma 1.8
render navy eyes "navy ink on cream paper" --ink navy --paper cream
render mosaic eyes "tile mosaics (§7.3): a square per grid cell in the input's colour" --style mosaic
render cup cup "the cup, defaults"
render cuppaper cup "the cup, --background paper: the flat, light table left white" --background paper
render cuplevels cup "the cup, --auto-levels" --auto-levels
render cupacross cup "the cup, --dots-across 25 (d from the picture's size)" --dots-across 25
render cupalong cup "the cup, --hatching along: one family of lines along the flow, as engravings" --hatching along
# The named looks (--preset NAME, presets/NAME.json).
for look in newspaper engraving stipple mosaic; do
  render "look-$look" cup "the cup, the named look $look (presets/$look.json)" --preset "$look"
done
# The single-line style is a pen's path (SVG): drawn by librsvg for its row.
"$H" "$T/eyes0001.png" -o "$T/tsp.svg" -y --quiet --style tsp
rsvg-convert -b white "$T/tsp.svg" -o "$G/tsp.png"
rows+=("tsp|the single-line style (SVG, drawn by librsvg): one pen line through every dot's centre, a loop of its size at each|--style tsp")

# The vector output (docs/vector.md): the eyes as SVG, and a 4 x close-up of one patch of
# them for each way of drawing the dots with a pen, rasterised by librsvg.
"$H" "$T/eyes0001.png" -o docs/images/eyes.svg -y --quiet
V=docs/images/vector
rm -rf "$V"
mkdir -p "$V"
for style in filled circle spiral hatch; do
  if [ "$style" = filled ]; then opts=(); else opts=(--dot-style "$style" --pen-width 0.75); fi
  "$H" "$T/eyes0001.png" -o "$T/$style.svg" -y --quiet "${opts[@]}"
  rsvg-convert --zoom 4 "$T/$style.svg" -o "$T/$style-4x.png"
  "$MK" "$T/$style-4x.png" "$T/$style-crop%04d.png" --width 240 --height 160 --x0 360 --y0 200 --frames 1 --dx 0 >/dev/null
  mv "$T/$style-crop0001.png" "$V/$style.png"
done
# A plot on an A4 sheet with a 0.3 mm pen (docs/vector.md, the plotter's workflow): the
# whole sheet, its margins white, and a close-up of the joined strokes.
"$H" clips/chelsea.png -o "$T/a4.svg" -y --quiet --page A4 --pen-width 0.3mm --plot-order
rsvg-convert -w 300 -b white "$T/a4.svg" -o "$V/a4-sheet.png"
sed -E 's/viewBox="[^"]*"/viewBox="150 100 80 50"/; s/width="210mm" height="297mm"/width="480" height="300"/' "$T/a4.svg" >"$T/a4-crop.svg"
rsvg-convert -b white "$T/a4-crop.svg" -o "$V/a4-closeup.png"

# One look at every size: the defaults (d = max(6, shorter side / 100)) on a 300-px
# thumbnail, a 512-px portrait and photos of 2000 and 4000 px, each shown whole (drawn at
# its size, area-averaged to 480 px wide by hedcut --width) and as a 480 x 320 crop at 1:1.
# The inputs are the bundled stills scaled (the larger two enlarged: their detail is the
# 600-px photo's, their spacing the rule's).
sizes=()
# size NAME SOURCE W H SCALE X0 CAPTION
size() {
  local name=$1 src=$2 w=$3 h=$4 scale=$5 x0=$6 caption=$7
  "$MK" "$src" "$T/$name%04d.png" --width "$w" --height "$h" --scale "$scale" --x0 "$x0" --frames 1 --dx 0 >/dev/null
  "$H" "$T/${name}0001.png" -o "$T/$name-full.png" -y --quiet
  "$H" "$T/${name}0001.png" -o "$G/size-$name.png" -y --quiet --width 480
  "$MK" "$T/$name-full.png" "$T/$name-crop%04d.png" --width 480 --height 320 --x0 $(( (w - 480) / 2 )) \
    --y0 $(( (h - 320) / 2 )) --frames 1 --dx 0 >/dev/null
  mv "$T/$name-crop0001.png" "$G/size-$name-crop.png"
  local d=$(( ((w < h ? w : h) + 50) / 100 ))  # spacingForPicture: rounded
  [ "$d" -lt 6 ] && d=6
  sizes+=("$name|$caption, $w × $h: d = $d")
}
size thumb clips/coffee.png 450 300 0.75 0 "a 300-px thumbnail (the cup)"
size portrait clips/chelsea.png 512 512 1.7067 60 "a 512-px portrait (the cat's face)"
size p2000 clips/coffee.png 2000 1333 3.3334 0 "a 2000-px photo (the cup, enlarged)"
size p4000 clips/coffee.png 4000 2667 6.6667 0 "a 4000-px photo (the cup, enlarged)"

{
  echo "# Gallery"
  echo
  echo "Every style and the main parameters, on two crops of the bundled stills: the eyes of"
  echo "[clips/chelsea.png](../clips/chelsea.png) (240 × 160 from (110, 50), the still's own"
  echo "scale) and [clips/coffee.png](../clips/coffee.png) at half size. Made by"
  echo "\`scripts/gallery.sh\` with this build; each picture's options are the command line"
  echo "\`hedcut INPUT -o OUTPUT OPTIONS\`. The parameters are described in the README and"
  echo "docs/method.md."
  echo
  echo "| picture | what | options |"
  echo "| --- | --- | --- |"
  for r in "${rows[@]}"; do
    IFS='|' read -r name caption opts <<<"$r"
    echo "| ![$name](images/gallery/$name.png) | $caption | \`${opts:-(none)}\` |"
  done
  echo
  echo "## One look at every size"
  echo
  echo "The defaults choose the spacing from the picture, d = max(6, shorter side / 100): the"
  echo "paper's d = 6 up to about 650 px, a hundred dots across a larger picture's shorter"
  echo "side, so that a large photo reads as a hedcut and not as a halftone of hairlines. Each"
  echo "picture drawn with the defaults, shown whole (area-averaged to 480 px wide) and as a"
  echo "480 × 320 crop of its centre at 1:1. The larger two are the bundled photo enlarged, so"
  echo "their detail is its own; their dots are the rule's. Those two are drawn from their working"
  echo "size (\`--work-spacing\`, docs/method.md), where d is 6, and their dots at the picture's size."
  echo
  echo "| whole | 1:1 crop | picture |"
  echo "| --- | --- | --- |"
  for r in "${sizes[@]}"; do
    IFS='|' read -r name caption <<<"$r"
    echo "| ![$name](images/gallery/size-$name.png) | ![$name 1:1](images/gallery/size-$name-crop.png) | $caption |"
  done
} >docs/gallery.md
echo "wrote docs/gallery.md, $(ls "$G" | wc -l) pictures in $G, docs/images/eyes.svg and $V"
