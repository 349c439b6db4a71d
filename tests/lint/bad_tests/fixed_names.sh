# Lint example (tests/lint/check_tests.py must find the line below); not run.
"$bin" run scenario.yaml --out /var/tmp/rocket6_out
