#!/usr/bin/env bash
# Every test suite of the GPU test binary is one CTest runs (tests/CMakeLists.txt lists
# them, one CTest test a suite): a suite left out of the list would never run.
#   check_suites.sh BINARY SUITE...
set -u
BIN=$1; shift
listed=" $* "
fails=0
while read -r suite; do
  case "$listed" in
    *" $suite "*) ;;
    *) echo "FAIL: suite $suite is in $(basename "$BIN") but not in tests/CMakeLists.txt's list"; fails=$((fails + 1)) ;;
  esac
done < <("$BIN" --gtest_list_tests | sed -n 's/^\([A-Za-z0-9_]*\)\.$/\1/p')
[ "$fails" -eq 0 ] && echo "ok: every suite of $(basename "$BIN") is run"
[ "$fails" -eq 0 ]
