#!/usr/bin/env bash
# Quick start on a fresh Debian 12 machine: installs what hedcut needs, builds it, and
# turns the bundled photo clips/chelsea.png into out/chelsea-hedcut.png (with every
# intermediate stage in out/chelsea-stages/).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
mkdir -p out
build/hedcut --gpu-info
build/hedcut clips/chelsea.png -o out/chelsea-hedcut.png --debug-dir out/chelsea-stages --timings
echo "wrote out/chelsea-hedcut.png and out/chelsea-stages/"
