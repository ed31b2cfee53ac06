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
# The figures follow the answers while the book is served: mdbook serve rebuilds a page when its
# pinned answer changes (an accepted snapshot, book.toml's extra-watch-dirs), and this watcher
# draws the figures again when a pinned answer, an example, its data or the library changes,
# then swaps the new set in (mdbook serve reloads the page once more).
watch_figures() {
  local stamp="$ROOT/target/figures.stamp" next="$ROOT/target/figures-next"
  touch "$stamp"
  while sleep 2; do
    if [ -n "$(find "$ROOT/snapshots" "$ROOT/examples" "$ROOT/src" -newer "$stamp" -type f -print -quit 2>/dev/null)" ]; then
      touch "$stamp"
      echo "an answer, an example or its data changed: drawing the figures again (log: target/figures-watch.log)" >&2
      if render_figures "$next" > "$ROOT/target/figures-watch.log" 2>&1; then
        rm -rf "$ROOT/target/figures-old"
        mv "$ROOT/book/src/figures" "$ROOT/target/figures-old" && mv "$next" "$ROOT/book/src/figures"
        echo "figures redrawn" >&2
      else
        echo "drawing the figures failed (the book keeps the last ones): see target/figures-watch.log" >&2
      fi
    fi
  done
}
port="${PORT:-3000}"
step "serving the book: open http://127.0.0.1:$port/ in a browser (Ctrl-C stops)"
echo "Book: http://127.0.0.1:$port/  (offline copy: file://$html/index.html)"
watch_figures &
watcher=$!
trap 'kill "$watcher" 2>/dev/null' EXIT
mdbook serve "$ROOT/book" --hostname 127.0.0.1 --port "$port"
