#!/usr/bin/env bash
# Runs the grid-search benchmark (release build) and saves its table, with when and where it was
# measured, to book/src/search/benchmark.txt, which the mazes page includes. A measurement,
# not a pinned answer: re-run it on your machine for your numbers.
#   bash benches/search_record.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out=book/src/search/benchmark.txt
table=$(cargo bench --quiet --bench search 2>/dev/null)
{
  echo "cargo bench --bench search, measured $(date -u +%Y-%m-%d) on $(nproc) cores ($(uname -m))"
  echo
  echo "$table"
} > "$out"
cat "$out"
