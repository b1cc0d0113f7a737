#!/usr/bin/env bash
# A clip cut into segments, converted apart and joined (docs/segments.md): hedcut plan,
# run-segment and join, run here by a plain loop (and GNU parallel where it is
# installed). The joined clip has every frame once with the input's timestamps and its
# audio; a part run again is not redone; a missing or broken part is named by join,
# which writes nothing, and --resume prints the Slurm command for just those; the seams'
# warping error stays near the segments' own. Exit 77 without a GPU.
set -u
HEDCUT=$1 MAKECLIP=$2 PROBE=$3 CLIPS=$4 OUT=$5
# shellcheck source=../video/common.sh
source "$(dirname "$0")/../video/common.sh"

# 48 frames panned over the cat, with an AAC track.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/in.mp4" --width 192 --height 128 --frames 48 --dx 0.7 --dy 0.3 --audio >/dev/null

"$HEDCUT" plan "$OUT/in.mp4" --segments 3 -o "$OUT/plan" -- --seed 3 >"$OUT/plan.out" 2>"$OUT/plan.err"; rc=$?
check "plan: exit 0 (rc $rc)" test $rc = 0
M=$OUT/plan/manifest.json
check "plan: the manifest, the Slurm script and the parallel script" test -f "$M" -a -x "$OUT/plan/hedcut.sbatch" -a -x "$OUT/plan/parallel.sh"
check "plan: 3 segments covering the 48 frames" python3 -c "
import json; m = json.load(open('$M')); s = m['segments']
assert len(s) == 3 and m['frames'] == 48
assert s[0]['start_frame'] == 0 and all(a['start_frame'] + a['frames'] == b['start_frame'] for a, b in zip(s, s[1:]))
assert s[-1]['start_frame'] + s[-1]['frames'] == 48
assert s[0]['warmup'] == 0 and all(x['warmup'] > 0 for x in s[1:]), 'warm-up before each cut that is not a scene cut'
assert s[0]['fade_in'] == 0 and all(0 < x['fade_in'] < x['frames'] for x in s[1:]), 'a fade at each cut within the shot'
assert [x['tail'] for x in s] == [x['fade_in'] for x in s[1:]] + [0], 'each segment renders the next fade'
assert m['args'] == ['--seed', '3'] and len(m['input_sha256']) == 64"
check "plan: the array runs one task per segment" grep -q '^#SBATCH --array=0-2$' "$OUT/plan/hedcut.sbatch"
check "plan: each task reads its index from SLURM_ARRAY_TASK_ID" grep -q 'run-segment .* --index "$SLURM_ARRAY_TASK_ID"' "$OUT/plan/hedcut.sbatch"

# A killed run-segment's or join's temporaries (a gone process's pid) are cleared by the
# next run of the same file: the head and tail files' as well as the part's.
dead=$(sh -c 'echo $$')
mkdir -p "$OUT/plan/parts"
stale=()
for f in part-00001.head part-00000.tail part-00001.tail; do
  [ -n "$(python3 -c "import json,sys; m=json.load(open('$M')); print(any(s.get('head','').endswith('${f}.mkv') or s.get('tail_file','').endswith('${f}.mkv') for s in m['segments']) or '')")" ] || continue
  touch "$OUT/plan/parts/.$f.tmp-$dead.mkv"; stale+=("$OUT/plan/parts/.$f.tmp-$dead.mkv")
done
touch "$OUT/.joined.tmp-$dead.mp4"
for i in 0 1 2; do "$HEDCUT" run-segment "$M" --index "$i" --quiet 2>"$OUT/seg$i.err" || echo "segment $i failed" >>"$OUT/seg.fail"; done
check "run-segment clears a killed run's head and tail temporaries (${#stale[@]} of them)" bash -c "[ ${#stale[@]} -gt 0 ] && ! ls -a '$OUT/plan/parts' | grep -q 'tmp-$dead'"
check "run-segment: every segment converts" test ! -e "$OUT/seg.fail"
P1=$OUT/plan/parts/part-00001.mp4
before=$(stat -c %Y.%s "$P1")
sleep 1
"$HEDCUT" run-segment "$M" --index 1 2>"$OUT/again.err"; rc=$?
check "run-segment again: exit 0, said, not redone (rc $rc)" bash -c "[ $rc = 0 ] && grep -q 'already whole' '$OUT/again.err' && [ \"\$(stat -c %Y.%s '$P1')\" = '$before' ]"
"$HEDCUT" run-segment "$M" --index 3 2>"$OUT/idx.err"; rc=$?
check "run-segment --index past the end: exit 1, named (rc $rc)" bash -c "[ $rc = 1 ] && grep -q '^hedcut: error: --index: 3 is past the last segment (2)' '$OUT/idx.err'"

