#!/usr/bin/env bash
# The option table walked (src/app/option_table.h, as `hedcut --help-markdown` prints it):
# every option that applies to video only is refused on a still, every stills-only one on
# a clip, every SVG/PDF one on a PNG output, each with one line naming it and exit 2; and
# the README's option table is the one the program prints. No GPU needed: the refusals
# come before any conversion.
#   test_option_table.sh HEDCUT CLIPS OUT ROOT
set -u
HEDCUT=$1 CLIPS=$2 OUT=$3 ROOT=$4
rm -rf "$OUT"; mkdir -p "$OUT"
fails=0 passes=0
"$HEDCUT" --help-markdown >"$OUT/table.md" || { echo "FAIL: hedcut --help-markdown"; exit 1; }
# One line an option: applies-to, the long name, and a value it takes (its default, or
# the first of its values; nothing for a flag).
python3 - "$OUT/table.md" >"$OUT/rows.txt" <<'PY'
import re, sys
for line in open(sys.argv[1]):
    cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
    if len(cells) != 5 or not cells[0].startswith("`"): continue
    names, values, default, applies = cells[0].strip("`"), cells[1], cells[2], cells[3]
    parts = names.split(" ")
    long = next((p.rstrip(",") for p in parts if p.startswith("--")), None)
    if long is None: continue
    flag = not re.search(r"--\S+ \S", names)
    value = "" if flag else (default or re.split(r",| to ", values)[0].strip() or "1")
    print(applies.replace(" ", ""), long, value, sep="\t")
PY
n=$(wc -l <"$OUT/rows.txt")
[ "$n" -gt 50 ] || { echo "FAIL: only $n options read from --help-markdown"; exit 1; }
refused() {  # KIND OPTION VALUE INPUT OUTPUT PATTERN
  local kind=$1 opt=$2 value=$3 in=$4 out=$5 pattern=$6 args=("$2")
  [ -n "$value" ] && args+=("$value")
  "$HEDCUT" "$in" -o "$out" "${args[@]}" >"$OUT/stdout" 2>"$OUT/stderr"
  local rc=$? lines
  lines=$(wc -l <"$OUT/stderr")
  if [ $rc -eq 2 ] && [ "$lines" -eq 1 ] && grep -qE "^hedcut: error: $opt: $pattern" "$OUT/stderr" && [ ! -e "$out" ]; then
    passes=$((passes + 1))
  else
    echo "FAIL: $kind option $opt ${value:+$value }on $in -> $(basename "$out"): exit $rc, $lines line(s):"
    sed 's/^/    /' "$OUT/stderr"
    fails=$((fails + 1))
  fi
}
while IFS=$'\t' read -r applies opt value; do
  case "$applies" in
    video) refused video "$opt" "$value" "$CLIPS/chelsea.png" "$OUT/out.png" "applies to video only" ;;
    stills) refused stills "$opt" "$value" "$CLIPS/city.mp4" "$OUT/out.mp4" "applies to stills only" ;;
    SVG,PDF) refused vector "$opt" "$value" "$CLIPS/chelsea.png" "$OUT/out.png" "applies to SVG and PDF output only" ;;
  esac
done <"$OUT/rows.txt"
echo "ok:   $passes options refused where they do nothing (of $n in the table)"
for kind in video stills SVG,PDF; do
  grep -q "^$kind	" "$OUT/rows.txt" || { echo "FAIL: no $kind option in the table"; fails=$((fails + 1)); }
done
# --help in sections, every option in one of them, and names read a|b rather than CLI11's
# enum mapping ({keep->0,paper->1} OR {0,1}).
"$HEDCUT" --help >"$OUT/help.txt"
for section in "Input and output" "The look" "The paper's method" "Video" "SVG, PDF and pen plotters" "Diagnostics and resources"; do
  if grep -qx "$section:" "$OUT/help.txt"; then passes=$((passes + 1))
  else echo "FAIL: --help has no section '$section'"; fails=$((fails + 1)); fi
done
if grep -qx "OPTIONS:\|Options:" "$OUT/help.txt"; then echo "FAIL: --help has options outside the sections"; fails=$((fails + 1))
else passes=$((passes + 1)); fi
if grep -q -- "->" "$OUT/help.txt" || ! grep -q "ENUM:{keep|paper}=keep" "$OUT/help.txt"; then
  echo "FAIL: --help shows an enum's mapping, or --background not as {keep|paper}"; fails=$((fails + 1))
else passes=$((passes + 1)); fi
if "$ROOT/scripts/readme-options.sh" --check "$HEDCUT" "$ROOT/README.md"; then passes=$((passes + 1))
else fails=$((fails + 1)); fi
echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
