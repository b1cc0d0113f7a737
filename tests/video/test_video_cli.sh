#!/usr/bin/env bash
# Video through the command line. Clips with known content are made at test time by
# hedcut-make-clip (a window panned over a bundled still, with a 440 Hz AAC track), kept
# small (160 x 120) so the suite stays quick on llvmpipe.
# Goldens of the bundled clip are updated with HEDCUT_UPDATE_GOLDEN=1.
set -u
HEDCUT=$1 MAKECLIP=$2 PROBE=$3 CLIPS=$4 GOLDEN=$5 OUT=$6
# shellcheck source=common.sh
source "$(dirname "$0")/common.sh"

"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/pan.mp4" --width 160 --height 120 --frames 24 --dx 2 --dy 1 --audio
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/vfr.mkv" --width 160 --height 120 --frames 18 --dx 1 --vfr --audio
mkdir -p "$OUT/oddseq"
"$MAKECLIP" "$CLIPS/coffee.png" "$OUT/oddseq/%04d.png" --width 161 --height 121 --frames 6 --dx 1
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/long.mkv" --width 160 --height 120 --frames 400 --dx 0.5
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/audio-only.m4a" --audio-only --frames 10

# Round trip: frame count, timestamps and audio survive (MP4, and Matroska with a
# variable frame rate).
check "mp4 round trip" "$HEDCUT" "$OUT/pan.mp4" -o "$OUT/pan-out.mp4" --quiet
check "mp4: frame count kept" test "$(fact "$OUT/pan-out.mp4" video_frames)" = "$(fact "$OUT/pan.mp4" video_frames)"
check "mp4: timestamps kept" test "$(fact "$OUT/pan-out.mp4" pts)" = "$(fact "$OUT/pan.mp4" pts)"
check "mp4: audio copied (same packets, same codec)" test "$(fact "$OUT/pan-out.mp4" audio_packets) $(fact "$OUT/pan-out.mp4" audio_codec)" = "$(fact "$OUT/pan.mp4" audio_packets) aac"
check "mkv vfr round trip" "$HEDCUT" "$OUT/vfr.mkv" -o "$OUT/vfr-out.mkv" --quiet
check "mkv vfr: timestamps kept" test "$(fact "$OUT/vfr-out.mkv" pts)" = "$(fact "$OUT/vfr.mkv" pts)"
check "mkv vfr: audio copied" test "$(fact "$OUT/vfr-out.mkv" audio_packets)" = "$(fact "$OUT/vfr.mkv" audio_packets)"
# Audio the container cannot hold (PCM into MP4) is converted to AAC; MKV copies it.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/pcm.mkv" --width 160 --height 120 --frames 12 --dx 1 --audio --pcm
"$HEDCUT" "$OUT/pcm.mkv" -o "$OUT/pcm-out.mp4" --quiet 2>"$OUT/pcm.err"
check "pcm into mp4: converted to AAC" test "$(fact "$OUT/pcm-out.mp4" audio_codec)" = aac
check "pcm into mp4: said so" grep -q "converting it to AAC" "$OUT/pcm.err"
check "pcm into mp4: whole audio (>= 20 AAC packets for 0.48 s)" test "$(fact "$OUT/pcm-out.mp4" audio_packets)" -ge 20
"$HEDCUT" "$OUT/pcm.mkv" -o "$OUT/pcm-out.mkv" --quiet
check "pcm into mkv: copied" test "$(fact "$OUT/pcm-out.mkv" audio_codec) $(fact "$OUT/pcm-out.mkv" audio_packets)" = "pcm_s16le $(fact "$OUT/pcm.mkv" audio_packets)"
check "no temporary files left" bash -c "! ls -a '$OUT' | grep -q 'tmp-'"

# Odd sizes are padded by one pixel, said once.
"$HEDCUT" "$OUT/oddseq/%04d.png" -o "$OUT/odd-out.mkv" --quiet 2>"$OUT/odd.err"
check "odd size padded to even" test "$(fact "$OUT/odd-out.mkv" size)" = "162x122"
check "padding said once" test "$(grep -c 'padded to 162x122' "$OUT/odd.err")" = 1

# Segments: --frames and --start.
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/first5.mkv" --frames 5 --quiet
check "--frames 5" test "$(fact "$OUT/first5.mkv" video_frames)" = 5
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/from.mkv" --start 0.4 --warmup 2 --quiet
check "--start 0.4 drops the first 10 frames" test "$(fact "$OUT/from.mkv" video_frames)" = 14
check "--start output begins at 0" test "$(fact "$OUT/from.mkv" pts | awk '{print $1}')" = 0

