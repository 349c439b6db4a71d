#!/usr/bin/env bash
# The architecture lint (check_src.py) on src/, after checking that it finds what it must in
# bad_example/: three pieces of mutable state and a folder with more than a third of the lines.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$1"
if found=$(/usr/bin/python3 "$here/check_src.py" "$here/bad_example"); then
  echo "lint: check_src.py found nothing in bad_example/" >&2
  exit 1
fi
n=$(printf '%s\n' "$found" | wc -l)
if [ "$n" -ne 4 ]; then
  echo "lint: check_src.py found $n problems in bad_example/, expected 4:" >&2
  printf '%s\n' "$found" >&2
  exit 1
fi
/usr/bin/python3 "$here/check_src.py" "$src/src"
