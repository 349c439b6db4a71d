#!/usr/bin/env python3
"""Test sources write only into directories of their own (issue 26).

A test that writes under a fixed name in a shared temporary directory passes or fails by what an
earlier run left there, and two suites at once overwrite each other's files. So in the test
sources (tests/, python/tests/, fuzz/; C++, shell, Python and CMake files) this finds:

1. a literal absolute temporary path: /tmp, /var/tmp or /dev/shm;
2. GoogleTest's testing::TempDir(), one shared directory that ignores $TMPDIR;
3. std::filesystem::temp_directory_path() in a file that makes no unique directory with
   mkdtemp (the C++ tests use tests/unit/scratch_dir.hpp, which does).

Shell tests use `mktemp -d` (which honours $TMPDIR) with a trap that removes it; Python tests
pytest's tmp_path. Usage: check_tests.py DIR...; exit status 1 with one line per finding.
"""
import pathlib
import re
import sys

SUFFIXES = {".cpp", ".hpp", ".h", ".cc", ".sh", ".py", ".txt", ".cmake"}
TMP_LITERAL = re.compile(r"(?<![\w.$/-])/(tmp|var/tmp|dev/shm)(?![\w-])")
GTEST_TEMPDIR = re.compile(r"\btesting::TempDir\s*\(")
COMMENT = re.compile(r"^\s*(//|#(?!include)|\*|/\*)")
TEMP_DIRECTORY_PATH = re.compile(r"\btemp_directory_path\s*\(")


def sources(roots):
    for root in roots:
        root = pathlib.Path(root)
        files = [root] if root.is_file() else sorted(root.rglob("*"))
        for f in files:
            if f.is_file() and (f.suffix in SUFFIXES or f.name == "CMakeLists.txt"):
                yield f


def main():
    roots = sys.argv[1:]
    findings = []
    checked = 0
    for f in sources(roots):
        # The lint itself and its examples of what it must find are not the suite's tests
        # (unless asked for by name, as run_lint.sh does with bad_tests/).
        if "lint" in f.parts and not any("bad_tests" in pathlib.Path(r).parts for r in roots):
            continue
        checked += 1
        text = f.read_text(errors="replace")
        makes_unique = "mkdtemp" in text
        for n, line in enumerate(text.split("\n"), 1):
            if COMMENT.match(line):  # a comment may say where the system's directory is
                continue
            if TMP_LITERAL.search(line):
                findings.append(f"{f}:{n}: a literal temporary path: {line.strip()}")
            if GTEST_TEMPDIR.search(line):
                findings.append(f"{f}:{n}: testing::TempDir() is one shared directory "
                                f"(use tests/unit/scratch_dir.hpp): {line.strip()}")
            if TEMP_DIRECTORY_PATH.search(line) and not makes_unique:
                findings.append(f"{f}:{n}: temp_directory_path() without a unique directory "
                                f"(use tests/unit/scratch_dir.hpp): {line.strip()}")
    for line in findings:
        print(line)
    if findings:
        return 1
    print(f"lint: {checked} test sources name no shared temporary path")
    return 0


if __name__ == "__main__":
    sys.exit(main())
