#!/usr/bin/env bash
# Checks one exercise's answer against the pinned one, as a student does after writing their own
# version of the function the book names:
#   scripts/answer.sh dijkstra_trace     build and run `cargo run --example dijkstra_trace`, compare
#                                        its output with snapshots/dijkstra_trace.snap
#   scripts/answer.sh dijkstra_trace --show   the same, and each differing line's pinned line too
#   scripts/answer.sh --list             the exercises that have a pinned answer
# The first thing it prints on a wrong answer is the numbered lines that differ, as printed, each
# with where it first differs (after which words); the pinned lines only with --show, so that a
# student hears what is wrong before reading the answer. It never writes a snapshot: the pinned
# answers are the reference, and `git checkout -- src/` (or `git stash`) brings the library's
# own version back.
#   UAS_ANSWER_EXAMPLES=DIR scripts/answer.sh NAME
#                                        runs DIR/NAME, built beforehand, instead of building:
#                                        scripts/transcripts.py checks the stub proof's copy
#                                        (target/stub-proof/tree) this way for the book's pages
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

exercises() {
  for f in examples/*.rs; do
    n="$(basename "$f" .rs)"
    [ -f "snapshots/$n.snap" ] && echo "$n"
  done
}

show=0
case "${2:-}" in
  --show) show=1 ;;
  "") ;;
  *) echo "usage: scripts/answer.sh EXERCISE [--show]" >&2; exit 2 ;;
esac
name="${1:-}"
if [ -z "$name" ] || [ "$name" = "--list" ] || [ "$name" = "-h" ] || [ "$name" = "--help" ]; then
  [ -z "$name" ] && echo "usage: scripts/answer.sh EXERCISE [--show]   (the name the book gives, as in cargo run --example EXERCISE; --show: the pinned lines too)"
  echo "exercises with a pinned answer:"
  exercises | paste -sd' ' | fold -s -w 96 | sed 's/^/  /'
  [ -z "$name" ] && exit 2
  exit 0
fi
if [ ! -f "examples/$name.rs" ] || [ ! -f "snapshots/$name.snap" ]; then
  echo "error: no exercise called '$name' has a pinned answer (no examples/$name.rs with snapshots/$name.snap)" >&2
  echo "exercises:" >&2
  exercises | paste -sd' ' | fold -s -w 96 | sed 's/^/  /' >&2
  exit 2
fi

# Our crate unoptimised: after an edit to one function it rebuilds in about 7 s here (43 s at the
# dev profile's opt-level 1), and every answer is byte-identical at both levels. Dependencies keep
# the dev profile's settings, so nothing but our crate is built twice. The Ziegler-Nichols search
# flies some 200 closed loops (66 s unoptimised, 3 s at opt-level 1): it keeps the dev profile.
opt=0
case "$name" in ziegler_nichols) opt=1 ;; esac
target="${CARGO_TARGET_DIR:-$ROOT/target}"
if [ -n "${UAS_ANSWER_EXAMPLES:-}" ]; then
  program="$UAS_ANSWER_EXAMPLES/$name"
  [ -x "$program" ] || { echo "error: UAS_ANSWER_EXAMPLES: no program $program" >&2; exit 2; }
else
  echo "building $name …" >&2
  if ! CARGO_PROFILE_DEV_OPT_LEVEL=$opt cargo build --quiet --example "$name"; then
    echo "✘ $name: the program does not build (the compiler's messages are above)" >&2
    exit 1
  fi
  program="$target/debug/examples/$name"
fi
figures="$target/figures/answer"
printed="$(mktemp)"
pinned="$(mktemp)"
trap 'rm -f "$printed" "$printed.err" "$printed.diff" "$pinned"' EXIT
# The snapshot body: everything after its three header lines.
tail -n +4 "snapshots/$name.snap" > "$pinned"
status=0
# Its messages are held back and shown after the comparison, so that what differs is read first.
echo "running $name …" >&2
"$program" --figures "$figures" > "$printed" 2> "$printed.err" || status=$?

# A class edition's graded answer holds digests of the key's lines: which line differs, no more.
if sed -n 2p "snapshots/$name.snap" | grep -q '^graded-salt: '; then
  grep -v '^figure written to\|^trace written to' "$printed.err" >&2 || true
  python3 "$ROOT/scripts/class_edition.py" --compare "$name" "$printed" "$status"
  exit $?
fi

# Compare line by line, trailing blank lines ignored; the first differing lines come first, also
# when the program then stopped (a replaced function's incomplete result can stop the figure
# after the answer is printed), so what differs is the first thing read.
differs=0
awk -v limit=12 -v show="$show" -f "$ROOT/scripts/answer_diff.awk" "$pinned" "$printed" > "$printed.diff" || differs=1
# (A program that stopped before printing anything has no answer to compare.)
shown=0
if [ "$differs" -eq 1 ] && { [ "$status" -eq 0 ] || [ -s "$printed" ]; }; then
  shown=1
  echo "✘ $name: the answer differs from the pinned one (snapshots/$name.snap):"
  cat "$printed.diff"
  echo
fi
# The program's own messages, without its "figure written to" lines.
grep -v '^figure written to\|^trace written to' "$printed.err" >&2 || true
rm -f "$printed.diff" "$printed.err"
if [ "$status" -ne 0 ]; then
  if [ "$shown" -eq 1 ]; then
    echo "✘ $name: then the program stopped with exit code $status (its message is above)" >&2
  else
    echo "✘ $name: the program stopped with exit code $status (its message is above); the pinned answer is in snapshots/$name.snap" >&2
  fi
  if [ "$status" -eq 2 ] && [ "$shown" -eq 1 ]; then
    echo "  (2: the program refused what it was about to print or draw; after a replaced function this" >&2
    echo "  follows from the differing lines above, not from the input files)" >&2
  fi
  if [ "$status" -eq 101 ]; then
    echo "  (101 is a panic: if you replaced a function, the printing or the figure found its result" >&2
    echo "  incomplete, e.g. an empty list where the answer has rows; compare with the pinned answer)" >&2
  fi
fi
if [ "$status" -eq 0 ] && [ "$differs" -eq 0 ]; then
  echo "✔ $name: the answer is the pinned one (snapshots/$name.snap)"
  exit 0
fi
if [ "$shown" -eq 1 ]; then
  if [ "$show" -eq 1 ]; then
    echo "The pinned lines are the reference answer. To go back to the library's own version of the"
  else
    echo "scripts/answer.sh $name --show prints the pinned line above each of yours. To go back to the library's own version of the"
  fi
  echo "function you replaced: git checkout -- src/ (or git stash). This command never changes a snapshot."
fi
exit 1
