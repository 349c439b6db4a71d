#!/usr/bin/env python3
"""The layer order of rocket6, declared once and kept (docs/architecture.md, issue 27).

The order is the table of docs/architecture.md whose header starts `| layer (folder) |`: one
row per layer, its folder in backquotes in the first cell (`core`, or `apps/` for a folder
beside src/), and in the `uses` cell the layers it links directly (other words there, such as
Eigen or yaml-cpp, are libraries from outside). A layer may include the headers of the layers
it uses and of theirs, all the way down, and its own.

Findings:
1. the declared order has a cycle (a layer that uses itself through others);
2. a folder of src/, or apps/ or python/src, that has no row;
3. an #include "x/..." of a layer x that is not below the including one (up the order, or
   sideways to a layer it does not use);
4. a cycle among the folders' actual includes (each one printed once, as a path).

Usage: check_layers.py DOC ROOT: DOC the markdown file with the table, ROOT the tree holding
src/ (and apps/, python/src when there). Exit status 1 with one line per finding.
"""
import pathlib
import re
import sys

HEADER = re.compile(r"^\|\s*layer \(folder\)\s*\|")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([A-Za-z0-9_]+)/[^"]+"', re.M)
# Folders beside src/ that are front ends, and where their code is.
BESIDE = {"apps": "apps", "python": "python/src"}


def read_order(doc):
    """{layer: [layers it uses]} from the table, in the order of its rows."""
    lines = pathlib.Path(doc).read_text().splitlines()
    start = next((i for i, l in enumerate(lines) if HEADER.match(l)), None)
    if start is None:
        sys.exit(f"{doc}: no table whose header starts '| layer (folder) |'")
    cols = [c.strip() for c in lines[start].strip().strip("|").split("|")]
    uses_col = cols.index("uses")
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        name = re.match(r"`([^`]+)`", cells[0])
        if name is None:
            continue
        uses = re.sub(r"\([^)]*\)", "", cells[uses_col])
        rows.append((name.group(1).rstrip("/"), [w.strip() for w in uses.split(",") if w.strip()]))
    layers = {n for n, _ in rows}
    return {n: [u for u in uses if u in layers] for n, uses in rows}


def find_cycle(graph):
    """A cycle of graph ({node: [node]}) as a list of nodes, or None."""
    state = {}

    def visit(n, path):
        state[n] = "open"
        for m in graph.get(n, []):
            if state.get(m) == "open":
                return path[path.index(m):] + [m]
            if m not in state:
                found = visit(m, path + [m])
                if found:
                    return found
        state[n] = "done"
        return None

    for n in graph:
        if n not in state:
            found = visit(n, [n])
            if found:
                return found
    return None


def below(order, layer):
    """Every layer `layer` may include: itself and everything it uses, transitively."""
    seen, pending = {layer}, [layer]
    while pending:
        for m in order.get(pending.pop(), []):
            if m not in seen:
                seen.add(m)
                pending.append(m)
    return seen


def main():
    doc, root = sys.argv[1], pathlib.Path(sys.argv[2])
    order = read_order(doc)
    findings = []
    cycle = find_cycle(order)
    if cycle:
        findings.append(f"{doc}: the declared layer order has a cycle: {' -> '.join(cycle)}")
    folders = {}
    src = root / "src"
    if src.is_dir():
        folders.update({d.name: d for d in sorted(src.iterdir()) if d.is_dir()})
    for layer, where in BESIDE.items():
        if (root / where).is_dir():
            folders[layer] = root / where
    actual = {}
    for layer, d in folders.items():
        if layer not in order:
            findings.append(f"{d}: a folder without a row in {doc}'s layer table")
            continue
        allowed = below(order, layer)
        for f in sorted(d.rglob("*.[ch]pp")):
            text = f.read_text()
            for m in INCLUDE.finditer(text):
                target = m.group(1)
                if target not in folders or target == layer:
                    continue
                actual.setdefault(layer, set()).add(target)
                if target not in allowed:
                    line = text.count("\n", 0, m.start()) + 1
                    findings.append(f"{f}:{line}: includes {target}/, which is not below {layer} "
                                    f"in {doc}")
    real_cycle = find_cycle({k: sorted(v) for k, v in sorted(actual.items())})
    if real_cycle:
        findings.append(f"{root}: the folders' includes have a cycle: {' -> '.join(real_cycle)}")
    for line in findings:
        print(line)
    if findings:
        return 1
    print(f"lint: {len(folders)} folders include only what is below them in {doc}'s "
          f"{len(order)} layers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
