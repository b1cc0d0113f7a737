#!/usr/bin/env bash
# The installed package: `cmake --install` of this build into a temporary prefix, then
# examples/convert configured with find_package(hedcut) against that prefix only, built,
# and run on a still and a clip. The still must match the CLI's output exactly (the
# same pipeline, the same defaults). Exit 77 (SKIP) when the example finds no GPU.
#   test_install.sh BUILD_DIR SOURCE_DIR HEDCUT OUT_DIR
set -u
BUILD=$1 SRC=$2 HEDCUT=$3 OUT=$4
rm -rf "$OUT"; mkdir -p "$OUT"
. "$(dirname "$0")/../checks.sh"

cmake --install "$BUILD" --prefix "$OUT/prefix" >"$OUT/install.log" 2>&1
check "cmake --install into a temporary prefix" test $? = 0
check "the public headers are installed" test -f "$OUT/prefix/include/hedcut/stylizer.h" -a -f "$OUT/prefix/include/hedcut/video.h"
check "no internal header is installed" bash -c "! ls '$OUT/prefix/include/hedcut' | grep -qv -e '^stylizer.h$' -e '^video.h$' -e '^params.h$' -e '^errors.h$'"
check "the CMake package and the pkg-config file are installed" test -f "$OUT/prefix/lib/cmake/hedcut/hedcutConfig.cmake" -a -f "$OUT/prefix/lib/pkgconfig/hedcut.pc"
check "pkg-config finds it" env PKG_CONFIG_PATH="$OUT/prefix/lib/pkgconfig" pkg-config --exists hedcut
# The GL loader, EGL and JSON are the library's own: callers link them (static
# libraries) but do not compile against them.
TARGETS="$OUT/prefix/lib/cmake/hedcut/hedcutTargets.cmake"
check "callers get the GL loader, EGL and JSON as link-only dependencies" \
  bash -c "grep -q 'LINK_ONLY:PkgConfig::EPOXY' '$TARGETS' && ! grep -E '(\"|;)(PkgConfig::EPOXY|PkgConfig::EGL|nlohmann_json::nlohmann_json)' '$TARGETS'"

# The build's own compiler and link flags (the sanitizer build's libraries need theirs).
cache() { sed -n "s/^$1:[A-Z]*=//p" "$BUILD/CMakeCache.txt"; }
CXXFLAGS_BUILD=$(cache CMAKE_CXX_FLAGS) LDFLAGS_BUILD=$(cache CMAKE_EXE_LINKER_FLAGS)
# Configured against the prefix alone: the source tree's include/ and src/ are not seen.
cmake -S "$SRC/examples/convert" -B "$OUT/example" -G Ninja -DCMAKE_PREFIX_PATH="$OUT/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$CXXFLAGS_BUILD" -DCMAKE_EXE_LINKER_FLAGS="$LDFLAGS_BUILD" \
  >"$OUT/configure.log" 2>&1
check "the example configures with find_package(hedcut)" test $? = 0
cmake --build "$OUT/example" >"$OUT/build.log" 2>&1
check "the example builds against the installed package" test $? = 0
if ! grep -q -e "-I$OUT/prefix/include" -e "isystem $OUT/prefix/include" "$OUT/example/build.ninja" 2>/dev/null; then
  bad "the example's include path is the prefix's"
else ok "the example's include path is the prefix's"; fi
EX="$OUT/example/hedcut-convert-example"
# The same program through the pkg-config file (and OpenCV's imgcodecs, which the example
# uses for its own files and hedcut does not link).
PC="env PKG_CONFIG_PATH=$OUT/prefix/lib/pkgconfig pkg-config"
# shellcheck disable=SC2086
c++ -std=c++20 -O1 $CXXFLAGS_BUILD "$SRC/examples/convert/main.cpp" -o "$OUT/example-pc" $($PC --cflags hedcut) \
  $($PC --libs hedcut) -lopencv_imgcodecs $LDFLAGS_BUILD \
  >"$OUT/pc-build.log" 2>&1
