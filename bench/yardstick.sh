#!/usr/bin/env bash
# The coherence suite's clips (bench/suite_clips.sh) converted by several runs side by side
# and judged in one `hedcut metrics` call a clip, with a flow of another family than every
# warm-start setting (DeepFlow by default, from OpenCV's contrib optflow): a DIS yardstick
# favours the DIS setting nearest it (docs/coherence.md, "Judged by another family").
#   bench/yardstick.sh [--flow deepflow|tvl1|dis-fine] [--build DIR] [--only CLIP,...]
#                      [--cold PROGRAM] RUN...
# Each RUN is LABEL=PROGRAM [hedcut options]: e.g. base=/tmp/f5086b/hedcut, or
# medium="build/hedcut --warm-flow medium". Each program's --cold run is the ratio's
# denominator for its own warm runs, or with --cold that program's for all of them (for
# changes that leave cold frames as they were; check that they do). Prints one JSON line a
# clip and run, then a table.
# Outputs are cached in DIR/coherence/yardstick/ by label: REUSE=1 keeps them.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
B=build FLOW=deepflow ONLY="" COLD=""
RUNS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --flow) FLOW=$2; shift 2 ;;
    --build) B=$2; shift 2 ;;
    --only) ONLY=$2; shift 2 ;;
    --cold) COLD=$2; shift 2 ;;
    *=*) RUNS+=("$1"); shift ;;
    *) echo "bench/yardstick.sh: $1: expected LABEL=PROGRAM [options]" >&2; exit 2 ;;
  esac
done
[ ${#RUNS[@]} -gt 0 ] || { echo "bench/yardstick.sh: no RUN given (LABEL=PROGRAM [options])" >&2; exit 2; }
C="$ROOT/$B/coherence"
H="$ROOT/$B/hedcut"
MK="$ROOT/$B/tests/hedcut-make-clip"
# shellcheck source=bench/suite_clips.sh
. "$ROOT/bench/suite_clips.sh"
Y="$C/yardstick"
mkdir -p "$Y"
RES="$Y/results.jsonl"
: > "$RES"
for entry in "${CLIPS[@]}"; do
  IFS='|' read -r name _ _ _ <<<"$entry"
  if [ -n "$ONLY" ] && [[ ",$ONLY," != *",$name,"* ]]; then continue; fi
  make_suite_clip "$entry"
  outs=() labels=() colds=()
  for run in "${RUNS[@]}"; do
    label=${run%%=*}
    read -r -a cmd <<<"${run#*=}"
    prog=${COLD:-${cmd[0]}}
    key=$(echo "$prog" | md5sum | cut -c1-8)
    cold="$Y/$name-cold-$key.mkv"
    if [ "${REUSE:-0}" != 1 ] || [ ! -f "$cold" ]; then "$prog" "$clip" -o "$cold" -y --quiet --cold; fi
    warm="$Y/$name-$label.mkv"
    if [ "${REUSE:-0}" != 1 ] || [ ! -f "$warm" ]; then
      s=$(date +%s.%N)
      "${cmd[@]}" "$clip" -o "$warm" -y --quiet
      awk -v a="$(date +%s.%N)" -v b="$s" 'BEGIN { printf "%.2f\n", a - b }' > "$Y/$name-$label.seconds"
    fi
    outs+=("$warm")
    labels+=("$label")
    colds+=("$cold")
  done
  # Each distinct cold once, after the warm runs.
  mapfile -t ucolds < <(printf '%s\n' "${colds[@]}" | awk '!seen[$0]++')
  "$H" metrics "$clip" "${outs[@]}" "${ucolds[@]}" --flow "$FLOW" --every 1000 \
    --labels "$(IFS=,; echo "${labels[*]}"),$(for c in "${ucolds[@]}"; do printf '%s,' "$(basename "$c" .mkv)"; done | sed 's/,$//')" \
    > "$Y/$name-$FLOW.json"
  python3 - "$Y/$name-$FLOW.json" "$name" "$FLOW" "$Y" "${labels[@]}" -- "${colds[@]}" >> "$RES" <<'PY'
import json, os, sys
j = json.load(open(sys.argv[1])); name, flow, ydir = sys.argv[2], sys.argv[3], sys.argv[4]
rest = sys.argv[5:]; k = rest.index("--"); labels, colds = rest[:k], rest[k + 1:]
by = {o["label"]: o for o in j["outputs"]}
for label, cold in zip(labels, colds):
    w, c = by[label], by[os.path.basename(cold)[:-4]]
    sec = open(os.path.join(ydir, f"{name}-{label}.seconds")).read().strip()
    print(json.dumps({"clip": name, "run": label, "yardstick": flow, "frames": j["frames"],
                      "raw_warm_over_cold": w["e_warp"]["mae_raw"] / c["e_warp"]["mae_raw"],
                      "blurred_over_input": w["blurred_over_input"],
                      "tone_warm_minus_cold_db": w["tone_psnr_db"] - c["tone_psnr_db"],
                      "warm_seconds": float(sec)}))
PY
  echo "== $name done" >&2
done
cat "$RES"
python3 - "$RES" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
runs = list(dict.fromkeys(r["run"] for r in rows))
print("\n| clip | " + " | ".join(runs) + " |")
print("| --- |" + " --- |" * len(runs))
for clip in dict.fromkeys(r["clip"] for r in rows):
    cells = []
    for run in runs:
        r = next(x for x in rows if x["clip"] == clip and x["run"] == run)
        cells.append(f"{r['raw_warm_over_cold']:.3f}, {r['blurred_over_input']:.2f}×, {r['tone_warm_minus_cold_db']:+.2f} dB, {r['warm_seconds']:.1f} s")
    print(f"| {clip} | " + " | ".join(cells) + " |")
PY
