#!/usr/bin/env bash
# The grader's benchmark (issue 25): the whole synthetic class (tests/class/make_class.py, every
# hostile submission, five graded tasks), graded warm, its time recorded.
#
#   scripts/bench_grading.sh [RECORD]     (default RECORD: target/grade-bench/record.txt)
#
# Warm: a first grading of the class fills the template target folder (the dependencies, built
# once from the class edition's tree); the timed run grades the class again from there, as an
# instructor's second class would. The record gets one line per run: date, commit, submissions,
# seconds, and whether every verdict was the expected one. Exits 1 if a verdict differs or the
# class took 10 minutes or more (the issue's bound).
set -euo pipefail
cd "$(dirname "$0")/.."
record=${1:-target/grade-bench/record.txt}
work=target/grade-bench
rm -rf "$work/class" "$work/out"
mkdir -p "$work" "$(dirname "$record")"
python3 tests/class/make_class.py "$work/class" >&2
# Warm the template (the class edition's tree and its dependencies) with an empty class.
mkdir -p "$work/empty"
python3 scripts/grade.py "$work/class/class.toml" "$work/empty" "$work/warm" 2>&1 | tail -1 >&2
start=$(date +%s.%N)
python3 scripts/grade.py "$work/class/class.toml" "$work/class/submissions" "$work/out" 2> "$work/grade.log" || {
  tail -20 "$work/grade.log" >&2; exit 1; }
end=$(date +%s.%N)
seconds=$(python3 -c "print(f'{$end - $start:.0f}')")
verdicts=$(python3 - "$work/class/expected.json" "$work/out/verdicts.json" <<'EOF'
import json, sys
expected, got = (json.load(open(p)) for p in sys.argv[1:3])
got = {s["id"]: s["tasks"] for s in got["students"]}
bad = [f"{sid}/{n}: {got.get(sid, {}).get(n, {}).get('verdict')} (expected {w['verdict']})"
       for sid, tasks in expected.items() for n, w in tasks.items()
       if not n.startswith("_") and got.get(sid, {}).get(n, {}).get("verdict") != w["verdict"]]
print("all verdicts as expected" if not bad else "DIFFERENT: " + "; ".join(bad))
EOF
)
n=$(find "$work/class/submissions" -mindepth 1 -maxdepth 1 | wc -l)
line="$(date -u +%Y-%m-%dT%H:%M:%SZ) $(git rev-parse --short HEAD) $n submissions, 5 graded tasks, warm: ${seconds} s; $verdicts"
echo "$line" >> "$record"
echo "$line"
grep -q "grade:.*submissions graded" "$work/grade.log" && tail -1 "$work/grade.log"
[[ $verdicts == "all verdicts as expected" ]] && (( ${seconds%.*} < 600 ))
