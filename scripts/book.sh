#!/usr/bin/env bash
# Command 1 of the README: install the pinned book tools (once, into .tools/), render the
# figures, build the book and serve it on localhost.
#   scripts/book.sh              build and serve on http://127.0.0.1:3000 (PORT=… to change)
#   scripts/book.sh --build-only build into book/book/html and stop
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
source "$ROOT/scripts/figures.sh"

setup_book_tools
render_figures
step "building the book"
mdbook build "$ROOT/book"
html="$ROOT/book/book/html"
if [ "${1:-}" = "--build-only" ]; then
  echo "The book is built: open file://$html/index.html"
  exit 0
fi
port="${PORT:-3000}"
step "serving the book: open http://127.0.0.1:$port/ in a browser (Ctrl-C stops)"
echo "Book: http://127.0.0.1:$port/  (offline copy: file://$html/index.html)"
exec mdbook serve "$ROOT/book" --hostname 127.0.0.1 --port "$port"
