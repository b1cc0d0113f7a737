#!/usr/bin/env bash
# The SVG's tone against the raster's on photos the vector fit was not tuned on
# (docs/vector.md, issue 38): the five of OpenCV's sample photos from Debian's opencv-doc
# that tests/heldout-photos.txt names
# (scripts/fetch-heldout.sh fetches them once), after the bundled stills,
# by hedcut-vector-bench (tone PSNR blurred at 4 px against the input's luminance, the
# SVG rasterised by librsvg at 8 x).
#   bench/svg_tone.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
D=$(scripts/fetch-heldout.sh "$B")
mapfile -t photos < <(grep -v '^#' tests/heldout-photos.txt | awk -v d="$D" 'NF { print d "/" $1 }')
exec "$B/hedcut-vector-bench" "$(mktemp -d)" "${photos[@]}"
