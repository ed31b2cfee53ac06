#!/usr/bin/env bash
# The student's commands for the tasks a page poses (the exercise table exercises.toml):
#   scripts/task.sh list | start NAME | check NAME [--show] | status | watch NAME | reset NAME
# What each does: scripts/task.py. `watch` needs a file watcher (watchdog, pinned in
# tools/task-requirements.txt), installed here into .tools/task-venv on first use.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$ROOT/.tools/task-venv"
req="$ROOT/tools/task-requirements.txt"
if ! cmp -s "$req" "$venv/requirements.installed" 2>/dev/null; then
  echo "installing the task tool's file watcher into .tools/task-venv (once) …" >&2
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check --require-hashes -r "$req"
  cp "$req" "$venv/requirements.installed"
fi
exec "$venv/bin/python" "$ROOT/scripts/task.py" "$@"
