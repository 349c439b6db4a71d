#!/usr/bin/env bash
# Runs the bad-input catalogue (tests/bad_inputs/README.md): every case must be refused with
# exit status 2 and exactly one line on stderr, equal to the case's expected_stderr, and must
# leave no output behind.
#
# Usage: run_bad_inputs.sh ROCKET6_BINARY SOURCE_DIR [VMEM_LIMIT_KB [CASE_NAME...]]
#   VMEM_LIMIT_KB  virtual memory limit of each run (default 1000000, 0 = none; sanitizer
#                  builds reserve terabytes of shadow memory and need 0). A reader that would
#                  allocate for a table claiming 10^9 rows fails this limit instead of passing.
#   CASE_NAME      run only these cases (default: every directory of tests/bad_inputs).
#   ROCKET6_BAD_INPUTS_PRINT=1  print what each case produced (for writing expected_stderr).
#   ROCKET6_BAD_INPUTS_SHARD=K/N  run every N-th case from the K-th (1 <= K <= N) of the
#                  default list: ctest runs the catalogue as N tests that share the cores.
#
# A case is a directory with:
#   what             one line: what is wrong (the catalogue's table says the same)
#   expected_stderr  the exact line rocket6 must print, with the paths normalised (below)
#   args             optional: the command line after `rocket6`, one argument per line, @CASE@
#                    standing for the case directory (default: run @CASE@/scenario.yaml);
#                    `--out OUT` is always appended
#   setup.sh         optional: run in the case's copy first (FIFOs and modes git cannot keep)
#   skip_if_root     optional: the case cannot fail for root; its content says why
#   and the input files.
# Each case runs on a copy at WORK/tests/bad_inputs/NAME, with WORK/data linking to the
# source's data/, so that relative paths work as in the source tree. Messages are compared
# with WORK/ removed from the paths, i.e. relative to the source directory.
set -u
# Absolute, because each case runs in its own directory.
bin="$(realpath "$1")"
src="$(realpath "$2")"
vmem_kb="${3:-1000000}"
shift $(($# < 3 ? $# : 3))
catalogue="$src/tests/bad_inputs"

cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  shard="${ROCKET6_BAD_INPUTS_SHARD:-1/1}"
  k="${shard%/*}" n="${shard#*/}"
  if ! [[ "$k" =~ ^[1-9][0-9]*$ && "$n" =~ ^[1-9][0-9]*$ ]] || [ "$k" -gt "$n" ]; then
    echo "run_bad_inputs.sh: ROCKET6_BAD_INPUTS_SHARD=$shard: expected K/N with 1 <= K <= N" >&2
    exit 2
  fi
  i=0
  for d in "$catalogue"/*/; do
    [ $((i % n)) -eq $((k - 1)) ] && cases+=("$(basename "$d")")
    i=$((i + 1))
  done
fi

passed=0
failed=0
skipped=0
fail() {  # fail CASE REASON [DETAIL]
  echo "FAILED: $1: $2"
  [ -n "${3:-}" ] && printf '%s\n' "$3" | sed 's/^/    /'
  failed=$((failed + 1))
}

for name in "${cases[@]}"; do
  case_src="$catalogue/$name"
  if [ ! -f "$case_src/what" ]; then
    fail "$name" "not a case (no 'what' file)"
    continue
  fi
  if ! grep -qF "| \`$name\` |" "$catalogue/README.md"; then
    fail "$name" "missing from the table in tests/bad_inputs/README.md"
    continue
  fi
  if [ -f "$case_src/skip_if_root" ] && [ "$(id -u)" -eq 0 ]; then
    echo "skipped: $name: $(cat "$case_src/skip_if_root")"
    skipped=$((skipped + 1))
    continue
  fi

  work="$(mktemp -d)"
  mkdir -p "$work/tests/bad_inputs"
  ln -s "$src/data" "$work/data"
  case_dir="$work/tests/bad_inputs/$name"
  cp -a "$case_src" "$case_dir"
  if [ -f "$case_dir/setup.sh" ]; then
    (cd "$case_dir" && bash ./setup.sh) || {
      fail "$name" "setup.sh failed"
      rm -rf "$work"
      continue
    }
  fi
  # Every path and every file's hash: an input changed in place fails as one left behind.
  snapshot() {
    cd "$work" && { find . -path ./data -prune -o -print | grep -vxE '\./(stdout|stderr)';
      find . -path ./data -prune -o -type f ! -name stdout ! -name stderr -exec sha256sum {} +; } |
      LC_ALL=C sort
  }
  before="$(snapshot)"

  args=(run "@CASE@/scenario.yaml")
  if [ -f "$case_dir/args" ]; then mapfile -t args <"$case_dir/args"; fi
  args=("${args[@]//@CASE@/$case_dir}")

  # A hang (e.g. opening a FIFO) shows as the timeout's status 124.
  (
    cd "$work" || exit 1
    if [ "$vmem_kb" -gt 0 ]; then ulimit -v "$vmem_kb"; fi
    exec timeout 60 "$bin" "${args[@]}" --out "$work/out" >"$work/stdout" 2>"$work/stderr"
  )
  status=$?
  actual="$(sed "s|$work/||g" "$work/stderr")"
  lines="$(wc -l <"$work/stderr")"
  after="$(snapshot)"
  if [ "${ROCKET6_BAD_INPUTS_PRINT:-0}" = 1 ]; then
    echo "$name [status $status, $lines lines]: $actual"
  fi

  expected="$(cat "$case_src/expected_stderr" 2>/dev/null)"
  if [ "$status" -ne 2 ]; then
    fail "$name" "exit status $status, expected 2" "$actual"
  elif [ "$lines" -ne 1 ] || [ "$(tail -c 1 "$work/stderr" | od -An -c | tr -d ' ')" != '\n' ]; then
    fail "$name" "stderr is not exactly one line" "$actual"
  elif [ "$actual" != "$expected" ]; then
    fail "$name" "unexpected message" "$(printf 'expected: %s\nactual:   %s' "$expected" "$actual")"
  elif [ -s "$work/stdout" ]; then
    fail "$name" "printed on stdout" "$(head -c 500 "$work/stdout")"
  elif [ "$before" != "$after" ]; then
    fail "$name" "left files behind or changed one (output, staging directory, an input)" \
      "$(diff <(echo "$before") <(echo "$after") | grep '^[<>]')"
  else
    passed=$((passed + 1))
  fi
  chmod -R u+rwx "$work" 2>/dev/null
  rm -rf "$work"
done

echo "bad inputs: $passed passed, $failed failed, $skipped skipped (of ${#cases[@]})"
[ "$failed" -eq 0 ]
