#!/usr/bin/env bash
# Builds hedcut and runs the whole test suite (unit, GPU through EGL, golden, CLI).
# GPU tests report SKIP where no EGL context can be made; on a CPU-only machine Mesa's
# llvmpipe provides one.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
cd build
ctest -j2 --output-on-failure --timeout 600 "$@"
