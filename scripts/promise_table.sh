#!/usr/bin/env bash
# scripts/promise_table.sh BEFORE_BIN AFTER_BIN SOURCE_DIR OUT.md: the table of issue 28's cases
# (its closing note), each run with a binary from before and one from after: the rows the
# promise scripts record (ROCKET6_PROMISE_TABLE) and bad inputs 200-299, status and first line.
# ROCKET6_PROMISE_TIMEOUT=20 counts a case that takes longer as a hang.
before="$1"; after="$2"; src="$3"; out="$4"
tmp="$(mktemp -d)"
for which in before after; do
  bin="${!which}"
  : >"$tmp/$which.rows"
  for s in "$src"/tests/cli/promise_*.sh; do
    [ "$(basename "$s")" = promise_lib.sh ] && continue
    ROCKET6_PROMISE_TABLE="$tmp/$which.rows" timeout 900 bash "$s" "$bin" "$src" >"$tmp/$which.$(basename "$s").log" 2>&1
  done
  names=$(cd "$src/tests/bad_inputs" && ls -d 2[0-9][0-9]_* 2>/dev/null)
  if [ -n "$names" ]; then
    ROCKET6_BAD_INPUTS_PRINT=1 bash "$src/tests/bad_inputs/run_bad_inputs.sh" "$bin" "$src" 1000000 $names 2>&1 |
      sed -n 's/^\(2[0-9][0-9]_[^ ]*\) \[status \([0-9]*\), [0-9]* lines\]: \(.*\)$/bad_inputs | \1 | \2 | \3/p' >>"$tmp/$which.rows"
  fi
done
/usr/bin/python3 - "$tmp" "$out" <<'PY'
import sys
tmp, out = sys.argv[1], sys.argv[2]
def rows(w):
    d = {}
    for l in open(f"{tmp}/{w}.rows", errors="replace"):
        p = l.rstrip("\n").split(" | ", 3)
        if len(p) == 4: d.setdefault((p[0], p[1]), (p[2], p[3]))
    return d
b, a = rows("before"), rows("after")
def cell(t): return t.replace("|", "\\|").replace("rocket6: error: ", "")[:160]
with open(out, "w") as f:
    f.write("| suite | case | before: status, first line | after: status, first line |\n|---|---|---|---|\n")
    for k in sorted(a):
        bs = b.get(k, ("-", "(not run)"))
        f.write(f"| {k[0]} | {cell(k[1])} | {bs[0]}: {cell(bs[1])} | {a[k][0]}: {cell(a[k][1])} |\n")
print(len(a), "cases")
PY
rm -rf "$tmp"
