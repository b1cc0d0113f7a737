#!/usr/bin/env bash
# Builds hedcut and its tests with AddressSanitizer and UndefinedBehaviorSanitizer (GCC)
# in build-asan/, and runs the whole test suite there: unit, GPU (llvmpipe through EGL),
# golden, CLI and video tests, and the fuzz regression inputs. Any sanitizer report fails
# its test. Leak checking is off: Mesa's drivers keep allocations alive to process exit.
#   scripts/sanitize.sh [ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
B=build-asan
FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEDCUT_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$B"
# The held-out photos, so that their SVG tone test runs here too instead of reporting SKIP.
scripts/fetch-heldout.sh "$B" >/dev/null || echo "sanitize.sh: held-out photos not fetched; their case reports SKIP" >&2
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$B"
ctest --output-on-failure --timeout 900 "$@"