"$HEDCUT" join "$M" -o "$OUT/joined.mp4" 2>"$OUT/join.err"; rc=$?
check "join clears a killed join's temporary" test ! -e "$OUT/.joined.tmp-$dead.mp4"
check "join: exit 0 (rc $rc)" test $rc = 0
jp=$(fact "$OUT/joined.mp4" pts) ip=$(fact "$OUT/in.mp4" pts)
check "join: the fades' own files are gone (hidden temporaries too)" bash -c "! ls -a '$OUT/plan/parts' | grep -q fade"
check "join: every frame once, the input's timestamps" bash -c "[ '$jp' = '$ip' ] && [ '$(fact "$OUT/joined.mp4" video_frames)' = 48 ]"
check "join: the input's audio, once, whole" bash -c "[ '$(fact "$OUT/joined.mp4" audio_codec)' = aac ] && [ '$(fact "$OUT/joined.mp4" audio_packets)' = '$(fact "$OUT/in.mp4" audio_packets)' ]"

# Each segment is the conversion of its frames: segment 0 (no warm-up) is exactly a
# --frames run of the clip's start with the parts' encoding.
n0=$(python3 -c "import json; print(json.load(open('$M'))['segments'][0]['frames'])")
"$HEDCUT" "$OUT/in.mp4" -o "$OUT/first.mkv" --frames "$n0" --seed 3 --quiet --no-audio --joinable
"$HEDCUT" diff "$OUT/first.mkv" "$OUT/plan/parts/part-00000.mp4" --max 0 --mean 0 >"$OUT/diff0.txt"
check "segment 0 is the clip's first frames converted" test $? = 0

# The seams: the raw warping error (hedcut metrics) of the pairs across each cut, over
# its cross-fade, against the median of the pairs inside the segments. Each segment's grid
# is its own, so a hard cut within a shot jumps from one dot lattice to another (about
# 2.5 times the median, a cold frame's jump; docs/segments.md); the fade spreads that
# jump over its frames.
"$HEDCUT" metrics "$OUT/in.mp4" "$OUT/joined.mp4" >"$OUT/metrics.json" 2>/dev/null
check "the seams' warping error, over the fades, within 1.2 x the segments' median" \
  python3 "$(dirname "$0")/seams.py" "$M" "$OUT/metrics.json" 1.2

# A broken part and a missing one: both named, nothing written, the rerun command given.
cp "$P1" "$OUT/p1.keep"
head -c 3000 "$OUT/p1.keep" >"$P1"
rm "$OUT/plan/parts/part-00002.mp4"
"$HEDCUT" join "$M" -o "$OUT/broken.mp4" --resume >"$OUT/resume.out" 2>"$OUT/broken.err"; rc=$?
check "join with a broken and a missing part: exit 1 (rc $rc)" test $rc = 1
check "join names the broken part" grep -q "^hedcut: error: $OUT/plan/parts/part-00001.mp4: segment 1: " "$OUT/broken.err"
check "join names the missing part" grep -q "^hedcut: error: $OUT/plan/parts/part-00002.mp4: segment 2: missing" "$OUT/broken.err"
check "join writes nothing then" bash -c "[ ! -e '$OUT/broken.mp4' ] && ! ls -a '$OUT' | grep -q 'broken.tmp-'"
check "join --resume prints the Slurm command for those two" grep -qx "sbatch --array=1,2 $OUT/plan/hedcut.sbatch" "$OUT/resume.out"
for i in 1 2; do "$HEDCUT" run-segment "$M" --index "$i" --quiet 2>>"$OUT/rerun.err"; done
"$HEDCUT" join "$M" -o "$OUT/broken.mp4" 2>>"$OUT/rerun.err"; rc=$?
check "after rerunning them, join succeeds (rc $rc)" bash -c "[ $rc = 0 ] && [ '$(fact "$OUT/broken.mp4" video_frames)' = 48 ]"
check "the rerun gives the same frames (deterministic)" "$HEDCUT" diff "$OUT/joined.mp4" "$OUT/broken.mp4" --max 0 --mean 0

