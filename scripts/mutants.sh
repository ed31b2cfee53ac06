#!/usr/bin/env bash
# Mutation testing of the exercise table's tasks (issue 31): does a task's own check, what a
# student runs, catch a plausible mistake in its function?
#   scripts/mutants.sh task NAME         every mutant cargo-mutants makes of task NAME's function
#                                        (file and function from exercises.toml), each tested by
#                                        the task's check alone, `cargo test --test tasks NAME::`
#   scripts/mutants.sh chapter CHAPTER   the same for every task of the chapter, then one line per
#                                        task: caught / missed / unviable / timeout
# Further arguments go to cargo-mutants, e.g. --baseline=skip (the checks are known to pass: saves
# one build per task), --iterate (skip the mutants the last run caught: a quick re-run after
# adding a check) or -v (list the caught mutants too).
# A missed mutant is a mistake the check lets through: add the check a teacher would write for
# it (tests/tasks/CHAPTER.rs), or, if it cannot change behaviour, exclude it in
# .cargo/mutants.toml with a one-line reason. Exit status 0 when no task has a missed mutant or
# a timeout, 1 otherwise, 2 on a usage error.
#
# Time (measured on 2 shared cores): a baseline build and test (40 s to 2 min), then per mutant
# an incremental rebuild of the library and the tasks test binary plus the check, 5-40 s, about
# 18 s on average; each mutant's check may take 60 s at most. A task has 1 to ~50 mutants: the
# Control chapter's five took 14, 14, 4, 0.1 and 7 min (about 40 min with --baseline=skip). The
# first use also installs cargo-mutants (about 2.5 min) and builds the dependencies into the
# run's own target dir (a few minutes; reused afterwards).
#
# Where: cargo-mutants 27.1.0 in .tools/cargo-mutants; the builds in .tools/mutants/target (or
# $MUTANTS_TARGET_DIR), never target/; the reports in .tools/mutants/out/NAME/mutants.out
# (missed.txt, caught.txt, unviable.txt, timeout.txt, outcomes.json). cargo-mutants copies the
# tree without target/, .tools/ or other git-ignored files, and never mutates the tree itself.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VERSION=27.1.0
CM="$ROOT/.tools/cargo-mutants/bin/cargo-mutants"
TARGET="${MUTANTS_TARGET_DIR:-$ROOT/.tools/mutants/target}"
OUT="$ROOT/.tools/mutants/out"

usage() { sed -n '4,11p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

if ! "$CM" mutants --version 2>/dev/null | grep -qx "cargo-mutants $VERSION"; then
  echo "installing cargo-mutants $VERSION into .tools/cargo-mutants (once, about 2.5 min) …" >&2
  cargo install --locked --version "$VERSION" cargo-mutants --root "$ROOT/.tools/cargo-mutants"
fi

# The rows of exercises.toml: "NAME FILE FUNCTION" for task NAME, or for every task of CHAPTER.
rows() {
  python3 - "$ROOT/exercises.toml" "$1" "$2" <<'EOF'
import sys, tomllib
table, kind, key = sys.argv[1], sys.argv[2], sys.argv[3]
tasks = tomllib.load(open(table, "rb"))["task"]
rows = [t for t in tasks if t[{"task": "name", "chapter": "chapter"}[kind]] == key]
if not rows:
    sys.exit(f"exercises.toml has no {kind} {key!r}")
for t in rows:
    print(t["name"], t["file"], t["function"])
EOF
}

# One line for task NAME from its outcomes.json; fails if a mutant was missed or timed out.
summary() {
  python3 - "$OUT/$1/mutants.out/outcomes.json" "$1" <<'EOF'
import json, sys
o = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<24} {o['caught']:>3} caught  {o['missed']:>3} missed  "
      f"{o['unviable']:>3} unviable  {o['timeout']:>3} timeout  (of {o['total_mutants']})")
sys.exit(1 if o["missed"] or o["timeout"] else 0)
EOF
}

# cargo-mutants over one function, its task's check as the test command.
run_task() {
  local name=$1 file=$2 function=$3
  shift 3
  echo "== $name: $function in $file, tested by \`cargo test --test tasks $name::\`" >&2
  mkdir -p "$OUT/$name"
  # Mutant names read "replace [Type::]FUNCTION -> T with …" or "… in [Type::]FUNCTION".
  local status=0
  (cd "$ROOT" && CARGO_TARGET_DIR="$TARGET" "$CM" mutants \
      --file "$file" --re "(^|[ :])${function}( -> | with |\$)" \
      --jobs 1 --timeout 60 --build-timeout 900 \
      --gitignore true --copy-vcs false \
      --colors never --output "$OUT/$name" "$@" \
      --cargo-arg=--test=tasks -- "$name::") || status=$?
  # 0: all caught or unviable; 2: missed; 3: timeouts; anything else: the run itself failed.
  case $status in 0 | 2 | 3) ;; *) echo "$name: cargo-mutants failed (exit $status)" >&2; return 1 ;; esac
}

[ $# -ge 2 ] || usage
case $1 in task | chapter) ;; *) usage ;; esac
list=$(rows "$1" "$2")
shift 2
failed=0
declare -A ran
while read -r name file function; do
  ran[$name]=ok
  run_task "$name" "$file" "$function" "$@" </dev/null || { ran[$name]=failed; failed=1; }
done <<<"$list"
echo "mutants of the tasks' functions, each tested by its task's check (reports: .tools/mutants/out/NAME/mutants.out):"
while read -r name _; do
  if [ "${ran[$name]}" = failed ]; then
    echo "$name: cargo-mutants failed, see .tools/mutants/out/$name/mutants.out/debug.log"
  elif [ -f "$OUT/$name/mutants.out/outcomes.json" ]; then
    summary "$name" || failed=1
  else # cargo-mutants writes no outcomes when nothing is left to test (all excluded, or --iterate)
    echo "$name: no mutant left to test"
  fi
done <<<"$list"
exit $failed
