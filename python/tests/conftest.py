"""Shared by the tests of the Python module: the build's rocket6 command (ROCKET6_EXE), the
source tree (ROCKET6_SOURCE_DIR), and a helper that runs the command there."""
import os
import subprocess

import pytest

EXE = os.environ.get("ROCKET6_EXE", "build/release/rocket6")
SRC = os.environ.get("ROCKET6_SOURCE_DIR", os.getcwd())

# The fast setting of docs/performance.md: the tests fly the real scenarios at 5 ms, Heun.
FAST = ["--step", "0.005", "--integrator", "heun"]


def cli(*args, check=True):
    """Runs the rocket6 command in the source tree; returns the CompletedProcess."""
    p = subprocess.run([EXE, *args], cwd=SRC, capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"rocket6 {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p


@pytest.fixture(autouse=True)
def in_source_tree(monkeypatch):
    """Every test runs in the source tree, as the command line's do (relative paths agree)."""
    monkeypatch.chdir(SRC)
