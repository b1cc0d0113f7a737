#!/usr/bin/env bash
# Video benchmark: fps with warm starts and with --cold on a 720x528 clip (the bundled
# clips/city.mp4 scaled up and played forwards and backwards to 80 frames), the mean
# time of each pass, and peak RSS for 80 frames against 20 (memory must stay flat).
#   bench/bench_video.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$B/tests/hedcut-make-clip" clips/city.mp4 "$T/c80.mkv" --video --width 720 --height 528 --frames 80 --crf 20
"$B/tests/hedcut-make-clip" clips/city.mp4 "$T/c20.mkv" --video --width 720 --height 528 --frames 20 --crf 20
"$B/hedcut" --gpu-info
rss() { /usr/bin/time -f %M "$@" 2>&1 >/dev/null | tail -1; }
echo "== warm, 80 frames"; "$B/hedcut" "$T/c80.mkv" -o "$T/w.mp4" -y --quiet 2>&1 | tail -1 || true
"$B/hedcut" "$T/c80.mkv" -o "$T/w.mp4" -y 2>&1 | tail -1
echo "== cold, 80 frames"; "$B/hedcut" "$T/c80.mkv" -o "$T/c.mp4" -y --cold 2>&1 | tail -1
echo "== per pass (warm, synchronous timing)"; "$B/hedcut" "$T/c80.mkv" -o "$T/t.mp4" -y --timings --quiet 2>&1
echo "== per pass (cold, synchronous timing)"; "$B/hedcut" "$T/c80.mkv" -o "$T/t.mp4" -y --timings --quiet --cold 2>&1
r80=$(rss "$B/hedcut" "$T/c80.mkv" -o "$T/r80.mp4" -y --quiet)
r20=$(rss "$B/hedcut" "$T/c20.mkv" -o "$T/r20.mp4" -y --quiet)
echo "== peak RSS: 80 frames ${r80} KiB, 20 frames ${r20} KiB, ratio $(awk -v a="$r80" -v b="$r20" 'BEGIN { printf "%.3f", a / b }')"