# The warm start's flow on the GPU, and auto's choice by the renderer (the CPU's flow on a
# software renderer such as llvmpipe, the GPU's on a real GPU).
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/gpuflow.mkv" --frames 4 --warm-flow gpu 2> "$OUT/gpuflow.err"
check "--warm-flow gpu: runs, 4 frames" test "$(fact "$OUT/gpuflow.mkv" video_frames)" = 4
check "--warm-flow gpu: said, no cut" grep -q "0 scene cut(s), flow gpu" "$OUT/gpuflow.err"
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/autoflow.mkv" --frames 2 -y 2> "$OUT/autoflow.err"
if "$HEDCUT" --gpu-info | grep -Eq "^renderer: .*(llvmpipe|softpipe|swrast|SwiftShader)"; then want=medium; else want=gpu; fi
check "--warm-flow auto: $want on this renderer" grep -q "flow $want\$" "$OUT/autoflow.err"
check "--gpu-info says auto's choice" grep -qx "warm flow (auto): $want" <<<"$("$HEDCUT" --gpu-info)"

# Image sequences out and in.
mkdir -p "$OUT/seq"
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/seq/%04d.png" --frames 4 --quiet
check "image sequence out" test "$(ls "$OUT/seq" | wc -l)" = 4
check "image sequence in" "$HEDCUT" "$OUT/seq/%04d.png" -o "$OUT/seq.mkv" --quiet
check "image sequence in: frames" test "$(fact "$OUT/seq.mkv" video_frames)" = 4

# Metadata kept: rotation honoured (the frames turned upright, no matrix left for a
# player to apply twice), colour range and space, title, language; one time origin for
# video and audio; audio cut to the video's span.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/rot.mp4" --width 160 --height 120 --frames 12 --dx 1 --rotate 90 --audio
"$HEDCUT" "$OUT/rot.mp4" -o "$OUT/rot-out.mp4" --quiet
check "rotation 90: upright output (120x160), no matrix" test "$(fact "$OUT/rot-out.mp4" size) $(fact "$OUT/rot-out.mp4" rotation)" = "120x160 0"
mkdir -p "$OUT/rotseq"
"$HEDCUT" "$OUT/rot.mp4" -o "$OUT/rotseq/%04d.png" --quiet --frames 1
check "rotation 90: upright PNG frames too" test "$(od -An -tu1 -j16 -N8 "$OUT/rotseq/0001.png" | awk '{print $4 + 256 * $3 "x" $8 + 256 * $7}')" = "120x160"
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/tags.mkv" --width 160 --height 120 --frames 12 --dx 1 --full-range --title "A test clip" --language fra
"$HEDCUT" "$OUT/tags.mkv" -o "$OUT/tags-out.mkv" --quiet
check "full range and BT.709 kept" test "$(fact "$OUT/tags-out.mkv" color)" = "pc bt709"
check "title kept" test "$(fact "$OUT/tags-out.mkv" title)" = "A test clip"
check "creation time kept" test "$(fact "$OUT/tags-out.mkv" creation_time)" = "2026-12-14T12:00:00.000000Z"
check "language kept" test "$(fact "$OUT/tags-out.mkv" language)" = fra
check "an untagged input gets limited range, BT.601 at this size" test "$(fact "$OUT/pan-out.mp4" color)" = "tv smpte170m"
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/delay.mkv" --width 160 --height 120 --frames 24 --dx 1 --audio --video-delay 0.08
"$HEDCUT" "$OUT/delay.mkv" -o "$OUT/delay-out.mkv" --quiet 2>"$OUT/delay.err"
gap() { echo $(($(fact "$1" video_start) - $(fact "$1" audio_start))); }
check "video starting 80 ms after the audio: the offset kept ($(gap "$OUT/delay.mkv") ms -> $(gap "$OUT/delay-out.mkv") ms)" test "$(gap "$OUT/delay-out.mkv")" = "$(gap "$OUT/delay.mkv")"
check "video starting late: no false truncation warning" test ! -s "$OUT/delay.err"
"$HEDCUT" "$OUT/delay.mkv" -o "$OUT/delay12.mkv" --quiet --frames 12
end=$(($(fact "$OUT/delay12.mkv" audio_end) - $(fact "$OUT/delay12.mkv" video_start)))
check "--frames 12 (480 ms): audio cut to the video's span ($end ms, within one AAC packet)" test "$end" -ge 480 -a "$end" -le 504

