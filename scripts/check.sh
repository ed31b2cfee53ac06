#!/usr/bin/env bash
# Command 2 of the README: every check, exiting non-zero on any failure. `.ci/run` calls this.
# Installs what it needs into .tools/ on first use (see scripts/setup.sh); later runs reuse it.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
source "$ROOT/scripts/figures.sh"
cd "$ROOT"

start_all=$(date +%s)
# A class edition (scripts/class_edition.py wrote class/edition.toml): a graded task still blank is
# "not started", not a failure; the answer key's own checks (the stub proof, the transcripts, no
# stale snapshot) are the instructor's, run in the instructor's tree.
class_edition=0
[ -f "$ROOT/class/edition.toml" ] && class_edition=1
failures=()
timing=()
# record NAME STATUS SECONDS [NOTE]: a check's result and time among the others (STATUS 0: ok).
record() {
  if [ "$2" = 0 ]; then
    timing+=("ok    ${3}s  $1${4:+ $4}")
  else
    timing+=("FAIL  ${3}s  $1${4:+ $4}")
    failures+=("$1")
  fi
}
# run_check NAME COMMAND...: runs one check, records its time, keeps going on failure.
run_check() {
  local name=$1; shift
  local t0 status=0; t0=$(date +%s)
  step "check: $name"
  "$@" || status=$?
  record "$name" "$status" "$(( $(date +%s) - t0 ))"
}

