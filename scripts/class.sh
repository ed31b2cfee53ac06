#!/usr/bin/env bash
# The instructor's commands for a class (book: For instructors, "Teaching a class"):
#   scripts/class.sh edition CLASS.toml OUT        the students' repository: the graded tasks blank,
#                                                  their answers as digests (scripts/class_edition.py)
#   scripts/class.sh grade CLASS.toml SUBS REPORT  every submission in SUBS (a repository, a
#                                                  tarball or a patch each) graded against this
#                                                  tree's key in a sandbox (scripts/grade.py), then
#                                                  REPORT/index.html, a page per student and
#                                                  REPORT/grades.csv (scripts/class_report.py)
# CLASS.toml: copy class.example.toml. Both run from the instructor's tree, never from an edition.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[ $# -ge 1 ] || usage
if [ -f "$ROOT/class/edition.toml" ]; then
  echo "error: this is a class edition ($ROOT/class/edition.toml): make editions and grade from the instructor's tree, which holds the key" >&2
  exit 2
fi
command=$1; shift
case "$command" in
  edition)
    [ $# -eq 2 ] || usage
    exec python3 "$ROOT/scripts/class_edition.py" "$1" "$2" ;;
  grade)
    [ $# -eq 3 ] || usage
    python3 "$ROOT/scripts/grade.py" "$1" "$2" "$3"
    # The report's template library is in the project's Python environment (scripts/setup.sh).
    python="$ROOT/.tools/venv/bin/python"
    [ -x "$python" ] || { source "$ROOT/scripts/setup.sh"; setup_python; }
    "$python" "$ROOT/scripts/class_report.py" "$3"
    echo "the class report: $3/index.html (open it in a browser), the gradebook: $3/grades.csv" ;;
  *) usage ;;
esac
