#!/usr/bin/env bash
# Writes the README's option table from `hedcut --help-markdown` (the option table,
# src/app/option_table.h), between its two marker lines; --check says whether it is
# current instead (tests/cli/test_readme_options.sh runs that), exit 1 if not.
#   scripts/readme-options.sh [--check] [HEDCUT] [README]
set -euo pipefail
cd "$(dirname "$0")/.."
CHECK=0
[ "${1:-}" = "--check" ] && { CHECK=1; shift; }
HEDCUT=${1:-build/hedcut}
README=${2:-README.md}
T=$(mktemp)
trap 'rm -f "$T"' EXIT
"$HEDCUT" --help-markdown > "$T"  # fails here, with hedcut's own line, if it cannot run
python3 - "$README" "$CHECK" "$T" <<'PY'
import difflib, sys
readme, check = sys.argv[1], sys.argv[2] == "1"
begin = "<!-- options: made by scripts/readme-options.sh from hedcut --help-markdown; edit the option table, not this -->"
end = "<!-- options end -->"
table = open(sys.argv[3]).read()
text = open(readme).read()
a, b = text.find(begin), text.find(end)
if a < 0 or b < a:
    sys.exit(f"{readme}: the option table's marker lines are missing")
want = text[:a] + begin + "\n\n" + table + "\n" + text[b:]
if not check:
    open(readme, "w").write(want)
elif want != text:
    sys.stderr.writelines(list(difflib.unified_diff(text.splitlines(True), want.splitlines(True), readme, "hedcut --help-markdown"))[:30])
    sys.exit(f"{readme}: the option table differs from hedcut --help-markdown (run scripts/readme-options.sh)")
else:
    print(f"{readme}: the option table is current")
PY
