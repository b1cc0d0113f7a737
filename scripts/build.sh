#!/usr/bin/env bash
# Configures and builds hedcut in build/ (Release). Needs the packages of install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
gen=()
if command -v ninja >/dev/null 2>&1; then gen=(-G Ninja); fi
if [ ! -f build/CMakeCache.txt ]; then cmake -S . -B build "${gen[@]}" -DCMAKE_BUILD_TYPE=Release; fi
cmake --build build --parallel "$(nproc)"