# A clip with a scene cut at frame 20 and a variable frame rate: the cut near the first
# even share (16) goes to the scene cut, which needs neither warm-up nor fade; the joined
# clip keeps the uneven timestamps.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/cut.mp4" --width 192 --height 128 --frames 48 --dx 0.7 --vfr \
  --cut-to "$CLIPS/coffee.png" --cut-at 20 >/dev/null
"$HEDCUT" plan "$OUT/cut.mp4" --segments 3 -o "$OUT/cutplan" >/dev/null 2>"$OUT/cutplan.err"
check "plan: the cut placed at the scene cut, with no warm-up or fade there" python3 -c "
import json; s = json.load(open('$OUT/cutplan/manifest.json'))['segments']
assert (s[1]['start_frame'], s[1]['cut'], s[1]['warmup'], s[1]['fade_in']) == (20, 'scene cut', 0, 0), s[1]"
check "plan: says how many cuts went to scene cuts" grep -q "in 3 segments (1 cuts at scene cuts" "$OUT/cutplan.err"
for i in 0 1 2; do "$HEDCUT" run-segment "$OUT/cutplan/manifest.json" --index "$i" --quiet 2>>"$OUT/cutseg.err"; done
"$HEDCUT" join "$OUT/cutplan/manifest.json" -o "$OUT/cutjoined.mp4" 2>>"$OUT/cutseg.err"; rc=$?
cp=$(fact "$OUT/cutjoined.mp4" pts) ip=$(fact "$OUT/cut.mp4" pts)
check "variable frame rate: joined with the input's timestamps (rc $rc)" bash -c "[ $rc = 0 ] && [ -n '$ip' ] && [ '$cp' = '$ip' ]"

# Coloured ink: the fade is mixed and encoded in colour, and still joins by copy.
"$HEDCUT" plan "$OUT/in.mp4" --segments 2 -o "$OUT/navy" -- --ink navy --paper cream >/dev/null 2>&1
for i in 0 1; do "$HEDCUT" run-segment "$OUT/navy/manifest.json" --index "$i" --quiet 2>>"$OUT/navy.err"; done
"$HEDCUT" join "$OUT/navy/manifest.json" -o "$OUT/navy.mp4" 2>>"$OUT/navy.err"; rc=$?
check "coloured ink: joined with its fade (rc $rc)" bash -c "[ $rc = 0 ] && [ '$(fact "$OUT/navy.mp4" video_frames)' = 48 ]"

# The folder planned again with other conversion options: its parts were made with the
# old ones, so they are not whole for the new plan: join names them and writes nothing,
# and run-segment makes them again (not "already whole") and says why.
# (A copy of the plan's folder, parts and all, so that the plan itself stays as it was.)
cp -r "$OUT/plan" "$OUT/replan"
RM=$OUT/replan/manifest.json
"$HEDCUT" plan "$OUT/in.mp4" --segments 3 -o "$OUT/replan" -- --seed 4 >"$OUT/replan.out" 2>"$OUT/replan.err"; rc=$?
check "plan again into the same folder with other options (rc $rc)" test $rc = 0
"$HEDCUT" join "$RM" -o "$OUT/stale.mp4" 2>"$OUT/stale.err"; rc=$?
check "replanned: join refuses the parts made with the old options (rc $rc)" bash -c "[ $rc = 1 ] && grep -q 'segment 0: was made with other conversion options' '$OUT/stale.err' && [ ! -e '$OUT/stale.mp4' ]"
"$HEDCUT" run-segment "$RM" --index 0 2>"$OUT/stale0.err"; rc=$?
check "replanned: run-segment makes the part again and says why (rc $rc)" bash -c "[ $rc = 0 ] && grep -q 'other conversion options.*; made again' '$OUT/stale0.err' && ! grep -q 'already whole' '$OUT/stale0.err'"
check "replanned: the part is the new options' (it differs from the old one's frames)" bash -c "! '$HEDCUT' diff '$OUT/first.mkv' '$OUT/replan/parts/part-00000.mp4' --max 0 --mean 0 >/dev/null 2>&1"
"$HEDCUT" run-segment "$RM" --index 0 2>"$OUT/stale1.err"; rc=$?
check "replanned: that part run again is whole now (rc $rc)" bash -c "[ $rc = 0 ] && grep -q 'already whole' '$OUT/stale1.err'"

