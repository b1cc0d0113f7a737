#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine: installs what hedcut needs, builds it, turns
# the bundled clip clips/city.mp4 into out/city-hedcut.mp4, and the bundled photo
# clips/chelsea.png into out/chelsea-hedcut.png (every stage in out/chelsea-stages/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
build/hedcut --gpu-info
build/hedcut clips/city.mp4 -o out/city-hedcut.mp4 -y
build/hedcut clips/chelsea.png -o out/chelsea-hedcut.png -y --debug-dir out/chelsea-stages --timings
echo "wrote out/city-hedcut.mp4, out/chelsea-hedcut.png and out/chelsea-stages/"
