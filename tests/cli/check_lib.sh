# Shared by the end-to-end scripts (sourced, with the script's own arguments ROCKET6_BINARY
# SOURCE_DIR): the binary and source in $bin and $src, a scratch directory $work removed at
# exit, and check "description" command... counting passes and failures.
set -u
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
check() {  # check "description" command...
  local what="$1"
  shift
  if "$@"; then
    passes=$((passes + 1))
  else
    echo "FAILED: $what"
    failures=$((failures + 1))
  fi
}
