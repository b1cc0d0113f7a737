#!/usr/bin/env bash
# The SVG's tone against the raster's on photos the vector fit was not tuned on
# (docs/vector.md, issue 38): five of OpenCV's sample photos from Debian's opencv-doc
# (fetched with apt-get download into BUILD/coherence/pkg, once), after the bundled stills,
# by hedcut-vector-bench (tone PSNR blurred at 4 px against the input's luminance, the
# SVG rasterised by librsvg at 8 x).
#   bench/svg_tone.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
P="$B/coherence/pkg"
mkdir -p "$P"
D="$P/x/usr/share/doc/opencv-doc/examples/data"
if [ ! -f "$D/baboon.jpg" ]; then
  (cd "$P" && ls opencv-doc_*.deb >/dev/null 2>&1 || apt-get download opencv-doc >/dev/null)
  dpkg -x "$(ls "$P"/opencv-doc_*.deb | head -1)" "$P/x"
fi
# A player's portrait, a face with fur, a painting, a small picture, a facade.
exec "$B/hedcut-vector-bench" "$(mktemp -d)" "$D/messi5.jpg" "$D/baboon.jpg" "$D/starry_night.jpg" \
  "$D/HappyFish.jpg" "$D/building.jpg"
