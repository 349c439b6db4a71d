#!/usr/bin/env bash
# 16 MB of text: made at test time, not kept in git.
{
  printf 'name: nodes\nsequence: ['
  yes '{ },' | head -n 4000000 | tr -d '\n'
  printf '{ }]\n'
} > scenario.yaml
