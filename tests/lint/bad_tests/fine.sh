# Lint example: nothing here to find (a unique directory removed at exit, paths under it).
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
echo "$work/tmp/x" "$TMPDIR/y" ./tmp/z
