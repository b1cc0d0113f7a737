#!/usr/bin/env bash
# Fetches the photos the SVG's tone fit was not tuned on (docs/vector.md, issue 38): the
# sample photos of Debian's opencv-doc, unpacked under BUILD/coherence/pkg (apt-get
# download, no install: a Debian image may leave /usr/share/doc out). Once; a second run
# finds them. Prints the folder that holds them. GpuSvg.HeldOutPhotosKeepTheRastersTone
# and bench/svg_tone.sh read them; the test reports SKIP without them.
#   scripts/fetch-heldout.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
P="$B/coherence/pkg"
D="$P/x/usr/share/doc/opencv-doc/examples/data"
if [ ! -f "$D/baboon.jpg" ]; then
  mkdir -p "$P"
  (cd "$P" && { ls opencv-doc_*.deb >/dev/null 2>&1 || apt-get download opencv-doc >/dev/null; })
  dpkg -x "$(ls "$P"/opencv-doc_*.deb | head -1)" "$P/x"
fi
echo "$D"
