#!/usr/bin/env bash
# The command line end to end on a bundled still: PNG and JPEG output of the input's
# size, byte-identical PNGs for the same seed, the debug stages, --gpu-info. Exits 77
# (CTest SKIP) when no GPU context can be made.
set -u
HEDCUT=$1 CLIPS=$2 OUT=$3
rm -rf "$OUT"; mkdir -p "$OUT"
if ! info=$("$HEDCUT" --gpu-info 2>&1); then echo "SKIP: $info"; exit 77; fi
echo "$info"
fails=0 passes=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1; shift
  if "$@"; then echo "ok:   $what"; passes=$((passes + 1)); else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
pngsize() { od -An -tu1 -j16 -N8 "$1" | awk '{printf "%d %d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}'; }

check "--gpu-info names a renderer" grep -q "renderer:" <<<"$info"
check "hedcut writes a PNG" "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/a.png" --debug-dir "$OUT/debug"
check "PNG output has the input's size" test "$(pngsize "$OUT/a.png")" = "$(pngsize "$CLIPS/chelsea.png")"
check "same seed gives a byte-identical PNG" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/b.png' && cmp -s '$OUT/a.png' '$OUT/b.png'"
check "another seed gives another PNG" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/c.png' --seed 9 && ! cmp -s '$OUT/a.png' '$OUT/c.png'"
check "JPEG output by extension" bash -c "'$HEDCUT' '$CLIPS/chelsea.png' -o '$OUT/a.jpg' && [ \"\$(head -c 3 '$OUT/a.jpg' | od -An -tx1 | tr -d ' ')\" = ffd8ff ]"
for f in 01-tone 02-lines 03-features 04-field-lic 05-stripes-t0 06-stripes-t1 07-grid 08-output; do
  check "debug stage $f.png" test -s "$OUT/debug/$f.png"
done
check "--debug-dir output equals the output" cmp -s "$OUT/debug/08-output.png" "$OUT/a.png"
check "no temporary files left" bash -c "! ls -a '$OUT' '$OUT/debug' | grep -q 'tmp-'"
check "--help tells the options" bash -c "'$HEDCUT' --help | grep -q -- '--spacing' && '$HEDCUT' --help | grep -q -- '--no-lines'"
check "--version" bash -c "'$HEDCUT' --version | grep -q '^hedcut '"
echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
