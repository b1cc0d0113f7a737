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

# Tiles (docs/method.md §10): chelsea at twice its size in 12 tiles of 256 px cores, and
# where its pixels differ from the whole run's.
build/tests/hedcut-make-clip clips/chelsea.png "$tmp/big%04d.png" --width 902 --height 600 --scale 2 --frames 1 --dx 0 >/dev/null
build/hedcut "$tmp/big0001.png" -o "$tmp/whole.png" -y --loglevel warning
build/hedcut "$tmp/big0001.png" -o "$tmp/tiled.png" -y --gpu-tile 256 --loglevel warning
build/hedcut diff "$tmp/whole.png" "$tmp/tiled.png" --max 0 --mean 0 --diff-dir "$tmp/diff" >/dev/null || true
cp "$tmp/diff/frame00000-diff.png" "$out/chelsea-tiled-diff.png"
# 240 x 240 px of the tiled run about the point (512, 256) where four cores meet.
build/tests/hedcut-make-clip "$tmp/tiled.png" "$tmp/seams%04d.png" --width 240 --height 240 --x0 392 --y0 136 --frames 1 --dx 0 >/dev/null
cp "$tmp/seams0001.png" "$out/chelsea-tiled-seams.png"

build/hedcut-quality clips/chelsea.png --dot-map-dir "$out" >/dev/null
echo "wrote the dot map"
