#!/usr/bin/env bash
# Bad input and bad options: one line "hedcut: error: <file or option>: <reason>", exit 1
# (2 for usage errors), and no output file left behind. None of these needs a GPU.
set -u
HEDCUT=$1 CLIPS=$2 OUT=$3
rm -rf "$OUT"; mkdir -p "$OUT"
fails=0 passes=0

# expect CODE PATTERN ARGS...: exit code CODE, exactly one stderr line matching PATTERN,
# and no out.png left in $OUT.
expect() {
  local code=$1 pattern=$2; shift 2
  rm -f "$OUT/out.png"
  "$HEDCUT" "$@" >"$OUT/stdout" 2>"$OUT/stderr"
  local rc=$? lines
  lines=$(wc -l <"$OUT/stderr")
  if [ "$rc" -ne "$code" ] || [ "$lines" -ne 1 ] || ! grep -qE "$pattern" "$OUT/stderr" || [ -e "$OUT/out.png" ] ||
     ls -a "$OUT" | grep -q '\.tmp-'; then
    echo "FAIL: hedcut $* -> exit $rc, $lines stderr line(s):"; sed 's/^/    /' "$OUT/stderr"
    fails=$((fails + 1))
  else
    echo "ok:   hedcut $* -> exit $rc: $(cat "$OUT/stderr")"
    passes=$((passes + 1))
  fi
}

: >"$OUT/empty.png"
echo "not an image" >"$OUT/text.jpg"
head -c 3000 "$CLIPS/chelsea.png" >"$OUT/truncated.png"
printf '\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\1\0\0\0\1\0\0\x08\x02\0\0\0' >"$OUT/huge.png"  # 65536 x 65536 header

expect 1 "^hedcut: error: $OUT/missing.png: no such file" "$OUT/missing.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/empty.png: empty file" "$OUT/empty.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/text.jpg: not an image" "$OUT/text.jpg" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/truncated.png: cannot decode" "$OUT/truncated.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/huge.png: 65536x65536 exceeds the limit" "$OUT/huge.png" -o "$OUT/out.png"
expect 1 "^hedcut: error: $CLIPS/chelsea.png: 451x300 exceeds the limit of 1000 pixels" "$CLIPS/chelsea.png" -o "$OUT/out.png" --max-pixels 1000
expect 1 "^hedcut: error: $OUT: is a folder" "$OUT" -o "$OUT/out.png"
expect 1 "^hedcut: error: $OUT/missing.mp4: no such file" "$OUT/missing.mp4" -o "$OUT/out.mp4"
expect 2 "^hedcut: error: $OUT/out.png: a video input needs a video output" "$CLIPS/city.mp4" -o "$OUT/out.png"
expect 2 "^hedcut: error: --crf: Value 60 not in range" "$CLIPS/city.mp4" -o "$OUT/out.mp4" --crf 60
expect 1 "^hedcut: error: $OUT/no/such/dir/out.png: cannot write here" "$CLIPS/chelsea.png" -o "$OUT/no/such/dir/out.png"
expect 1 "^hedcut: error: $OUT/out.tiff: unsupported output type" "$CLIPS/chelsea.png" -o "$OUT/out.tiff"
expect 2 "^hedcut: error: --spacing: Value 1 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spacing 1
expect 2 "^hedcut: error: --spacing: Value 65 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spacing 65
expect 2 "^hedcut: error: --iterations: Value -1 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --iterations -1
expect 2 "^hedcut: error: --iterations: Value 101 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --iterations 101
expect 2 "^hedcut: error: --isophotes: Value 5 not in range" "$CLIPS/chelsea.png" -o "$OUT/out.png" --isophotes 5
expect 2 "^hedcut: error: --spacing: (Value six|Failed)" "$CLIPS/chelsea.png" -o "$OUT/out.png" --spacing six
expect 2 "^hedcut: error: --window: Check .* FAILED|^hedcut: error: --window" "$CLIPS/chelsea.png" -o "$OUT/out.png" --window round
expect 2 "^hedcut: error: .*--frobnicate" "$CLIPS/chelsea.png" -o "$OUT/out.png" --frobnicate
expect 2 "^hedcut: error: --output: missing" "$CLIPS/chelsea.png"
expect 2 "^hedcut: error: input: missing" -o "$OUT/out.png"

# No GPU context (glvnd pointed at no vendor): one line naming each EGL platform tried.
export __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json
expect 1 "^hedcut: error: GPU: no OpenGL 4.5 context: EGL device: .*; EGL surfaceless: " "$CLIPS/chelsea.png" -o "$OUT/out.png"
unset __EGL_VENDOR_LIBRARY_FILENAMES

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
