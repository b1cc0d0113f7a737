#!/usr/bin/env bash
# The benchmark cases of issue 12, one JSON line each, the same on any machine: a still at
# 450 x 600 and at 1920 x 1080, the video loop at 720 x 528 and at 1920 x 1080 (warm, as a
# user runs it, with the CPU's flow and with the GPU's), and with --scaling the still from 256^2 to 4096^2 (time and memory
# against pixel count), and with --tiles a 4096^2 still whole and in tiles (--gpu-tile) and an
# 8192^2 still, which the default --gpu-memory draws in tiles. Each line names the GPU's renderer and EGL platform, so that runs
# on different machines can be told apart; wall times include the start-up (EGL, program
# compilation), as a user waits for them.
#   bench/bench_cases.sh [BUILD_DIR] [--scaling]
# On a machine with an NVIDIA GPU the EGL device platform is tried first (docs/benchmarks.md);
# `hedcut --gpu-info` says which platform a run got.
set -euo pipefail
cd "$(dirname "$0")/.."
B=build
SCALING=0 TILES=0
for a in "$@"; do
  case "$a" in
    --scaling) SCALING=1 ;;
    --tiles) TILES=1 ;;
    *) B=$a ;;
  esac
done
H="$B/hedcut"
MK="$B/tests/hedcut-make-clip"
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
info=$("$H" --gpu-info)
renderer=$(sed -n 's/^renderer: *//p' <<<"$info")
platform=$(sed -n 's/^platform: *//p' <<<"$info")
json() { printf '{"case":"%s","width":%d,"height":%d,%s,"renderer":"%s","platform":"%s"}\n' "$1" "$2" "$3" "$4" "$renderer" "$platform"; }

# A still of w x h: the bundled coffee cup magnified to cover it (make-clip's first frame).
still() {  # w h out
  local w=$1 h=$2 s
  s=$(awk -v w="$1" -v h="$2" 'BEGIN { a = w / 600; b = h / 400; printf "%.4f", (a > b ? a : b) * 1.001 }')
  "$MK" clips/coffee.png "$T/still%04d.png" --width "$w" --height "$h" --scale "$s" --frames 1 --dx 0 >/dev/null
  mv "$T/still0001.png" "$3"
}
run_still() {  # name w h [hedcut options...]
  local out passes wall rss name=$1 w=$2 h=$3
  shift 3
  still "$w" "$h" "$T/in.png"
  # The wall time and memory as a user gets them; then the passes' own times, which
  # --timings measures with a glFinish around each (slower in all, so a second run; not
  # for tiles, whose passes run once a tile).
  out=$( { /usr/bin/time -f '%e %M' "$H" "$T/in.png" -o "$T/out.png" -y --loglevel warning "$@"; } 2>&1)
  read -r wall rss < <(tail -1 <<<"$out")
  if [ $# -eq 0 ]; then
    passes=$("$H" "$T/in.png" -o "$T/out.png" -y --timings 2>&1 | awk '$1 == "total" { print $2 }')
    json "$name" "$w" "$h" "\"wall_s\":$wall,\"passes_ms\":$passes,\"peak_rss_kib\":$rss"
  else
    json "$name" "$w" "$h" "\"wall_s\":$wall,\"peak_rss_kib\":$rss,\"options\":\"$*\""
  fi
}
run_video() {  # name w h frames [hedcut options...]
  "$MK" clips/city.mp4 "$T/clip.mkv" --video --width "$2" --height "$3" --frames "$4" --crf 20 >/dev/null
  local out fps wall rss name=$1 w=$2 h=$3 n=$4
  shift 4
  out=$( { /usr/bin/time -f '%e %M' "$H" "$T/clip.mkv" -o "$T/out.mp4" -y "$@"; } 2>&1)
  fps=$(sed -n 's/.*frames in [0-9.]* s (\([0-9.]*\) fps).*/\1/p' <<<"$out")
  read -r wall rss < <(tail -1 <<<"$out")
  json "$name" "$w" "$h" "\"frames\":$n,\"fps\":$fps,\"wall_s\":$wall,\"peak_rss_kib\":$rss"
}

if [ "$TILES" = 1 ]; then
  run_still tiles-4096-whole 4096 4096
  run_still tiles-4096-core-2048 4096 4096 --gpu-tile 2048
  run_still tiles-4096-core-1024 4096 4096 --gpu-tile 1024
  run_still tiles-8192-auto 8192 8192 --max-pixels 70000000
  exit 0
fi
run_still still-450x600 450 600
run_still still-1920x1080 1920 1080
run_video video-720x528 720 528 40
run_video video-1920x1080 1920 1080 20
# The warm start's flow computed on the GPU (--warm-flow gpu) instead of the CPU: what a
# machine with a real GPU should run; on a software renderer (llvmpipe) it is the slower.
run_video video-720x528-gpu-flow 720 528 40 --warm-flow gpu
run_video video-1920x1080-gpu-flow 1920 1080 20 --warm-flow gpu
if [ "$SCALING" = 1 ]; then
  for s in 256 512 1024 2048 4096; do run_still "scaling-$s" "$s" "$s"; done
fi
