#!/usr/bin/env bash
# The lints, each first shown to find what it must in its own examples:
# - check_src.py (architecture of src/) on bad_example/: three pieces of mutable state and a
#   folder with more than a third of the lines;
# - check_tests.py (tests write only into directories of their own) on bad_tests/: five
#   shared temporary paths, and nothing in bad_tests/fine.sh;
# - check_layers.py (the layer order of docs/architecture.md's table) on bad_layers/: a
#   declared cycle, a folder without a row, an include up and one sideways, a cycle of includes;
# - apps/ at most 370 lines (argument parsing only: about 25 per subcommand).
# Usage: run_lint.sh SOURCE_DIR
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$1"
expect_findings() {  # expect_findings N LINT ARGS...: the lint must fail with N lines
  local n="$1" lint="$2" found
  shift 2
  if found=$(/usr/bin/python3 "$here/$lint" "$@"); then
    echo "lint: $lint found nothing in $*" >&2
    exit 1
  fi
  if [ "$(printf '%s\n' "$found" | wc -l)" -ne "$n" ]; then
    echo "lint: $lint found $(printf '%s\n' "$found" | wc -l) problems in $*, expected $n:" >&2
    printf '%s\n' "$found" >&2
    exit 1
  fi
}
expect_findings 4 check_src.py "$here/bad_example"
expect_findings 5 check_tests.py "$here/bad_tests"
expect_findings 5 check_layers.py "$here/bad_layers/architecture.md" "$here/bad_layers"
/usr/bin/python3 "$here/check_tests.py" "$here/bad_tests/fine.sh"
/usr/bin/python3 "$here/check_src.py" "$src/src"
/usr/bin/python3 "$here/check_tests.py" "$src/tests" "$src/python/tests" "$src/fuzz"
/usr/bin/python3 "$here/check_layers.py" "$src/docs/architecture.md" "$src"
# apps/ is argument parsing only (docs/architecture.md): at most 370 lines in all (13 subcommands:
# rocket6-mpi sweep, whose options it shares with rocket6 sweep, is the 13th).
apps_lines=$(cat "$src"/apps/* | wc -l)
if [ "$apps_lines" -gt 370 ]; then
  echo "lint: apps/ holds $apps_lines lines, more than 370: move the logic into the layers" >&2
  exit 1
fi
echo "lint: apps/ holds $apps_lines lines (at most 370)"
