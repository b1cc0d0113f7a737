# Sourced by the video test scripts: the GPU check, the tallies and the probe.
#   PROBE must be set; OUT is emptied and made. Exits 77 (CTest SKIP) without a GPU.
rm -rf "$OUT"; mkdir -p "$OUT"
if ! info=$("$HEDCUT" --gpu-info 2>&1); then echo "SKIP: $info"; exit 77; fi
. "$(dirname "${BASH_SOURCE[0]}")/../checks.sh"
# Waits (up to 10 s) until process $1 has its SIGINT handler in place: a background job
# of a script starts with SIGINT ignored, so a signal sent before hedcut installs its
# handler would be lost, and the run would go on to the end.
catching() {
  local pid=$1 mask
  for _ in $(seq 1 100); do
    mask=$(awk '/^SigCgt:/ { print $2 }' "/proc/$pid/status" 2>/dev/null) || return 1
    [ -n "$mask" ] && [ $((0x$mask & 2)) != 0 ] && return 0
    sleep 0.1
  done
  return 1
}
fact() { "$PROBE" "$1" | awk -v k="$2" '$1 == k { $1 = ""; sub(/^ /, ""); print }'; }
