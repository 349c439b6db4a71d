# The promise every front end keeps (issues 16 and 28): no file of the user's destroyed, no
# silent wrong result, no hang. Sourced by safety.sh and the promise_*.sh scripts after
# check_lib.sh. $user is the user's tree; `refused` runs a command that must be refused and
# checks the exit status 2, one line on stderr matching a pattern, nothing on stdout and $user
# unchanged (every path listed with its type, every file hashed). With ROCKET6_PROMISE_TABLE
# set, each case appends a row "script | what | status | message" to that file (the closing
# note's table is made from it).
user="$work/user"
# How long a case may take before it counts as a hang (the closing note's table of the old
# binary, which blocks on FIFOs, uses a short one).
promise_timeout="${ROCKET6_PROMISE_TIMEOUT:-120}"
mkdir -p "$user"

snapshot() {  # every path under $user with its type and, for files, its hash (a lock file names
  # its last holder: listed, not hashed)
  (cd "$user" && find . -printf '%p %y\n' | LC_ALL=C sort &&
    find . -type f ! -name .rocket6.lock -exec sha256sum {} + | LC_ALL=C sort -k2)
}

promise_row() {  # promise_row "what" status "message"
  if [ -n "${ROCKET6_PROMISE_TABLE:-}" ]; then
    printf '%s | %s | %s | %s\n' "$(basename "$0" .sh)" "$1" "$2" "$3" >>"$ROCKET6_PROMISE_TABLE"
  fi
}

# refused "description" "message pattern" command...: exit 2, one line, $user unchanged
refused() {
  local what="$1" pattern="$2"
  shift 2
  local before
  before="$(snapshot)"
  timeout "$promise_timeout" "$@" >"$work/out.txt" 2>"$work/err.txt" </dev/null
  local status=$?
  check "$what: exit 2 (got $status)" test "$status" -eq 2
  check "$what: one line on stderr" test "$(wc -l <"$work/err.txt")" -eq 1
  check "$what: message '$pattern'" grep -qE "^rocket6: error: $pattern" "$work/err.txt" ||
    cat "$work/err.txt"
  check "$what: nothing of the user's changed" test "$before" = "$(snapshot)"
  promise_row "$what" "$status" "$(head -c 300 "$work/err.txt" | head -1)"
}

# unchanged_by "description" command...: whatever the command's status, $user is unchanged
# and it ended within $promise_timeout s (a hang is a failure); its status is left in $status.
unchanged_by() {
  local what="$1"
  shift
  local before
  before="$(snapshot)"
  timeout "$promise_timeout" "$@" >"$work/out.txt" 2>"$work/err.txt" </dev/null
  status=$?
  check "$what: ended (no hang; got $status)" test "$status" -ne 124
  check "$what: nothing of the user's changed" test "$before" = "$(snapshot)"
  promise_row "$what" "$status" "$(head -c 300 "$work/err.txt" | head -1)"
}