# Bad and odd input.
sz=$(stat -c %s "$OUT/long.mkv")
head -c $((sz * 6 / 10)) "$OUT/long.mkv" >"$OUT/truncated.mkv"
cp "$OUT/long.mkv" "$OUT/corrupt.mkv"
head -c 4000 /dev/zero | tr '\0' '\377' | dd of="$OUT/corrupt.mkv" bs=1 seek=$((sz / 2)) conv=notrunc 2>/dev/null
"$HEDCUT" "$OUT/truncated.mkv" -o "$OUT/truncated-out.mkv" --quiet 2>"$OUT/trunc.err"; rc=$?
check "truncated: exit 0" test $rc = 0
check "truncated: warning" grep -q "warning: .*truncated.mkv: the file ends early" "$OUT/trunc.err"
n=$(fact "$OUT/truncated-out.mkv" video_frames)
check "truncated: the frames that decoded ($n)" test "$n" -gt 100 -a "$n" -lt 400
"$HEDCUT" "$OUT/corrupt.mkv" -o "$OUT/corrupt-out.mkv" --quiet 2>"$OUT/corrupt.err"; rc=$?
check "corrupt: exit 0" test $rc = 0
check "corrupt: warning with a count" grep -qE "warning: .*corrupt.mkv: [0-9]+ corrupt packet" "$OUT/corrupt.err"
"$HEDCUT" "$OUT/audio-only.m4a" -o "$OUT/x.mp4" 2>"$OUT/novideo.err"; rc=$?
check "no video stream: exit 1, one line" test $rc = 1 -a "$(wc -l <"$OUT/novideo.err")" = 1
check "no video stream: says so" grep -q "^hedcut: error: $OUT/audio-only.m4a: no video stream" "$OUT/novideo.err"
check "no video stream: no output" test ! -e "$OUT/x.mp4"
echo "garbage" >"$OUT/garbage.mp4"
"$HEDCUT" "$OUT/garbage.mp4" -o "$OUT/y.mp4" 2>"$OUT/garbage.err"; rc=$?
check "not a video: exit 1, one line naming the file" test $rc = 1 -a "$(grep -c "^hedcut: error: $OUT/garbage.mp4: " "$OUT/garbage.err")" = 1

# SIGINT finishes the frame in hand, writes the trailer: the output plays. The signal
# goes after frame 5 is written (--progress frames says so on stderr), not after a
# sleep, which a fast GPU would win.
"$HEDCUT" "$OUT/long.mkv" -o "$OUT/interrupted.mp4" --progress frames 2>"$OUT/int.err" &
pid=$!
for _ in $(seq 1 600); do grep -q '^frame 5/' "$OUT/int.err" && break; sleep 0.1; done
check "progress frames: a line per frame" grep -q '^frame 5/400 ' "$OUT/int.err"
kill -INT $pid; wait $pid; rc=$?
check "interrupted: exit 130" test $rc = 130
check "interrupted: says N of M frames" grep -qE "interrupted: wrote [0-9]+ of 400 frames" "$OUT/int.err"
n=$(fact "$OUT/interrupted.mp4" video_frames)
check "interrupted: the file plays and holds the frames done ($n)" test -n "$n" -a "${n:-0}" -gt 0 -a "${n:-0}" -lt 400

# Goldens: first, middle and last frame of the bundled clip. Thresholds as in the still
# golden test (tests/gpu/test_pipeline.cpp): mean <= 1.5 levels raw; max <= 64 levels
# after a sigma 1.5 blur, which a shifted dot stays under and a missing one does not.
mkdir -p "$OUT/city"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/city/%04d.png" --quiet
frames=$(ls "$OUT/city" | wc -l)
for i in 1 $(((frames + 1) / 2)) $frames; do
  f=$(printf '%04d.png' "$i")
  if [ -n "${HEDCUT_UPDATE_GOLDEN:-}" ]; then cp "$OUT/city/$f" "$GOLDEN/city_$f"; fi
  check "golden city frame $i (raw mean)" "$HEDCUT" diff "$GOLDEN/city_$f" "$OUT/city/$f" --max 255 --mean 1.5 --diff-dir "$OUT/golden-diff"
  check "golden city frame $i (blurred max)" "$HEDCUT" diff "$GOLDEN/city_$f" "$OUT/city/$f" --blur 1.5 --max 64 --mean 255 --diff-dir "$OUT/golden-diff"
