# The coherence suite's clips (docs/coherence.md, "The clips"), sourced by bench/coherence.sh
# and bench/yardstick.sh: real footage from Debian packages (apt-get download, unpacked
# into $C/pkg, once), cut and scaled by hedcut-make-clip into $C/clips. Needs C, ROOT, MK.
fetch() {  # package file-inside
  local pkg=$1 file=$2
  if [ ! -f "$C/pkg/x/$file" ]; then
    (cd "$C/pkg" && ls ${pkg}_*.deb >/dev/null 2>&1 || apt-get download "$pkg" >/dev/null)
    dpkg -x "$(ls "$C/pkg/${pkg}"_*.deb | head -1)" "$C/pkg/x"
  fi
  echo "$C/pkg/x/$file"
}
mkdir -p "$C/pkg" "$C/clips" "$C/out"
COCKATOO=$(fetch python3-imageio usr/lib/python3/dist-packages/imageio/resources/images/cockatoo.mp4)
OFFICE=$(fetch python3-imageio usr/lib/python3/dist-packages/imageio/resources/images/realshort.mp4)
VTEST=$(fetch opencv-doc usr/share/doc/opencv-doc/examples/data/vtest.avi)
DOG=$(fetch forensics-samples-files usr/share/forensics-samples/original-files/movie1/VID_20191220_170832.mp4)

# name | source | make-clip arguments | what it covers
CLIPS=(
  "face|$COCKATOO|--width 640 --height 360 --frames 48 --fps 20|a close-up head turning and nodding (a cockatoo), handheld"
  "pan|$OFFICE|--width 320 --height 240 --frames 36 --fps 30|a handheld camera pan over an office desk"
  "street|$VTEST|--width 768 --height 576 --frames 48 --fps 10|a static camera, pedestrians walking (small movers)"
  "night|$ROOT/clips/city.mp4|--width 320 --height 180 --frames 75 --fps 25|a night time-lapse with camera motion: low light, flickering lights"
  "fade|$DOG|--width 640 --height 360 --frames 40 --fps 30 --fade 0.8|a dog's face, phone video, fading to 20 % brightness"
  "turn|$ROOT/clips/chelsea.png|--width 320 --height 240 --frames 60 --fps 25 --spin 1.5 --dx 0 --scale 1.2 --x0 40 --y0 20|a still turning 1.5° a frame about the centre (rendered): sustained rotation"
)

# Makes clip NAME of CLIPS in $C/clips/NAME.mkv (and, for the rendered one, its exact
# motion in NAME.motion.json) unless it is there; sets `clip` and `motion` (the metrics
# arguments for a known motion).
make_suite_clip() {  # entry
  local name src args what video
  IFS='|' read -r name src args what <<<"$1"
  clip="$C/clips/$name.mkv"
  # A clip is cut from its source; a still (the rendered turn) is moved by make-clip itself.
  video=--video motion=()
  if [[ "$src" == *.png ]]; then
    video= motion=(--motion "$C/clips/$name.motion.json")
    [ -f "$C/clips/$name.motion.json" ] || rm -f "$clip"
  fi
  # shellcheck disable=SC2086
  [ -f "$clip" ] || "$MK" "$src" "$clip" $video --crf 18 $args "${motion[@]}" >/dev/null
}
