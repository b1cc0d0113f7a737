#!/usr/bin/env bash
# The run ends, whatever happens to it: write errors mid-video, a missing folder, a FIFO,
# frame sizes that change, signals (a second one stops at once; SIGHUP like SIGTERM), a
# killed run's temporary file, containers whose header fails, frames too small for the
# flow or too large for the GPU, a truncated JPEG. Each case ends within seconds (every
# run is under `timeout`, which a hang would hit) with one clear line, and leaves no
# temporary file and no half-written output behind. Exit 77 without a GPU.
set -u
HEDCUT=$1 MAKECLIP=$2 PROBE=$3 CLIPS=$4 OUT=$5
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"
notmp() { ! ls -a "$1" | grep -qE '\.tmp-|\.lock$'; }  # no temporary, no output lock
T=30  # seconds any single case may take; a hang hits it (then SIGKILL 5 s on) and exits 124

"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/long.mkv" --width 160 --height 120 --frames 400 --dx 0.5
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/pan.mp4" --width 160 --height 120 --frames 24 --dx 2 --dy 1 --audio
# At 5 fps: the Matroska muxer holds a cluster (5 s of video) before its first write, so
# the write error comes after 25 frames rather than 125, well inside the timeout even
# under the sanitizers on a loaded machine.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/slow.mkv" --width 160 --height 120 --frames 100 --dx 0.5 --fps 5

# A write error mid-video (a file-size limit: EFBIG) ends the run: every thread joins,
# the temporary file goes, one line names the output. (This hung before: the encoder
# stopped, the decoder waited on a full queue forever.)
timeout -k 5 $T bash -c "ulimit -f 40; exec '$HEDCUT' '$OUT/slow.mkv' -o '$OUT/big.mkv' --quiet" 2>"$OUT/efbig.err"; rc=$?
check "write error mid-video: exit 1, not a hang (rc $rc)" test $rc = 1
check "write error: one line naming the output" bash -c "[ \$(wc -l <'$OUT/efbig.err') = 1 ] && grep -q '^hedcut: error: $OUT/big.mkv: .*File too large' '$OUT/efbig.err'"
check "write error: no output, no temporary" bash -c "[ ! -e '$OUT/big.mkv' ] && ! ls -a '$OUT' | grep -q 'big.tmp-'"

# An image sequence into a folder that does not exist: the folder is made (as a batch's
# is); one under a file cannot be, said before any work.
timeout -k 5 $T "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/nowhere/%04d.png" --frames 2 2>"$OUT/nofolder.err"; rc=$?
check "sequence into a missing folder: made, the frames in it (rc $rc)" bash -c "[ $rc = 0 ] && [ -s '$OUT/nowhere/0002.png' ]"
: >"$OUT/plainfile"
timeout -k 5 $T "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/plainfile/x/%04d.png" 2>"$OUT/nofolder.err"; rc=$?
check "sequence under a file: exit 1 (rc $rc), one line naming the folder" \
  bash -c "[ $rc = 1 ] && [ \$(wc -l <'$OUT/nofolder.err') = 1 ] && grep -q '^hedcut: error: $OUT/plainfile/x: cannot make the folder' '$OUT/nofolder.err'"

# A container whose header cannot be written (WebM takes no H.264): no temporary left.
timeout -k 5 $T "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/out.webm" 2>"$OUT/webm.err"; rc=$?
check "unwritable container: exit 1, one line naming it (rc $rc)" bash -c "[ $rc = 1 ] && [ \$(wc -l <'$OUT/webm.err') = 1 ] && grep -q '^hedcut: error: $OUT/out.webm: the webm container cannot hold H.264' '$OUT/webm.err'"
timeout -k 5 $T "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/out.wav" 2>"$OUT/wav.err"; rc=$?
check "audio-only container (.wav): exit 1, named (rc $rc)" bash -c "[ $rc = 1 ] && grep -q '^hedcut: error: $OUT/out.wav: the wav container cannot hold H.264' '$OUT/wav.err'"
check "unwritable container: no temporary left" notmp "$OUT"

