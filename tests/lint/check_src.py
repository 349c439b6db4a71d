#!/usr/bin/env python3
"""Architecture rules of src/ that a reader cannot see at a glance (STYLE.md):

1. No mutable static state: no `static` or `thread_local` variable that is not const or
   constexpr (a function-local cache, a counter), and no variable at namespace scope that is
   not const. A library that threads, Python and MPI front ends share keeps its state in
   objects.
2. No folder of src/ holds more than a third of its lines (io grew to 45 % once).

Usage: check_src.py SRC_DIR; exit status 1 with one line per finding.
"""
import pathlib
import re
import sys

STATIC = re.compile(r"^\s*(static|thread_local)\s+(?!const\b|constexpr\b|inline\s+constexpr\b|"
                    r"_assert|_cast|void\b)")
# A declaration at namespace scope (column 0) of a variable: a type, a name, then = ; or {.
NAMESPACE_VAR = re.compile(r"^(?!const\b|constexpr\b|inline\s+constexpr\b|extern\s+const\b|"
                           r"using\b|namespace\b|template\b|struct\b|class\b|enum\b|typedef\b|"
                           r"return\b|[#}/])[A-Za-z_][\w:<>, ]*[\s*&]+[a-z_]\w*\s*(=|;|\{)")


def strip_comments(text):
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return re.sub(r"//[^\n]*", "", text)


def main():
    src = pathlib.Path(sys.argv[1])
    findings = []
    lines_by_folder = {}
    for f in sorted(src.rglob("*.[ch]pp")):
        text = f.read_text()
        folder = f.relative_to(src).parts[0]
        lines_by_folder[folder] = lines_by_folder.get(folder, 0) + text.count("\n")
        for n, line in enumerate(strip_comments(text).split("\n"), 1):
            # A function (static or not) has a '(' before any '='; a variable does not.
            head = line.split("=")[0]
            if STATIC.match(line) and "(" not in head:
                findings.append(f"{f}:{n}: mutable static state: {line.strip()}")
            if NAMESPACE_VAR.match(line) and "(" not in head:
                findings.append(f"{f}:{n}: non-const variable at namespace scope: {line.strip()}")
    total = sum(lines_by_folder.values())
    for folder, n in sorted(lines_by_folder.items()):
        if 3 * n > total:
            findings.append(f"{src / folder}: {n} of src/'s {total} lines, more than a third")
    for line in findings:
        print(line)
    if findings:
        return 1
    print(f"lint: src/ has no mutable static state; largest folder "
          f"{max(lines_by_folder, key=lines_by_folder.get)} holds "
          f"{max(lines_by_folder.values())} of {total} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
