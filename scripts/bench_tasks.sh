#!/usr/bin/env bash
# How long a student waits: for each task of exercises.toml, a save of its file (the file's time
# stamp moved, as an editor's save does) and then `scripts/task.sh check TASK`, timed from the
# save to the verdict, on a warm build (issue 24: under 15 s for every task). A benchmark, not a
# test: it says how long, and that every verdict is "solved"; the times depend on the machine.
#
#   scripts/bench_tasks.sh [TASK ...]       every task, or these; the table on standard output
#   scripts/bench_tasks.sh --record         every task, and the table written to
#                                           book/src/task-times.txt (shown on the maintaining page)
# Run it with nothing else building: it shares target/ with cargo.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
record=0
if [ "${1:-}" = "--record" ]; then record=1; shift; fi
mapfile -t tasks < <(python3 - "$@" <<'EOF'
import sys
sys.path.insert(0, "scripts")
import task
table = task.load_table()
names = sys.argv[1:] or list(table)
for n in names:
    if n not in table:
        sys.exit(f"bench_tasks: no task {n} in exercises.toml (scripts/task.sh status lists them)")
    print(f"{n}\t{table[n]['file']}\t{','.join(table[n]['shows_in'])}")
EOF
)
[ ${#tasks[@]} -gt 0 ] || exit 2

# Warm: every check and every example built once, as a student's tree is after a first check.
echo "bench_tasks: warming the build (the named checks and the examples) …" >&2
cargo test --quiet --no-run --test tasks 2> /dev/null
cargo build --quiet --examples 2> /dev/null
# … and as task.sh builds them (the dev profile): one untimed check does it.
scripts/task.sh check "$(cut -f1 <<< "${tasks[0]}")" > /dev/null 2>&1 || true

out="$ROOT/target/bench-tasks.txt"
{
  echo "save → verdict of scripts/task.sh check, warm build ($(nproc) cores, $(date -u +%Y-%m-%d))"
  printf '%-28s %-62s %8s  %s\n' "task" "shows in" "seconds" "verdict"
} > "$out"
worst=0
for row in "${tasks[@]}"; do
  IFS=$'\t' read -r name file shows <<< "$row"
  echo "bench_tasks: $name …" >&2
  touch "$file"
  t0=$(date +%s.%N)
  if verdict_text=$(scripts/task.sh check "$name" 2>/dev/null | tail -1); then :; fi
  t1=$(date +%s.%N)
  seconds=$(python3 -c "print(f'{$t1 - $t0:.1f}')")
  case "$verdict_text" in "✔ $name: solved"*) verdict=solved ;; *) verdict="NOT solved: $verdict_text" ;; esac
  printf '%-28s %-62s %8s  %s\n' "$name" "${shows//,/, }" "$seconds" "$verdict" >> "$out"
  worst=$(python3 -c "print(max($worst, $seconds))")
done
echo "slowest: $worst s" >> "$out"
cat "$out"
if [ "$record" = 1 ]; then
  cp "$out" "$ROOT/book/src/task-times.txt"
  echo "bench_tasks: recorded in book/src/task-times.txt" >&2
fi