done
# Ink and paper colours in video: frames of a colour clip are RGB and differ from the
# gray ones; an encoded colour clip keeps its chroma (the frames read back as colour).
mkdir -p "$OUT/colour"
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/colour/%04d.png" --quiet --frames 3 --ink navy --paper cream
check "colour video frames are RGB PNGs" test "$(od -An -tu1 -j25 -N1 "$OUT/colour/0002.png" | tr -d ' ')" = 2
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/colour.mkv" --quiet --frames 3 --ink navy --paper cream --crf 0
mkdir -p "$OUT/colour-back"
"$MAKECLIP" "$OUT/colour.mkv" "$OUT/colour-back/%04d.png" --video --width 160 --height 120 --frames 3 >/dev/null 2>&1
check "an encoded colour clip decodes to colour frames" test "$(od -An -tu1 -j25 -N1 "$OUT/colour-back/0002.png" | tr -d ' ')" = 2
# metrics --motion: a clip rendered from a still with its motion written out, judged by
# that motion (its dots tracked); a file that is not a motion, or one of another clip, is
# refused in one line naming it.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/known.mkv" --width 160 --height 120 --dx 0.37 --dy 0.21 --frames 6 --crf 0 \
  --motion "$OUT/known.json" >/dev/null
"$HEDCUT" "$OUT/known.mkv" -o "$OUT/known-out.mkv" --quiet --crf 0
"$HEDCUT" metrics "$OUT/known.mkv" "$OUT/known-out.mkv" --motion "$OUT/known.json" >"$OUT/known-metrics.json"
check "metrics --motion: dots tracked against the exact motion" \
  test "$(sed -n 's/.*"dots_tracked": \([0-9]*\).*/\1/p' "$OUT/known-metrics.json" | head -1)" -gt 100
echo '{"frames": 3}' >"$OUT/not-motion.json"
"$HEDCUT" metrics "$OUT/known.mkv" "$OUT/known-out.mkv" --motion "$OUT/not-motion.json" >/dev/null 2>"$OUT/motion.err"
check "metrics --motion: not a motion file, exit 1" test $? = 1
check "metrics --motion: one line naming the file" \
  test "$(wc -l <"$OUT/motion.err") $(grep -c "not-motion.json: not a motion file" "$OUT/motion.err")" = "1 1"
"$HEDCUT" metrics "$OUT/pan.mp4" "$OUT/pan-out.mp4" --motion "$OUT/known.json" >/dev/null 2>"$OUT/motion2.err"
check "metrics --motion: another clip's motion, exit 1" test $? = 1
check "metrics --motion: said so" grep -q "does not describe" "$OUT/motion2.err"
# And the diff tool can fail.
check "diff tells different frames apart" bash -c "! '$HEDCUT' diff '$OUT/city/0001.png' '$OUT/city/$(printf '%04d' "$frames").png' >/dev/null"
# A mostly dark clip gets one hint naming --auto-levels, on its first frame (the city's
# hedcut drawn very dark stands for low-key footage); the bundled clip, none.
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/dark.mp4" --frames 3 --gamma 0.3 --quiet
"$HEDCUT" "$OUT/dark.mp4" -o "$OUT/dark-out.mp4" --progress frames 2>"$OUT/dark.err"
check "a mostly dark clip: one hint naming --auto-levels" \
  bash -c "grep -c '^hedcut: hint: .*dark.mp4: [0-9]* % of it is darker .*--auto-levels' '$OUT/dark.err' | grep -qx 1"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/light.mp4" --frames 2 --progress frames 2>"$OUT/light.err"
check "  ... and none for the bundled clip" bash -c "! grep -q 'hint' '$OUT/light.err'"
# A clip's output size: drawn larger from the grid, or area-averaged smaller; --duration
# as ffmpeg's -t; a sequence's folder made.
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/w640.mp4" --width 640 --frames 4 --quiet
check "--width 640 on a clip: 640 x 360 frames, 4 of them" \
  bash -c "[ '$(fact "$OUT/w640.mp4" size)' = 640x360 ] && [ '$(fact "$OUT/w640.mp4" video_frames)' = 4 ]"
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/h90.mp4" --height 90 --frames 2 --quiet
check "--height 90 on a clip: 160 x 90 frames" test "$(fact "$OUT/h90.mp4" size)" = 160x90
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/dur.mp4" --duration 0.5 --quiet
check "--duration 0.5 at 25 fps: the 13 frames before 0.5 s" test "$(fact "$OUT/dur.mp4" video_frames)" = 13
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/made/sub/%04d.png" --frames 2 --quiet
check "-o made/sub/%04d.png makes its folder" test -s "$OUT/made/sub/0002.png"
# A sequence's frames are in the format their names say (the image2 muxer wrote PNG bytes
# under any name): JPEG frames for .jpg, the PNG frames' pictures within JPEG's error;
# a name hedcut writes no pictures under refused before any work, in one line, with no
# folder left.
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/jpgseq/%04d.jpg" --frames 2 --quiet
check "-o %04d.jpg: 2 frames, each a JPEG file" \
  bash -c "[ \$(ls '$OUT/jpgseq' | wc -l) = 2 ] && for f in '$OUT'/jpgseq/*.jpg; do [ \"\$(od -An -tx1 -N3 \"\$f\" | tr -d ' ')\" = ffd8ff ] || exit 1; done"