# A bad conversion option is told by plan, not by every task.
"$HEDCUT" plan "$OUT/in.mp4" --segments 2 -o "$OUT/badplan" -- --spacing 999 2>"$OUT/badplan.err"; rc=$?
check "plan with a bad conversion option: exit 2, named (rc $rc)" bash -c "[ $rc = 2 ] && grep -q '^hedcut: error: plan: a conversion option after --: --spacing: Value 999 not in range' '$OUT/badplan.err'"

# An input that changed after the plan is refused.
cp "$OUT/in.mp4" "$OUT/moved.mp4"
"$HEDCUT" plan "$OUT/moved.mp4" --segments 2 -o "$OUT/movedplan" >/dev/null 2>&1
printf 'x' >>"$OUT/moved.mp4"
"$HEDCUT" run-segment "$OUT/movedplan/manifest.json" --index 0 2>"$OUT/moved.err"; rc=$?
check "run-segment of a changed input: exit 1, named (rc $rc)" bash -c "[ $rc = 1 ] && grep -q '^hedcut: error: $OUT/moved.mp4: has changed since the plan' '$OUT/moved.err'"

# A manifest that is not one.
echo '{}' >"$OUT/bad.json"
"$HEDCUT" join "$OUT/bad.json" -o "$OUT/x.mp4" 2>"$OUT/bad.err"; rc=$?
check "join of a non-manifest: exit 1, named (rc $rc)" bash -c "[ $rc = 1 ] && grep -q '^hedcut: error: $OUT/bad.json: not a hedcut manifest' '$OUT/bad.err'"

# Audio the output container cannot hold (PCM into .mp4): join converts it to AAC, as
# the conversion's own writer does (video/audio_convert.h), instead of leaving it out.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/pcm.mkv" --width 192 --height 128 --frames 24 --dx 0.7 --audio --pcm >/dev/null
"$HEDCUT" plan "$OUT/pcm.mkv" --segments 2 -o "$OUT/pcmplan" >/dev/null 2>&1
for i in 0 1; do "$HEDCUT" run-segment "$OUT/pcmplan/manifest.json" --index "$i" --quiet 2>>"$OUT/pcm.err"; done
"$HEDCUT" join "$OUT/pcmplan/manifest.json" -o "$OUT/pcm-joined.mp4" 2>>"$OUT/pcm.err"; rc=$?
"$HEDCUT" "$OUT/pcm.mkv" -o "$OUT/pcm-direct.mp4" --quiet 2>/dev/null
check "PCM audio joined into .mp4: converted to AAC, as the conversion does (rc $rc)" bash -c "[ $rc = 0 ] && [ '$(fact "$OUT/pcm-joined.mp4" audio_codec)' = aac ] && [ '$(fact "$OUT/pcm-joined.mp4" audio_packets)' = '$(fact "$OUT/pcm-direct.mp4" audio_packets)' ] && grep -q 'converting it to AAC' '$OUT/pcm.err'"

# The same plan on one machine through GNU parallel.
if command -v parallel >/dev/null; then
  rm -f "$OUT"/plan/parts/*.mp4
  JOBS=2 "$OUT/plan/parallel.sh" "$OUT/parallel.mp4" >"$OUT/parallel.log" 2>&1; rc=$?
  check "parallel.sh: exit 0, the same frames (rc $rc)" bash -c "[ $rc = 0 ] && '$HEDCUT' diff '$OUT/joined.mp4' '$OUT/parallel.mp4' --max 0 --mean 0 >/dev/null"
else
  echo "note: GNU parallel is not installed; parallel.sh not run"
fi
summary
