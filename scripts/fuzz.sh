#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/) with clang, ASan and UBSan in build-fuzz/, and
# runs each for SECONDS (default 60) from the seed corpus and the kept regression inputs.
# Exits 1 if a harness found a crash, a sanitizer report or a timeout; the input that
# did it is in build-fuzz/findings/HARNESS/. docs/fuzzing.md says how to keep it.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     (harnesses: image video options manifest subcommands)
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}; shift || true
HARNESSES=("${@:-image video options manifest subcommands}")
read -r -a HARNESSES <<<"${HARNESSES[*]}"
B=build-fuzz
cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DHEDCUT_FUZZ=ON -DHEDCUT_BUILD_TESTS=OFF -DHEDCUT_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  >/dev/null
cmake --build "$B" --target fuzzers
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for h in "${HARNESSES[@]}"; do
  mkdir -p "$B/corpus-$h" "$B/findings/$h"
  echo "== fuzz_$h for ${SECONDS_EACH} s"
  # The first corpus folder is the working one (grows); the others are read-only seeds.
  seeds=("fuzz/corpus/$h")
  [ -d "fuzz/regressions/$h" ] && seeds+=("fuzz/regressions/$h")  # git keeps no empty folder
  if ! "$B/hedcut-fuzz-$h" "$B/corpus-$h" "${seeds[@]}" -max_total_time="$SECONDS_EACH" \
       -timeout=10 -rss_limit_mb=3072 -max_len=65536 -print_final_stats=1 -artifact_prefix="$B/findings/$h/" \
       2>"$B/fuzz-$h.log"; then
    echo "FINDING in fuzz_$h: $(ls "$B/findings/$h" | head -5)"; tail -40 "$B/fuzz-$h.log"; status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$B/fuzz-$h.log" | tr '\n' ' '; echo
done
exit $status