# A FIFO is read once (it used to be opened two or three times, and hung).
mkfifo "$OUT/fifo.mkv"
cat "$OUT/pan.mp4" >"$OUT/fifo.mkv" &
timeout -k 5 $T "$HEDCUT" "$OUT/fifo.mkv" -o "$OUT/fifo-out.mkv" --quiet 2>"$OUT/fifo.err"; rc=$?
kill %1 2>/dev/null; wait 2>/dev/null
check "FIFO input: exit 0 (rc $rc)" test $rc = 0
check "FIFO input: all frames" test "$(fact "$OUT/fifo-out.mkv" video_frames)" = 24

# Non-square pixels (an anamorphic clip, 160 x 120 stored at 2:1): drawn at the display
# size, 320 x 120, and said; a plan's parts are that size too, as they are upright for a
# rotated clip (the plan took the stored size, and join then refused every part).
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/sar.mp4" --width 160 --height 120 --frames 6 --dx 0.5 --sar 2:1 >/dev/null
timeout -k 5 $T "$HEDCUT" "$OUT/sar.mp4" -o "$OUT/sar-out.mkv" 2>"$OUT/sar.err"; rc=$?
size=$(fact "$OUT/sar-out.mkv" size)
check "non-square pixels: drawn at the display size, $size (rc $rc)" test "$rc $size" = "0 320x120"
check "non-square pixels: said" grep -q "its pixels are 2:1, not square: drawn at the display size, 320 x 120" "$OUT/sar.err"
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/turned.mp4" --width 160 --height 96 --frames 6 --dx 0.5 --rotate 90 >/dev/null
for clip in sar turned; do
  timeout -k 5 $T "$HEDCUT" plan "$OUT/$clip.mp4" --segments 2 -o "$OUT/$clip-plan" >/dev/null 2>&1
  for i in 0 1; do timeout -k 5 $T "$HEDCUT" run-segment "$OUT/$clip-plan/manifest.json" --index $i --quiet 2>>"$OUT/$clip-plan.err"; done
  timeout -k 5 $T "$HEDCUT" join "$OUT/$clip-plan/manifest.json" -o "$OUT/$clip-joined.mp4" 2>>"$OUT/$clip-plan.err"; rc=$?
  want=$([ $clip = sar ] && echo 320x120 || echo 96x160)
  size=$(fact "$OUT/$clip-joined.mp4" size)
  check "$clip clip planned, run and joined at $want: $size (rc $rc)" test "$rc $size" = "0 $want"
done

# Two transport streams spliced together (cat), each from its own clock: the timestamps
# go back at the splice. The frames after it follow the last one at the frame rate, the
# audio's packets after it follow the last one, and it is said in those words (the
# second part's frames were squeezed a tick apart, and its audio dropped a packet at a
# time with libav's own words).
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/splice-a.ts" --width 160 --height 96 --frames 12 --dx 0.7 --audio >/dev/null
"$MAKECLIP" "$CLIPS/coffee.png" "$OUT/splice-b.ts" --width 160 --height 96 --frames 12 --dx 0.7 --audio >/dev/null
cat "$OUT/splice-a.ts" "$OUT/splice-b.ts" >"$OUT/spliced.ts"
timeout -k 5 $T "$HEDCUT" "$OUT/spliced.ts" -o "$OUT/spliced.mkv" 2>"$OUT/spliced.err"; rc=$?
pts=$(fact "$OUT/spliced.mkv" pts)
check "spliced stream: every frame, one frame apart across the splice (rc $rc)" \
  test "$rc $pts" = "0 $(seq -s ' ' 0 40 920)"
check "spliced stream: its audio kept past the splice" test "$(fact "$OUT/spliced.mkv" audio_packets)" -ge 40
check "spliced stream: said so, in those words, and no packet refused" bash -c "grep -q 'the timestamps go back at frame 13 (streams spliced together?)' '$OUT/spliced.err' && grep -q \"the audio's timestamps go back\" '$OUT/spliced.err' && ! grep -q 'could not be written' '$OUT/spliced.err'"