check "the example builds through pkg-config" test $? = 0 -a -x "$OUT/example-pc"

"$EX" "$SRC/clips/chelsea.png" "$OUT/example.png" >"$OUT/still.log" 2>&1; rc=$?
if [ $rc = 3 ]; then echo "SKIP: the example found no GPU: $(cat "$OUT/still.log")"; exit 77; fi
check "the example stylises a still (rc $rc)" test $rc = 0 -a -s "$OUT/example.png"
"$HEDCUT" "$SRC/clips/chelsea.png" -o "$OUT/cli.png" --quiet
check "the still matches the CLI's exactly" "$HEDCUT" diff "$OUT/cli.png" "$OUT/example.png" --max 0 --mean 0
"$OUT/example-pc" "$SRC/clips/chelsea.png" "$OUT/example-pc.png" >/dev/null 2>&1
check "the pkg-config build gives the same still" "$HEDCUT" diff "$OUT/cli.png" "$OUT/example-pc.png" --max 0 --mean 0
"$EX" "$SRC/clips/city.mp4" "$OUT/example.mkv" >"$OUT/clip.log" 2>"$OUT/clip.err"; rc=$?
check "the example converts a clip (rc $rc)" test $rc = 0 -a -s "$OUT/example.mkv"
check "the example's clip: 10 frames, progress through the callback, warm after the first" \
  bash -c "grep -q '^10 frames written' '$OUT/clip.log' && grep -q '^frame 1$' '$OUT/clip.err' && grep -q '^frame 10 (warm)$' '$OUT/clip.err'"

# The manual pages and the bash completions: where man and bash-completion look under the
# prefix (PREFIX/share/man, PREFIX/share/bash-completion/completions/NAME).
for prog in hedcut hedcut-preview hedcut-quality; do
  check "$prog's manual page is installed, and man finds it under the prefix" \
    bash -c "MANPATH='$OUT/prefix/share/man' MANWIDTH=80 man $prog 2>/dev/null | grep -q '^NAME'"
  check "  ... and its bash completion, which sets $prog's completion" \
    bash -c "source '$OUT/prefix/share/bash-completion/completions/$prog' && complete -p $prog >/dev/null"
done

# The named looks: installed, and found by name by the installed program beside it (a look
# only the prefix has: -d 8).
check "the named looks are installed" test -f "$OUT/prefix/share/hedcut/presets/newspaper.json"
echo '{"spacing": 8}' >"$OUT/prefix/share/hedcut/presets/test-look.json"
"$OUT/prefix/bin/hedcut" "$SRC/clips/chelsea.png" -o "$OUT/look.png" --preset test-look --quiet
"$HEDCUT" "$SRC/clips/chelsea.png" -o "$OUT/d8.png" -d 8 --quiet
check "  ... and found by name beside the installed program" cmp -s "$OUT/look.png" "$OUT/d8.png"

# The Python module: installed where the build's python3 finds modules under that prefix,
# importable from there alone; and under the default prefix, /usr/local, that place is on a
# plain python3's path (Debian's site configuration).
PY=$(cache Python_EXECUTABLE) PYDIR=$(cache HEDCUT_PYTHON_DIR)
if [ -n "$PY" ]; then
  check "the Python module is installed into $PYDIR" bash -c "ls '$OUT/prefix/$PYDIR'/hedcut*.so"
  check "  ... and imported from there, in a plain python3 started elsewhere" \
    bash -c "cd / && LD_PRELOAD='${HEDCUT_PYTHON_PRELOAD:-}' PYTHONPATH='$OUT/prefix/$PYDIR' '$PY' -c 'import hedcut, os; assert hedcut.__file__.startswith(\"$OUT/prefix/\"), hedcut.__file__; print(hedcut.__version__)'"
  case $PYDIR in
    lib/python3*/dist-packages)
      check "  ... which a /usr/local install puts on python3's path" \
        "$PY" -c "import sys; sys.exit(0 if '/usr/local/$PYDIR' in sys.path else 1)" ;;
  esac
fi

summary
