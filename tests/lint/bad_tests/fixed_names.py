# Lint example (tests/lint/check_tests.py must find the line below); not run.
OUT = "/tmp/rocket6_sweep"
