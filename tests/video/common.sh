# Sourced by the video test scripts: the GPU check, the tallies and the probe.
#   PROBE must be set; OUT is emptied and made. Exits 77 (CTest SKIP) without a GPU.
rm -rf "$OUT"; mkdir -p "$OUT"
if ! info=$("$HEDCUT" --gpu-info 2>&1); then echo "SKIP: $info"; exit 77; fi
fails=0 passes=0
ok() { echo "ok:   $1"; passes=$((passes + 1)); }
bad() { echo "FAIL: $1"; fails=$((fails + 1)); }
check() { local what=$1; shift; if "$@"; then ok "$what"; else bad "$what"; fi; }
fact() { "$PROBE" "$1" | awk -v k="$2" '$1 == k { $1 = ""; sub(/^ /, ""); print }'; }