# The frame size changes midway (an image sequence of two sizes): scaled to the first,
# said once, warm and --cold alike.
mkdir -p "$OUT/mixed"
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/mixed/a%04d.png" --width 160 --height 120 --frames 4 --dx 1
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/mixed/b%04d.png" --width 120 --height 96 --frames 4 --dx 1
for i in 1 2 3 4; do mv "$OUT/mixed/a000$i.png" "$OUT/mixed/000$i.png"; mv "$OUT/mixed/b000$i.png" "$OUT/mixed/000$((i + 4)).png"; done
for mode in warm cold; do
  extra=(); [ $mode = cold ] && extra=(--cold)
  timeout -k 5 $T "$HEDCUT" "$OUT/mixed/%04d.png" -o "$OUT/mixed-$mode.mkv" --quiet "${extra[@]}" 2>"$OUT/mixed-$mode.err"; rc=$?
  check "size change ($mode): exit 0 (rc $rc)" test $rc = 0
  check "size change ($mode): every frame, at the first size" test "$(fact "$OUT/mixed-$mode.mkv" video_frames) $(fact "$OUT/mixed-$mode.mkv" size)" = "8 160x120"
  check "size change ($mode): said once" test "$(grep -c 'the frame size changes at frame 5; scaled to the first, 160x120' "$OUT/mixed-$mode.err")" = 1
done

# Frames too small for the optical flow run cold, with a note.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/tiny.mkv" --width 10 --height 10 --frames 6 --dx 1
timeout -k 5 $T "$HEDCUT" "$OUT/tiny.mkv" -o "$OUT/tiny-out.mkv" --quiet 2>"$OUT/tiny.err"; rc=$?
check "10x10 video: exit 0 (rc $rc)" test $rc = 0
check "10x10 video: runs cold, said once" test "$(grep -c 'too small for the optical flow.*cold' "$OUT/tiny.err")" = 1
check "10x10 video: every frame" test "$(fact "$OUT/tiny-out.mkv" video_frames)" = 6

# Frames wider than the GPU's largest texture: named with the limit, before any work.
max=$(sed -n 's/^max texture: \([0-9]*\) px$/\1/p' <<<"$info")
if [ -n "$max" ] && [ "$max" -lt 30000 ]; then
  w=$((max + 16))
  mkdir -p "$OUT/wide"
  "$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/wide/%04d.png" --width $w --height 8 --frames 2 --dx 1
  timeout -k 5 $T "$HEDCUT" "$OUT/wide/%04d.png" -o "$OUT/wide.mkv" 2>"$OUT/wide.err"; rc=$?
  check "video past the texture size: exit 1, named (rc $rc)" grep -q "^hedcut: error: $OUT/wide/%04d.png: ${w}x8 is larger than this GPU's largest texture ($max px a side)" "$OUT/wide.err"
  timeout -k 5 $T "$HEDCUT" "$OUT/wide/0001.png" -o "$OUT/wide.png" 2>"$OUT/wide-still.err"; rc=$?
  # A still that wide is drawn in tiles (pipeline/tiled.h); as shapes it cannot be.
  check "still past the texture size: drawn in tiles (rc $rc)" bash -c "[ $rc = 0 ] && [ \"\$(od -An -tu1 -j16 -N4 '$OUT/wide.png' | awk '{print \$1*16777216+\$2*65536+\$3*256+\$4}')\" = $w ]"
  timeout -k 5 $T "$HEDCUT" "$OUT/wide/0001.png" -o "$OUT/wide.svg" 2>"$OUT/wide-svg.err"; rc=$?
  check "still past the texture size as SVG: exit 1, named (rc $rc)" bash -c "[ $rc = 1 ] && grep -q '^hedcut: error: $OUT/wide/0001.png: is over the GPU.s texture limit or its memory budget, so it is drawn in tiles, and SVG' '$OUT/wide-svg.err'"
  timeout -k 5 $T "$HEDCUT" "$OUT/wide/0001.png" -o "$OUT/wide-tile.png" --gpu-tile $max 2>"$OUT/wide-tile.err"; rc=$?
  check "--gpu-tile past the texture size: exit 2, named (rc $rc)" bash -c "[ $rc = 2 ] && grep -q '^hedcut: error: --gpu-tile: $max-px tiles with their margins are $w px a side, over this GPU' '$OUT/wide-tile.err'"
  timeout -k 5 $T "$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/wide-out.png" --width $w --max-pixels 4000000000 2>"$OUT/wide-out.err"; rc=$?
  check "an output size past the texture size: exit 1, named (rc $rc)" bash -c "[ $rc = 1 ] && grep -q '^hedcut: error: --width: the output size: ${w}x[0-9]* is larger than this GPU' '$OUT/wide-out.err' && [ ! -e '$OUT/wide-out.png' ]"
