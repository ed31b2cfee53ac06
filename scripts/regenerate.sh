#!/usr/bin/env bash
# For instructors (maintaining it): after changing exercise data (examples/data/) or code, write the new answers
# into snapshots/ and the new figures into book/src/figures/, then check that everything agrees.
# Needs nothing beyond the README's commands (no cargo-insta). Also rewrites the transcripts the
# pages include (snapshots/flows/, scripts/transcripts.py). Review what changed with
#   git diff snapshots/          (the answers and the transcripts, like code)
# and undo all of it with
#   git checkout -- snapshots/
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
source "$ROOT/scripts/figures.sh"
cd "$ROOT"

step "writing the new answers into snapshots/ (every answer test, run with INSTA_UPDATE=always)"
# INSTA_FORCE_PASS: a changed answer is written, not reported as a failure, so that every test
# runs and writes its answer in this one pass. The tests that are not snapshots still fail here
# if the code is broken.
# Its failures are not reported: some tests compare with answers being rewritten in the same
# pass; the second pass below is the one that counts (its log: target/regenerate-write.log).
mkdir -p target
INSTA_UPDATE=always INSTA_FORCE_PASS=1 cargo test --quiet --all-targets --no-fail-fast > target/regenerate-write.log 2>&1 || true

step "checking that every test passes with the new answers"
set +e
CI=true INSTA_UPDATE=no cargo test --quiet --all-targets --no-fail-fast 2>&1 | grep -vE '^(running [0-9]+ tests?|test result: ok\..*|)$'
status=${PIPESTATUS[0]}
set -e
# The figures and transcripts are written whatever that pass says: they come from the examples,
# not from the tests, and a test that checks the report's values fails on data changed on purpose.

render_figures
# The pages' transcripts (snapshots/flows/) show answers too: a student's check of three
# exercises and an instructor's data change. Made from the stub proof's copy of the crate,
# built again here (about a minute; the first time, with its dependencies, a few).
step "rewriting the pages' transcripts in snapshots/flows/ (scripts/transcripts.py)"
scripts/stub_proof.sh --build-only
python3 scripts/transcripts.py --write
step "what changed"
git status --short -- snapshots/ examples/data/ || true
cat <<'MSG'

Review every changed answer with `git diff snapshots/` (the book shows these files as they are),
then commit them with your change. To undo: `git checkout -- snapshots/`.
MSG
if [ "$status" != 0 ]; then
  echo
  echo "✘ Some tests fail with the new answers (listed above, before the figures). A test that states a"
  echo "value of the report by hand fails when the data no longer gives it, and says so: update or"
  echo "delete that test, or keep the data if that is the point. Undo everything with: git checkout -- snapshots/"
  exit "$status"
fi
