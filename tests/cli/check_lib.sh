# Shared by the end-to-end scripts (sourced, with the script's own arguments ROCKET6_BINARY
# SOURCE_DIR): the binary and source in $bin and $src, a scratch directory $work removed at
# exit, and check "description" command... counting passes and failures.
set -u
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# Under the sanitizers (ROCKET6_SANITIZED=1, which tests/CMakeLists.txt sets for every
# end-to-end test of that build) a flight costs ten times as much: a script adds
# "${sanitized_fast[@]}" to the runs whose checks hold at the fast setting too. The sanitizers
# look for memory and undefined-behaviour errors, which the code paths show at any step.
# There the gravity turn's kick is given (the ideal ascent's design, docs/ascent.md) rather than
# designed at each load (13 to 15 pre-flight flights, tens of seconds under the sanitizers): every
# run, mc and sweep of the script goes through a wrapper that adds it unless the command gives
# one; tests/unit/test_ascent_design.cpp designs under every build.
sanitized_fast=()
if [ "${ROCKET6_SANITIZED:-0}" = 1 ]; then
  sanitized_fast=(--step 0.005 --integrator heun)
  real_bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"  # scripts cd elsewhere
  bin="$work/bin/rocket6"
  mkdir -p "$work/bin"
  cat >"$bin" <<WRAPPER
#!/usr/bin/env bash
case "\$1" in
  run | mc | sweep)
    case " \$* " in
      *kick_pitch_deg*) ;;
      *) exec "$real_bin" "\$@" --set control.gravity_turn.kick_pitch_deg=62.2 ;;
    esac
    ;;
esac
exec "$real_bin" "\$@"
WRAPPER
  chmod +x "$bin"
fi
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