fi

# A truncated JPEG decodes, with a warning.
"$HEDCUT" "$CLIPS/chelsea.png" -o "$OUT/whole.jpg" --loglevel error
head -c $(($(stat -c %s "$OUT/whole.jpg") * 2 / 3)) "$OUT/whole.jpg" >"$OUT/cut.jpg"
timeout -k 5 $T "$HEDCUT" "$OUT/cut.jpg" -o "$OUT/cut-out.png" 2>"$OUT/cut.err"; rc=$?
check "truncated JPEG: exit 0, with a warning (rc $rc)" bash -c "[ $rc = 0 ] && grep -q '^hedcut: warning: $OUT/cut.jpg: the JPEG ends early' '$OUT/cut.err'"

# A killed run's temporary (its process gone) is cleared by the next run of that output;
# a live process's is left alone.
dead=$(sh -c 'echo $$')
touch "$OUT/.pan-out.tmp-$dead.mkv" "$OUT/.pan-out.tmp-$$.mkv"
timeout -k 5 $T "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/pan-out.mkv" --quiet; rc=$?
check "stale temporary of a gone process removed (rc $rc)" test ! -e "$OUT/.pan-out.tmp-$dead.mkv"
check "a live process's temporary kept" test -e "$OUT/.pan-out.tmp-$$.mkv"
rm -f "$OUT/.pan-out.tmp-$$.mkv"

# A real SIGKILL leaves its temporary (nothing can catch it); the next run clears it.
"$HEDCUT" "$OUT/long.mkv" -o "$OUT/killed.mkv" --quiet 2>/dev/null &
pid=$!
for _ in $(seq 1 100); do sleep 0.1; ls -a "$OUT" | grep -q "killed.tmp-$pid" && break; done
kill -KILL $pid; wait $pid 2>/dev/null
check "SIGKILL: its temporary is left" test -e "$OUT/.killed.tmp-$pid.mkv"
timeout -k 5 $T "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/killed.mkv" --quiet; rc=$?
check "SIGKILL: the next run of that output clears it (rc $rc)" test ! -e "$OUT/.killed.tmp-$pid.mkv"

# Signals. Interrupted early, an existing output is either untouched (no frame yet) or a
# playable file of the frames done, never a file without a stream.
cp "$OUT/pan-out.mkv" "$OUT/keep.mkv"; before=$(md5sum <"$OUT/keep.mkv")
"$HEDCUT" "$OUT/long.mkv" -o "$OUT/keep.mkv" -y --quiet 2>"$OUT/early.err" &
pid=$!; catching $pid; sleep 0.3; kill -INT $pid; wait $pid; rc=$?
if [ "$(md5sum <"$OUT/keep.mkv")" = "$before" ]; then
  check "SIGINT at 0.3 s: exit 130, output kept as it was (rc $rc)" bash -c "[ $rc = 130 ] && grep -q 'left as it was' '$OUT/early.err'"
