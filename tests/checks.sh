# Sourced by the test scripts: named checks, tallied; `summary` prints the tally and
# is the script's exit status (0 when nothing failed).
fails=0 passes=0
ok() { echo "ok:   $1"; passes=$((passes + 1)); }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }
summary() { echo "$passes passed, $fails failed"; [ "$fails" = 0 ]; }
