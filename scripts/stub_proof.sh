#!/usr/bin/env bash
# The stub proof: a trivial stub of every exercise function fails its answer check.
#   scripts/stub_proof.sh
#   scripts/stub_proof.sh --build-only   only steps 1-3: the copy and its build, for
#                                        scripts/transcripts.py (scripts/regenerate.sh uses it)
# For each exercise of `scripts/answer.sh --list`, tests/stubs/stubs.toml names the one library
# function its book page names (the example and the snapshot test go through it) and a trivial
# stub of it: an empty trace, zero coefficients, an empty result list, `Ok` of a study with no
# runs. In a copy of the crate (target/stub-proof/tree/, never src/) each function gets, at the
# top of its body, a switch `if UAS_STUB == "EXERCISE" { return STUB; }`
# (scripts/stub_proof.py; a function not found exactly once stops the proof). The copy's
# examples are built once, then every exercise runs
#   - with UAS_STUB=NAME: its output must differ from snapshots/NAME.snap (or the program must
#     stop with a non-zero exit code), i.e. scripts/answer.sh NAME would say ✘;
#   - without it: its output must equal the snapshot (the copy is faithful; the switch is the
#     only difference), except for the rows marked slow, which are said to be skipped.
# The table's [[wrong]] rows put a second switch, UAS_WRONG=NAME, into the same copy: a plausible
# mistake, which scripts/transcripts.py runs through scripts/answer.sh for the book's pages.
# The tasks of the exercise table (exercises.toml) get a switch too, UAS_STUB=TASK returning the
# task's stub: with it, the task's named checks (tests/tasks.rs, built in the copy) must fail and
# every exercise the task shows in must differ from its pinned answer; without it, every named
# check must pass.
# After a successful build, target/stub-proof/source.stamp records what the copy was made from.
# Exits 1 if a stub passes, an unswitched run fails, or an exercise has no row in the table.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
t_start=$(date +%s)
build_only=0
case "${1:-}" in
  --build-only) build_only=1 ;;
  "") ;;
  *) echo "usage: scripts/stub_proof.sh [--build-only]" >&2; exit 2 ;;
esac

# Plain python3 (3.11, for tomllib; the standard library only): check.sh runs this while its
# virtual environment may still be installing in the background.
python=python3
"$python" "$ROOT/scripts/stub_proof.py" --self-test
work="$ROOT/target/stub-proof"
tree="$work/tree"
out="$work/out"
table="$ROOT/tests/stubs/stubs.toml"

# 1. A fresh copy of what the examples build from, and its stamp.
rm -rf "$tree" "$out" "$work/source.stamp"
mkdir -p "$tree" "$out"
stamp=$("$python" "$ROOT/scripts/stub_proof.py" --stamp "$ROOT")
cp -r Cargo.toml Cargo.lock src examples benches snapshots "$tree"/
mkdir -p "$tree/tests" && cp -r tests/tasks.rs tests/tasks "$tree/tests/"
[ -f rustfmt.toml ] && cp rustfmt.toml "$tree"/

