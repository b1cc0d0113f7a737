#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ from the bundled photos with the current build.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/images
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
build/hedcut clips/chelsea.png -o "$out/chelsea-hedcut.png" -y --debug-dir "$tmp/chelsea"
build/hedcut clips/coffee.png -o "$out/coffee-hedcut.png" -y
for f in 01-tone 02-lines 03-features 04-field-lic 05-stripes-t0 06-stripes-t1 07-grid; do
  cp "$tmp/chelsea/$f.png" "$out/chelsea-$f.png"
done

build/hedcut-quality clips/chelsea.png --dot-map-dir "$out" >/dev/null
echo "wrote the dot map"