else
  n=$(fact "$OUT/keep.mkv" video_frames)
  check "SIGINT at 0.3 s: exit 130, a playable output of $n frames (rc $rc)" test $rc = 130 -a "${n:-0}" -gt 0
fi
check "SIGINT at 0.3 s: no temporary left" notmp "$OUT"
# SIGHUP is SIGTERM: the frame in hand is finished, the file plays.
# (Signalled after frame 3 is written, as --progress frames tells, not after a sleep that
# a fast GPU would win.)
"$HEDCUT" "$OUT/long.mkv" -o "$OUT/hup.mkv" --progress frames 2>"$OUT/hup.err" &
pid=$!
for _ in $(seq 1 600); do grep -q '^frame 3/' "$OUT/hup.err" && break; sleep 0.1; done
kill -HUP $pid; wait $pid; rc=$?
n=$(fact "$OUT/hup.mkv" video_frames)
check "SIGHUP: exit 130, a playable file of $n frames (rc $rc)" test $rc = 130 -a "${n:-0}" -gt 0
# A pipe whose writer stalls (no data, its end held open): SIGTERM stops the run at once
# with the frames done, instead of waiting for data that does not come; and a stall
# before the first frame leaves the output as it was. (The old reader's read(2) went
# on waiting: a signal interrupts it only on the thread that takes the signal.)
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/stall-src.mkv" --width 192 --height 128 --frames 300 --dx 0.7 >/dev/null
size=$(stat -c %s "$OUT/stall-src.mkv")
mkfifo "$OUT/stall.fifo"
( exec 3>"$OUT/stall.fifo"; head -c $((size * 2 / 3)) "$OUT/stall-src.mkv" >&3; exec sleep 120 ) &
writer=$!
"$HEDCUT" "$OUT/stall.fifo" -o "$OUT/stall.mkv" --progress frames 2>"$OUT/stall.err" &
pid=$!
# Stalled: progress lines came, then none for a second.
last="" same=0
for _ in $(seq 1 600); do
  now=$(grep '^frame ' "$OUT/stall.err" | tail -1)
  if [ -n "$now" ] && [ "$now" = "$last" ]; then same=$((same + 1)); else same=0; fi
  last=$now
  [ $same -ge 10 ] && break
  sleep 0.1
done
kill -TERM $pid
gone=no
for _ in $(seq 1 50); do kill -0 $pid 2>/dev/null || { gone=yes; break; }; sleep 0.1; done
[ $gone = no ] && kill -KILL $pid
wait $pid; rc=$?
n=$(fact "$OUT/stall.mkv" video_frames)
check "stalled pipe: SIGTERM ends the run within 5 s (exit 130), a playable file of $n frames (rc $rc)" \
  bash -c "[ $gone = yes ] && [ $rc = 130 ] && [ '${n:-0}' -gt 0 ] && grep -q 'interrupted: wrote' '$OUT/stall.err'"
check "stalled pipe: not called truncated" bash -c "! grep -q 'ends early' '$OUT/stall.err'"
kill $writer 2>/dev/null; wait $writer 2>/dev/null
mkfifo "$OUT/stall0.fifo"
( exec 3>"$OUT/stall0.fifo"; exec sleep 120 ) &
writer=$!
cp "$OUT/pan-out.mkv" "$OUT/stall0.mkv"; before=$(md5sum <"$OUT/stall0.mkv")
"$HEDCUT" "$OUT/stall0.fifo" -o "$OUT/stall0.mkv" -y 2>"$OUT/stall0.err" &
pid=$!
# Waiting: it has the FIFO open and catches signals.
for _ in $(seq 1 100); do ls -l "/proc/$pid/fd" 2>/dev/null | grep -q stall0.fifo && break; sleep 0.1; done
catching $pid
kill -TERM $pid
gone=no
for _ in $(seq 1 50); do kill -0 $pid 2>/dev/null || { gone=yes; break; }; sleep 0.1; done
[ $gone = no ] && kill -KILL $pid
wait $pid; rc=$?
check "pipe stalled before its first data: SIGTERM ends it within 5 s (exit 130), the output as it was (rc $rc)" \
  bash -c "[ $gone = yes ] && [ $rc = 130 ] && grep -q 'interrupted before the first frame' '$OUT/stall0.err' && [ \"\$(md5sum <'$OUT/stall0.mkv')\" = '$before' ]"
