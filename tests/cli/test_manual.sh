#!/usr/bin/env bash
# The manual pages (--help-man) and the bash completion scripts (--bash-completion) that
# each program makes from its option table (src/app/manual.h): each page is man(7) that
# groff reads without a warning, has its sections, and names every option --help lists,
# the subcommands' too; each script is bash and completes option names, an option's
# values, files and the subcommands. No GPU needed, nor a display for hedcut-preview.
#   test_manual.sh HEDCUT PREVIEW QUALITY OUT
set -u
HEDCUT=$1 PREVIEW=$2 QUALITY=$3 OUT=$4
rm -rf "$OUT"; mkdir -p "$OUT/cwd"
command -v groff >/dev/null || { echo "FAIL: groff is not installed (scripts/install-deps.sh installs groff-base)"; exit 1; }
fails=0 passes=0
check() {  # WHAT COMMAND...
  local what=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

# Each long option of a --help listing, one a line.
longOptions() { sed -n 's/^  \(-[^ ,]*,\)\{0,1\}\(--[a-z0-9][a-z0-9-]*\).*/\2/p'; }

for prog in "$HEDCUT" "$PREVIEW" "$QUALITY"; do
  name=$(basename "$prog")
  page="$OUT/$name.1"
  # No input, no display: like --help, the page needs neither.
  env -u DISPLAY -u WAYLAND_DISPLAY "$prog" --help-man >"$page" 2>"$OUT/$name.err"
  check "$name --help-man exits 0 with nothing on stderr" test $? -eq 0 -a ! -s "$OUT/$name.err"
  groff -man -Tutf8 -ww -z "$page" 2>"$OUT/$name.groff"
  check "$name's page reads in groff without a warning: $(head -3 "$OUT/$name.groff")" test ! -s "$OUT/$name.groff"
  MANWIDTH=100 man -l "$page" 2>/dev/null >"$OUT/$name.txt"
  for heading in NAME SYNOPSIS DESCRIPTION OPTIONS "SEE ALSO"; do
    check "$name's page has its $heading section" grep -q "^$heading\$" "$OUT/$name.txt"
  done
  check "$name's NAME line" grep -q "^ *$name - " "$OUT/$name.txt"
  # Every option --help lists is on the page, as a tag of its own (\fB\-\-name\fR).
  "$prog" --help | longOptions >"$OUT/$name.options"
  n=$(wc -l <"$OUT/$name.options")
  check "$name --help lists options ($n)" test "$n" -gt 3
  missing=""
  while read -r opt; do
    grep -qF "\\fB${opt//-/\\-}\\fR" "$page" || missing+=" $opt"
  done <"$OUT/$name.options"
  check "$name's page tags every option of --help (missing:$missing)" test -z "$missing"
  # The same page each time: no date or other changing text.
  env -u DISPLAY "$prog" --help-man | cmp -s - "$page"
  check "$name's page is the same on a second run" test $? -eq 0
done

# hedcut's page: the subcommands, each with its own options, and the sections after them.
txt="$OUT/hedcut.txt"
for heading in COMMANDS EXAMPLES "EXIT STATUS" ENVIRONMENT FILES; do
  check "hedcut's page has its $heading section" grep -q "^$heading\$" "$txt"
done
for sub in metrics diff plan run-segment join; do
  check "hedcut's page has the subcommand $sub" grep -q "^   hedcut $sub \[OPTIONS\]" "$txt"
  missing=""
  for opt in $("$HEDCUT" "$sub" --help | longOptions); do
    # The subcommand's section: from its heading to the next heading.
    sed -n "/^   hedcut $sub \[OPTIONS\]/,/^   hedcut [a-z-]* \[OPTIONS\]\|^[A-Z]/p" "$txt" | grep -q -- "^ *$opt\( \|$\)\|, $opt\( \|$\)" ||
      missing+=" $opt"
  done
  check "hedcut's page lists every option of hedcut $sub under it (missing:$missing)" test -z "$missing"
done
check "hedcut's page gives an enum's names and its default" grep -A4 -- "^ *--background NAME" "$txt" | tr -s ' \n' ' ' | grep -q "Values: keep, paper. Default: keep."
check "hedcut's page names the installed presets" bash -c "grep -A3 'share/hedcut/presets' '$txt' | grep -q newspaper"
check "hedcut's page gives exit status 2" grep -qE "^ +2 +a usage error" "$txt"

# The completion scripts: bash reads them, and they complete.
for prog in "$HEDCUT" "$PREVIEW" "$QUALITY"; do
  name=$(basename "$prog")
  "$prog" --bash-completion >"$OUT/$name.bash"
  check "$name --bash-completion exits 0" test $? -eq 0
  check "$name's completion script is bash" bash -n "$OUT/$name.bash"
  check "$name's completion script is for $name" grep -q "^complete -F _[a-z_]* $name\$" "$OUT/$name.bash"
done
touch "$OUT/cwd/portrait.png" "$OUT/cwd/plan-notes.txt" "$OUT/cwd/new-look.json"
mkdir -p "$OUT/cwd/photos"
# What the completion offers for the words given (the last the one being completed), one
# a line, sorted.
completes() {  # SCRIPT PROGRAM WORD...
  local script=$1
  shift
  (cd "$OUT/cwd" && bash -c '
    source "$1"; shift
    COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1))
    fn=$(sed -n "s/^complete -F \([^ ]*\) .*/\1/p" "'"$script"'")
    $fn 2>/dev/null
    printf "%s\n" "${COMPREPLY[@]}"' _ "$script" "$@") | sed '/^$/d' | LC_ALL=C sort
}
is() {  # WANT GOT: the lines, space-separated
  [ "$1" = "$(echo $2)" ] || { echo "    want: $1"; echo "    got:  $(echo $2)"; return 1; }
}
H="$OUT/hedcut.bash"
check "an option's names from their start" is "--style --style-hysteresis" "$(completes "$H" hedcut --sty)"
check "two names that start alike" is "--segment-seconds --segments" "$(completes "$H" hedcut plan in.mp4 --seg)"
check "an enum's values" is "hedcut mosaic tsp" "$(completes "$H" hedcut in.png --style '')"
check "an enum's values from a start" is "paper" "$(completes "$H" hedcut in.png --background p)"
check "a named list's values" is "slow slower superfast" "$(completes "$H" hedcut in.mp4 --x264-preset s)"
check "the presets by name, and files (a preset's path)" is "new-look.json newspaper" "$(completes "$H" hedcut in.png --preset new)"
check "after a flag, the next option" is "--style --style-hysteresis" "$(completes "$H" hedcut in.png -y --sty)"
check "after a flag, files" is "photos plan-notes.txt portrait.png" "$(completes "$H" hedcut in.png --no-lines p)"
check "a value after = (--style=m)" is "mosaic" "$(completes "$H" hedcut in.png --style = m)"
check "the values after a bare = (--style=)" is "hedcut mosaic tsp" "$(completes "$H" hedcut in.png --style =)"
check "a number: nothing offered" is "" "$(completes "$H" hedcut in.png -d '')"
check "an output: files" is "photos plan-notes.txt portrait.png" "$(completes "$H" hedcut in.png -o p)"
check "the first word: a subcommand or a file" is "photos plan plan-notes.txt portrait.png" "$(completes "$H" hedcut p)"
check "a later word: files only" is "photos plan-notes.txt portrait.png" "$(completes "$H" hedcut in.png p)"
check "a subcommand's own options" is "--flow" "$(completes "$H" hedcut metrics a.mp4 b.mp4 --fl)"
check "a subcommand's option's values" is "deepflow dis-fine dis-medium farneback tvl1" "$(completes "$H" hedcut metrics a b --flow '')"
check "after a plan's --, the conversion's options" is "--style-hysteresis" "$(completes "$H" hedcut plan in.mp4 -- --style-)"
check "after a plan's --, the conversion's values" is "hedcut mosaic tsp" "$(completes "$H" hedcut plan in.mp4 -- --style '')"
all=$(completes "$H" hedcut --)
missing=""
for opt in $("$HEDCUT" --help | longOptions); do grep -qx -- "$opt" <<<"$all" || missing+=" $opt"; done
check "every option of hedcut --help is offered (missing:$missing)" test -z "$missing"
check "hedcut-preview: its own options" is "--screenshot" "$(completes "$OUT/hedcut-preview.bash" hedcut-preview in.png --scr)"
check "hedcut-preview: the CLI's options it takes" is "--dots-across" "$(completes "$OUT/hedcut-preview.bash" hedcut-preview in.png --dots)"
check "hedcut-quality: the pipeline's options" is "--isophotes" "$(completes "$OUT/hedcut-quality.bash" hedcut-quality in.png --isoph)"

echo "manual pages and completion: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