# background NAME COMMAND...: runs a setup step in the background, its output in
# .tools/setup-NAME.log; wait_background waits for all of them and shows their logs.
bg_jobs=()
background() {
  local name=$1; shift
  ( "$@" ) > "$TOOLS/setup-$name.log" 2>&1 &
  bg_jobs+=("$!:$name")
}
wait_background() {
  local entry pid name failed=0
  for entry in "${bg_jobs[@]}"; do
    pid=${entry%%:*}; name=${entry#*:}
    if wait "$pid"; then
      cat "$TOOLS/setup-$name.log" >&2
    else
      echo "setup failed: $name (.tools/setup-$name.log):" >&2; cat "$TOOLS/setup-$name.log" >&2; failed=1
    fi
  done
  bg_jobs=()
  return $failed
}
# A check that stops early (a failed setup, Ctrl-C) stops the background setup with it.
kill_tree() {
  local p c
  for p in "$@"; do
    for c in $(ps -o pid= --ppid "$p" 2>/dev/null); do kill_tree "$c"; done
    kill "$p" 2>/dev/null || true
  done
}
trap 'for e in "${bg_jobs[@]}"; do kill_tree "${e%%:*}"; done; [ -z "${stub_pid:-}" ] || kill_tree "$stub_pid"' EXIT
trap 'exit 130' INT TERM

step "setting up the tools (first run only: a few minutes)"
SETUP_TIMING_FILE="$TOOLS/setup-timing.txt"
: > "$SETUP_TIMING_FILE"
timed "chromium (apt; skipped when installed)" setup_chromium
# mdbook (a pinned wheel), the node packages and the Python environment are installed in the
# background while the Rust tests build and run: they mostly wait on downloads.
step "installing the book tools and the Python environment in the background (.tools/setup-*.log)"
background book-tools setup_book_tools
background python timed "Python venv (CasADi, pytest)" setup_python
setup_time=$(( $(date +%s) - start_all ))

# 1. The Rust tests: unit tests, the answer key (snapshots, never updated here), examples built
#    and run, property tests, benches run once as tests, doctests. Records which snapshots the
#    tests use. The examples are built once, as the programs a student runs: the tests run those
#    binaries (tests/common's example_binary) and figures.sh draws the book's figures with them.
#    They hold no tests of their own; one that gets a #[test] or #[cfg(test)] is also built and
#    run as a test here.
refs="$ROOT/target/snapshot-references.txt"
rust_tests() {
  mkdir -p "$ROOT/target"; rm -f "$refs"
  local targets=(--lib --bins --tests --benches) f
  for f in $(grep -lE '#\[(cfg\(test\)|test)\]' "$ROOT"/examples/*.rs || true); do
    targets+=(--example "$(basename "$f" .rs)")
  done
  cargo build --examples || return 1
  # Every example is now built: its tests need not ask cargo again (UAS_EXAMPLES_BUILT, read by
  # tests/common's example_binary), here only: the stub proof's copy builds its own.
  if [ "$class_edition" = 1 ]; then
    # Every test that fails must wait for a graded task still blank, or need the key's text.
    local log="$ROOT/target/class-edition-tests.log"
    { env -u INSTA_FORCE_PASS CI=true INSTA_UPDATE=no INSTA_SNAPSHOT_REFERENCES_FILE="$refs" UAS_EXAMPLES_BUILT=1 \
        cargo test "${targets[@]}" --no-fail-fast 2>&1
      CI=true INSTA_UPDATE=no cargo test --doc --no-fail-fast 2>&1; } | tee "$log"
    python3 "$ROOT/scripts/class_edition.py" --triage "$log"
    return
  fi
  env -u INSTA_FORCE_PASS CI=true INSTA_UPDATE=no INSTA_SNAPSHOT_REFERENCES_FILE="$refs" UAS_EXAMPLES_BUILT=1 \
    cargo test "${targets[@]}" --no-fail-fast && \
  CI=true INSTA_UPDATE=no cargo test --doc
}
run_check "cargo test (snapshots, examples, properties)" rust_tests

# 1a. The `crazyflie` example (Bitcraze's radio library, behind the feature of that name) is
#     built and linked, so CI builds the feature. It has no snapshot and draws no figure. Built
#     with the unoptimised profile `feature-build` (Cargo.toml), about 3 minutes from cold, in a
#     target folder of its own. (Built in the background beside the later checks, it slowed
#     them as much as it saved: they keep both cores busy too.)
feature_build() {
  CARGO_TARGET_DIR="$ROOT/target/feature-build" \
    cargo build --profile feature-build --example crazyflie --features crazyflie
}
run_check "the crazyflie feature builds (cargo build --features crazyflie)" feature_build

# 1b. The stub proof: a trivial stub (empty trace, zeros, no runs) of every exercise function
#     fails its answer check (scripts/stub_proof.sh, the table tests/stubs/stubs.toml). Builds a
#     copy of the crate with the stubs behind a switch once, in the feature build's target folder
#     and with its feature, so that every dependency built by the step above is reused (about
#     1.5 min right after it, about 1 min warm, here). It runs in the background beside checks
#     2-5, which are mostly single-threaded Python (a cold run took 912 s with it in the
#     foreground); its result is recorded before the browser check.
#     Then, from the same build, the transcripts the book's pages include (snapshots/flows/*.txt:
#     scripts/answer.sh on a stub and on a wrong version of three exercises, and an instructor's
#     data change with the diff of its answers) are made again and must equal the committed ones
#     (scripts/transcripts.py --check: about a second).
stub_log="$ROOT/target/stub-proof.log"
flows_log="$ROOT/target/transcripts.log"
mkdir -p "$ROOT/target"
rm -f "$ROOT/target/stub-proof.rc" "$ROOT/target/stub-proof.end"
stub_t0=$(date +%s)
if [ "$class_edition" = 1 ]; then
  # In a class edition the stub proof would find the graded tasks blank: it proves the key's
  # teeth, in the instructor's tree. It and the transcripts are not run here.
  echo 0 > "$ROOT/target/stub-proof.rc"; date +%s > "$ROOT/target/stub-proof.end"
  echo "class edition: the stub proof is the instructor's check (run in the instructor's tree), not run here" > "$stub_log"
  echo "class edition: the transcripts are the instructor's check, not run here" > "$flows_log"
  ( true ) &
  stub_pid=$!
else
step "check: a stub of every exercise function fails its answer check, then the pages' transcripts (in the background: $stub_log, $flows_log)"
(
  rc=0
  "$ROOT/scripts/stub_proof.sh" > "$stub_log" 2>&1 || rc=$?
  echo "$rc" > "$ROOT/target/stub-proof.rc"; date +%s > "$ROOT/target/stub-proof.end"
  python3 "$ROOT/scripts/transcripts.py" --check > "$flows_log" 2>&1
) &
stub_pid=$!
fi

t_wait=$(date +%s)
if [ ${#bg_jobs[@]} -gt 0 ]; then step "waiting for the background setup"; fi
wait_background || { echo "setting up the tools failed: no further check can run" >&2; exit 1; }
waited=$(( $(date +%s) - t_wait ))

# 2. Every file in snapshots/ is used by a test: a stale answer is not left for the book to show.
stale_snapshots() {
  if [ "$class_edition" = 1 ]; then
    # A test that waits for a graded task never reaches its pin: the instructor's tree checks this.
    echo "class edition: the stale-snapshot check is the instructor's, not run here"; return 0
  fi
  [ -f "$refs" ] || { echo "no snapshot references recorded (did the tests run?)"; return 1; }
  local bad=0 f
  for f in "$ROOT"/snapshots/*.snap; do
    grep -qxF "$f" "$refs" || { echo "stale snapshot, used by no test: ${f#$ROOT/}"; bad=1; }
  done
  return $bad
}
run_check "no stale snapshots" stale_snapshots

# 2a. Each text answer and its JSON view agree: every decimal NAME.snap prints is a number of
#     NAME.json.snap at the text's precision (or, for an angle, in degrees), so what the book shows
#     cannot drift from the JSON the CasADi checks cross-check (tests/book/check_snapshot_agreement.py;
#     its own tests, a changed number caught, run with the book checkers' below).
snapshot_agreement() {
  "$TOOLS/venv/bin/python" "$ROOT/tests/book/check_snapshot_agreement.py" "$ROOT/snapshots"
}
run_check "text and JSON snapshots agree" snapshot_agreement

# 3. The independent CasADi cross-checks (a missing CasADi is an import error: a failure).
casadi_checks() {
  (cd "$ROOT/tests/casadi" && "$TOOLS/venv/bin/python" -m pytest -q -p no:cacheprovider)
}
run_check "CasADi cross-checks" casadi_checks

# 4. Every example is shown in the book (a `cargo run --example NAME` line or an include of its
#    source; its name elsewhere, in a figure's file name, is not enough), and every example the
#    book tells readers to run exists (tests/book/check_examples.py).
examples_in_book() {
  "$TOOLS/venv/bin/python" "$ROOT/tests/book/check_examples.py" "$ROOT/examples" "$ROOT/book/src"
}
run_check "examples and book agree" examples_in_book

# 4a. Every page is in the table of contents: mdbook builds only what SUMMARY.md lists, so a page
#     without its line would never reach a reader while every other check passes.
pages_in_summary() {
  local bad=0 page rel
  while IFS= read -r page; do
    rel=${page#$ROOT/book/src/}
    [ "$rel" = "SUMMARY.md" ] && continue
    grep -qF "($rel)" "$ROOT/book/src/SUMMARY.md" || { echo "book/src/$rel is not in book/src/SUMMARY.md, so the book never shows it"; bad=1; }
  done < <(find "$ROOT/book/src" -name '*.md' -not -path '*/katex/*' | sort)
  return $bad
}
run_check "every page is in SUMMARY.md" pages_in_summary

# 4a. The exercise table (exercises.toml) agrees with what it names: each task's function is
#     found once in its chapter's file with its **Task** doc paragraph, its named checks are a
#     module of tests/tasks/CHAPTER.rs, it shows in exercises that have pinned answers, and its
#     page's "Your turn" box poses it with the table's hint; no page poses a task the table lacks
#     (scripts/task.py --check-table). The stub proof shows each task's stub failing its checks.
task_table() {
  python3 "$ROOT/scripts/task.py" --self-test && python3 "$ROOT/scripts/task.py" --check-table
}
run_check "the exercise table agrees with the code, the named checks and the pages" task_table

# 4a. The book's own checkers and preprocessor pass their tests (tests/book/test_*.py): a number
#     by hand, a broken link, a broken #anchor and bad TeX must each be caught.
book_checkers() {
  (cd "$ROOT/tests/book" && "$TOOLS/venv/bin/python" -m pytest -q -p no:cacheprovider)
}
run_check "the book checkers' own tests (numbers, links, math)" book_checkers

# 4c. Teaching a class (issue 25): a class edition made from this tree holds no graded answer and
#     its digests tell the key from a wrong line (tests/class_edition); the class report escapes
#     what students wrote and counts right (tests/class_report); a reduced hostile class (a
#     stub, a mistake, no build, a loop, 50 GB, the key read, writes outside, sockets, a test
#     edited, 2 GB of output, a traversal, a patch: tests/class/make_class.py) is graded in the
#     sandbox and every verdict is the expected one, the key untouched (tests/class, about 2-3
#     minutes). In an edition these are the instructor's checks.
class_checks() {
  if [ "$class_edition" = 1 ]; then
    echo "class edition: making editions and class reports is the instructor's check, not run here"; return 0
  fi
  (cd "$ROOT" && "$TOOLS/venv/bin/python" -m pytest -q -p no:cacheprovider tests/class_edition tests/class_report tests/class)
}
run_check "a class edition holds no graded answer; the class report's tests" class_checks

# 4b. No number by hand: every decimal and every count a page states in prose is a {{#value}}
#     reference into a pinned snapshot (book/values.mjs fills it in at build time), or is declared
#     as a quote of the report or an input constant; every {{#value}} resolves
#     (tests/book/check_numbers.py).
numbers_in_book() {
  "$TOOLS/venv/bin/python" "$ROOT/tests/book/check_numbers.py" "$ROOT/book/src" "$ROOT/snapshots"
}
run_check "no number by hand in the book" numbers_in_book

# 5. The book builds clean: no ERROR or WARN line (a formula KaTeX cannot parse fails the build:
#    book/katex.mjs), no empty code block, no include-anchor comment shown, and every link and
#    #anchor of the built HTML resolves inside the book (tests/book/check_links.py).
book_build() {
  render_figures || return 1
  local log="$ROOT/target/mdbook-build.log"
  rm -rf "$ROOT/book/book"
  mdbook build "$ROOT/book" > "$log" 2>&1 || { cat "$log"; return 1; }
  local bad
  bad=$(grep -E 'ERROR|WARN' "$log" || true)
  if [ -n "$bad" ]; then echo "mdbook reported problems:"; echo "$bad"; return 1; fi
  # An include with a misspelled anchor leaves an empty code block and no message.
  local empty
  empty=$(grep -lE '<code[^>]*>\s*</code>' -r "$ROOT/book/book/html" --include='*.html' || true)
  if [ -n "$empty" ]; then echo "empty code blocks in: $empty"; return 1; fi
  # A whole-file include shows the file's ANCHOR comment lines; an anchored include drops them.
  # Console blocks are exempt: a transcript's `git diff src/` (snapshots/flows/) shows the anchor
  # comments of src/ as they are.
  local anchors
  anchors=$(find "$ROOT/book/book/html" -name '*.html' -exec perl -0777 -ne \
    's#<code class="language-console[^"]*">.*?</code>##gs; print "$ARGV\n" if /ANCHOR(_END)?:/' {} + || true)
  if [ -n "$anchors" ]; then echo "include anchor comments shown in: $anchors (include by anchor instead)"; return 1; fi
  "$TOOLS/venv/bin/python" "$ROOT/tests/book/check_links.py" "$ROOT/book/book/html"
}
run_check "book builds without errors, warnings, broken links or empty code" book_build

# 1b, waited for: the stub proof's output and the transcripts', and their results among the others.
step "waiting for the stub proof and the transcripts"
flows_status=0
wait "$stub_pid" || flows_status=$?
stub_status=$(cat "$ROOT/target/stub-proof.rc" 2>/dev/null || echo 1)
stub_t1=$(cat "$ROOT/target/stub-proof.end" 2>/dev/null || date +%s)
cat "$stub_log"
record "a stub of every exercise function and task fails its answer check" "$stub_status" \
  "$(( stub_t1 - stub_t0 ))" "(in the background)"
cat "$flows_log"
record "the pages' transcripts are what the programs print (snapshots/flows/)" "$flows_status" \
  "$(( $(date +%s) - stub_t1 ))" "(in the background)"

# 6. Every page in headless Chromium, from disk: math rendered with KaTeX's fonts, every image
#    loaded, no request off the machine, no page error. Screenshots in book/book/screenshots/.
browser_check() {
  [ -f "$ROOT/book/book/html/index.html" ] || { echo "the book was not built"; return 1; }
  node "$ROOT/tests/browser/self_test.mjs" && \
  node "$ROOT/tests/browser/check.mjs" "$ROOT/book/book/html" "$ROOT/book/book/screenshots"
}
run_check "every page in headless Chromium" browser_check

# 6a. The class report of the fixture class (tests/class_report/verdicts.json), opened from disk in
#     headless Chromium: no request, no script, no broken link; screenshots in target/class-report/.
class_report_browser() {
  [ "$class_edition" = 0 ] || { echo "class edition: the class report is the instructor's, not checked here"; return 0; }
  local out="$ROOT/target/class-report"
  rm -rf "$out" && \
  "$TOOLS/venv/bin/python" "$ROOT/scripts/class_report.py" "$out" --verdicts "$ROOT/tests/class_report/verdicts.json" && \
  node "$ROOT/tests/browser/class_report.mjs" "$out" "$out/screenshots"
}
run_check "the class report in headless Chromium" class_report_browser


echo
echo "Summary ($(( $(date +%s) - start_all ))s in all; setup: ${setup_time}s before the Rust tests," \
  "the rest in the background during them, then ${waited}s waited for it):"
while read -r line; do echo "  $line"; done < "$SETUP_TIMING_FILE"
printf '  %s\n' "${timing[@]}"
passed=$(( ${#timing[@]} - ${#failures[@]} ))
echo "checks: ${passed} passed, ${#failures[@]} failed"
[ ${#failures[@]} -eq 0 ]