kill $writer 2>/dev/null; wait $writer 2>/dev/null

# A second signal stops at once and removes the temporary. (Larger frames, so that the
# first signal's orderly stop is still finishing its frame when the second comes.)
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/big.mkv" --width 448 --height 296 --frames 60 --dx 0.5
"$HEDCUT" "$OUT/big.mkv" -o "$OUT/twice.mkv" --progress frames 2>"$OUT/twice.err" &
pid=$!
for _ in $(seq 1 600); do grep -q '^frame 2/' "$OUT/twice.err" && break; sleep 0.1; done
# (Two signals sent back to back can merge into one pending signal: 0.2 s apart.)
kill -TERM $pid; sleep 0.2; start=$(date +%s.%N); kill -TERM $pid; wait $pid; rc=$?
took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
# (5 s: under the sanitizers on a loaded machine the exit itself took 2.9 s; what tells the
# second signal's stop from the first's orderly one is the next check, no output at all.)
check "second signal: exit 130 within 5 s (rc $rc, ${took} s)" awk -v r=$rc -v t="$took" 'BEGIN { exit !(r == 130 && t < 5) }'
check "second signal: no output, no temporary, no lock" \
  bash -c "[ ! -e '$OUT/twice.mkv' ] && ! ls -a '$OUT' | grep -qE 'twice.tmp-|twice.mkv.lock'"

# A signal stops a batch whatever happened to the inputs before: after a clip that failed
# (it left the run marked graceful, and the stills after it swallowed SIGINT), SIGINT
# during the stills stops the batch at once, exit 130.
mkdir -p "$OUT/batch-int"
echo "not a clip" >"$OUT/batch-int/0-garbage.mp4"
for i in $(seq 1 30); do cp "$CLIPS/chelsea.png" "$OUT/batch-int/s$(printf %02d "$i").png"; done
"$HEDCUT" "$OUT/batch-int" -o "$OUT/batch-int-out/" -y 2>"$OUT/batch-int.err" &
pid=$!
for _ in $(seq 1 600); do grep -q 's02.png ->' "$OUT/batch-int.err" && break; sleep 0.1; done
kill -INT $pid; wait $pid; rc=$?
n=$(ls "$OUT/batch-int-out" 2>/dev/null | grep -c 'png$')
check "SIGINT after a failed clip stops the batch (rc $rc, $n of 30 stills written)" test $rc = 130 -a "$n" -lt 30
# Two runs writing one output at once: the second is told and stops (both used to exit 0,
# and one result vanished under the other's rename); the first finishes its file.
"$HEDCUT" "$OUT/long.mkv" -o "$OUT/shared.mp4" -y --progress frames 2>"$OUT/shared1.err" &
pid=$!
for _ in $(seq 1 600); do grep -q '^frame 3/' "$OUT/shared1.err" && break; sleep 0.1; done
"$HEDCUT" "$OUT/long.mkv" -o "$OUT/shared.mp4" -y 2>"$OUT/shared2.err"; rc2=$?
kill -INT $pid; wait $pid; rc1=$?
check "a second writer of one output is refused (rc $rc2)" bash -c "[ $rc2 = 1 ] && grep -q 'another hedcut run is writing it (pid $pid)' '$OUT/shared2.err'"
n=$(fact "$OUT/shared.mp4" video_frames)
check "the first writer's file is whole (rc $rc1, $n frames), its lock gone" bash -c "[ $rc1 = 130 ] && [ '${n:-0}' -gt 0 ] && ! ls -a '$OUT' | grep -q 'shared.*lock'"
summary