check "  ... the PNG frames' pictures, within JPEG's error" \
  "$HEDCUT" diff "$OUT/made/sub/%04d.png" "$OUT/jpgseq/%04d.jpg" --blur 1.5 --max 24 --mean 2
"$HEDCUT" "$CLIPS/city.mp4" -o "$OUT/bmpseq/%04d.bmp" --frames 2 2>"$OUT/bmpseq.err"; rc=$?
check "-o %04d.bmp: refused, exit 2, one line naming the extension, no folder left" \
  bash -c "[ $rc = 2 ] && [ \$(wc -l <'$OUT/bmpseq.err') = 1 ] && grep -q 'bmpseq/%04d.bmp: .*not .bmp' '$OUT/bmpseq.err' && [ ! -e '$OUT/bmpseq' ]"
# An animated GIF: the frames a PNG sequence of the same run holds, exactly for grey
# (palette indices are the grey levels), within a level for ink and paper colours (the
# ramp between them); no sound, said once; the mosaic's any-colour tiles refused.
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/gif-ref/%04d.png" --frames 8 --quiet
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/pan.gif" --frames 8 --loglevel warning 2>"$OUT/gif.err"
check "gif: 8 frames of the clip's size" \
  bash -c "[ '$(fact "$OUT/pan.gif" video_frames)' = 8 ] && [ '$(fact "$OUT/pan.gif" size)' = 160x120 ]"
check "gif: the PNG frames exactly" "$HEDCUT" diff "$OUT/gif-ref/%04d.png" "$OUT/pan.gif" --max 0 --mean 0
check "gif: its audio left out, said once" test "$(grep -c 'a GIF holds no sound' "$OUT/gif.err")" = 1
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/gif-sepia/%04d.png" --frames 8 --ink sepia --paper cream --quiet
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/sepia.gif" --frames 8 --ink sepia --paper cream --quiet
check "gif in sepia on cream: the PNG frames within a level" \
  "$HEDCUT" diff "$OUT/gif-sepia/%04d.png" "$OUT/sepia.gif" --max 1 --mean 0.2
check "gif: a clip hedcut reads back" "$HEDCUT" "$OUT/sepia.gif" -o "$OUT/from-gif.mp4" --quiet
# At 60 fps a frame would last under 2/100 s, which browsers play as 1/10 s: those closer
# than 2/100 s to the last one written are left out, said once.
"$MAKECLIP" "$CLIPS/chelsea.png" "$OUT/f60.mp4" --width 160 --height 96 --frames 30 --fps 60 --dx 1
"$HEDCUT" "$OUT/f60.mp4" -o "$OUT/f60.gif" --loglevel warning 2>"$OUT/f60.err"
check "gif from 60 fps: frames 2/100 s apart or more, 20 of the 30, said once" bash -c "
  [ '$(fact "$OUT/f60.gif" video_frames)' = 20 ] && [ \$(grep -c 'less than 2/100 s apart' '$OUT/f60.err') = 1 ] &&
  echo '$(fact "$OUT/f60.gif" pts)' | awk '{ for (i = 2; i <= NF; ++i) if (\$i - \$(i - 1) < 20) exit 1 }'"
"$HEDCUT" "$OUT/pan.mp4" -o "$OUT/mosaic.gif" --frames 2 --style mosaic --quiet 2>"$OUT/mosaic-gif.err"
check "gif: the mosaic refused, naming the output, and no file" \
  bash -c "grep -q '^hedcut: error: .*mosaic.gif: a GIF holds 256 colours' '$OUT/mosaic-gif.err' && [ ! -e '$OUT/mosaic.gif' ]"

summary