# 2. The switches, in the copy only; every exercise must have its row.
mapfile -t exercises < <(scripts/answer.sh --list | tail -n +2 | tr ' ' '\n' | sed '/^$/d')
[ ${#exercises[@]} -gt 0 ] || { echo "stub proof: scripts/answer.sh --list lists no exercise" >&2; exit 1; }
rows="$work/rows.tsv"
task_rows="$work/task-rows.tsv"
"$python" "$ROOT/scripts/stub_proof.py" --tasks "$ROOT/exercises.toml" "$task_rows" "$table" "$tree" "${exercises[@]}" > "$rows"

# 3. One build of every exercise's example of the copy, unoptimised, in the target folder of
#    check.sh's feature build and with that feature (it adds only the radio library's
#    dependencies, for the crazyflie example, which is not built here; no code of src/ depends
#    on it): the dependency graph is the one that build made, so every dependency is reused
#    (without the feature, the changed feature sets rebuild most of them: 215 s against 59 s
#    here). The copy's package lives at another path: its artifacts never replace the crate's.
target="$ROOT/target/feature-build"
examples=()
for e in "${exercises[@]}"; do examples+=(--example "$e"); done
t_build=$(date +%s)
if ! (cd "$tree" && CARGO_TARGET_DIR="$target" cargo build --quiet --profile feature-build --features crazyflie "${examples[@]}"); then
  echo "stub proof: the copy with the stubs does not build (a stub of tests/stubs/stubs.toml no longer fits its function's type?)" >&2
  exit 1
fi
# The tasks' named checks, from the same build (the examples built every dependency they need).
tasks_bin=$(cd "$tree" && CARGO_TARGET_DIR="$target" cargo test --quiet --no-run --profile feature-build \
  --features crazyflie --test tasks --message-format=json 2> "$work/tasks-build.err" |
  "$python" -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "tasks":
        print(m["executable"])') || true
if [ -z "$tasks_bin" ]; then
  echo "stub proof: the copy's task checks (tests/tasks.rs) do not build (a task's stub no longer fits its function's type?):" >&2
  cat "$work/tasks-build.err" >&2
  exit 1
fi
build_time=$(( $(date +%s) - t_build ))
bin="$target/feature-build/examples"
echo "$stamp" > "$work/source.stamp"
if [ "$build_only" = 1 ]; then
  echo "stub proof: the copy with the switches is built (${build_time}s): $bin"
  exit 0
fi

# Equal as scripts/answer.sh compares: line by line, trailing blank lines ignored.
same() {
  awk -v limit=0 -f "$ROOT/scripts/answer_diff.awk" "$1" "$2"
}

# The first line of a program's message (a panic: where, and what), shortened.
first_message() {
  awk '/^figure written to|^trace written to|^[ \t]*$/ { next }
       /panicked at/ { sub(/^thread .* panicked at /, "panic at "); p = $0; getline; print p " " $0; exit }
       { print; exit }' "$1" | cut -c1-100
}

# run NAME STUB: runs the exercise (STUB empty: unswitched) into $out/NAME[.stub].{out,err,rc}.
run() {
  local name=$1 stub=$2 base="$out/$1"
  [ -n "$stub" ] && base="$base.stub"
  local rc=0
  env ${stub:+UAS_STUB="$stub"} "$bin/$name" --figures "$out/figures-$name${stub:+-stub}" \
    > "$base.out" 2> "$base.err" < /dev/null || rc=$?
  echo "$rc" > "$base.rc"
}

# 4. Every run, two at a time (the machine's cores), then the verdicts in the table's order.
t_runs=$(date +%s)
jobs_list=()
while IFS=$'\t' read -r name entry slow; do
  jobs_list+=("$name $name")
  [ "$slow" = 1 ] || jobs_list+=("$name -")
done < "$rows"
# A task's stub, in every exercise it shows in: into $out/EXERCISE.task-TASK.{out,rc}.
while IFS=$'\t' read -r task shows; do
  for e in ${shows//,/ }; do jobs_list+=("$e task:$task"); done
done < "$task_rows"
run_task_stub() {
  local name=$1 task=$2 base="$out/$1.task-$2" rc=0
  UAS_STUB="$task" "$bin/$name" --figures "$out/figures-$name-$task" > "$base.out" 2> "$base.err" < /dev/null || rc=$?
  echo "$rc" > "$base.rc"
}
export -f run run_task_stub
export bin out
printf '%s\n' "${jobs_list[@]}" | xargs -P "$(nproc 2>/dev/null || echo 2)" -L 1 \
  bash -c 'case "$1" in task:*) run_task_stub "$0" "${1#task:}" ;; *) run "$0" "$( [ "$1" = - ] || echo "$1" )" ;; esac'
runs_time=$(( $(date +%s) - t_runs ))

failed=0; proved=0; total=0; skipped=()
while IFS=$'\t' read -r name entry slow; do
  total=$((total + 1))
  pinned="$out/$name.pinned"
  tail -n +4 "snapshots/$name.snap" > "$pinned"
  rc=$(cat "$out/$name.stub.rc")
  # As scripts/answer.sh reads it: printed lines that differ come first, then how it stopped.
  why=""
  verdict=fail
  if [ "$rc" -eq 0 ] || [ -s "$out/$name.stub.out" ]; then
    if same "$pinned" "$out/$name.stub.out"; then
      [ "$rc" -eq 0 ] && verdict=pass
    else
      line=$({ diff "$pinned" "$out/$name.stub.out" || true; } | grep -m1 -oE '^[0-9]+' || echo "?")
      why="its output differs from snapshots/$name.snap (from line $line)"
    fi
  fi
  if [ "$rc" -ne 0 ]; then
    why="${why:+$why, then }the program stops with exit code $rc: $(first_message "$out/$name.stub.err")"
  fi
  if [ "$verdict" = pass ]; then
    echo "stub of $name ($entry): PASSES its answer check ✘ — the check cannot tell this stub from the answer"
    failed=1
    continue
  fi
  if [ "$slow" = 1 ]; then
    skipped+=("$name")
    echo "stub of $name ($entry): fails its answer check ✔ ($why; unswitched run skipped: slow)"
  else
    rc=$(cat "$out/$name.rc")
    if [ "$rc" -ne 0 ] || ! same "$pinned" "$out/$name.out"; then
      echo "stub of $name ($entry): the unswitched copy does not give the pinned answer ✘ (exit code $rc; $out/$name.out) — the copy is not faithful"
      failed=1
      continue
    fi
    echo "stub of $name ($entry): fails its answer check ✔ ($why; unswitched: the pinned answer)"
  fi
  proved=$((proved + 1))
done < "$rows"

# The tasks: the library's version passes every named check; each stub fails its own and
# changes every answer it shows in.
task_total=0; task_proved=0
if ! "$tasks_bin" --test-threads=2 > "$out/tasks.out" 2>&1; then
  echo "task checks: the library's own functions fail a named check ✘ (tests/tasks.rs):"
  grep -E '^test .* FAILED$' "$out/tasks.out" || tail -20 "$out/tasks.out"
  failed=1
fi
while IFS=$'\t' read -r task shows; do
  task_total=$((task_total + 1))
  ok=1; why=()
  rc=0; UAS_STUB="$task" "$tasks_bin" "::$task::" --test-threads=2 > "$out/task-$task.out" 2>&1 || rc=$?
  n=$(grep -cE '^test .* FAILED$' "$out/task-$task.out" || true)
  if [ "$rc" -eq 0 ]; then ok=0; why+=("PASSES its named checks"); else why+=("fails $n named checks"); fi
  for e in ${shows//,/ }; do
    tail -n +4 "snapshots/$e.snap" > "$out/$e.pinned"
    if [ "$(cat "$out/$e.task-$task.rc")" -eq 0 ] && same "$out/$e.pinned" "$out/$e.task-$task.out"; then
      ok=0; why+=("gives $e's pinned answer")
    else
      why+=("changes $e")
    fi
  done
  if [ "$ok" = 1 ]; then
    task_proved=$((task_proved + 1))
    echo "stub of task $task: $(IFS=";"; echo "${why[*]}" | sed "s/;/, /g") ✔"
  else
    echo "stub of task $task: $(IFS=";"; echo "${why[*]}" | sed "s/;/, /g") ✘ — the task's checks cannot tell this stub from the answer"
    failed=1
  fi
done < "$task_rows"

echo
echo "stub proof: $task_proved of $task_total task stubs fail their named checks and change their answers"
echo "stub proof: $proved of $total stubs fail their answer check" \
  "(build ${build_time}s, runs ${runs_time}s, $(( $(date +%s) - t_start ))s in all)"
[ ${#skipped[@]} -eq 0 ] || echo "  unswitched runs skipped as slow (table's slow = true): ${skipped[*]}"
[ "$failed" -eq 0 ] && [ "$proved" -eq "$total" ] && [ "$task_proved" -eq "$task_total" ]
