#!/usr/bin/env bash
# Renders every figure of the book by running every example once, with its bundled data, into
# book/src/figures/. Sourced by book.sh and check.sh after setup.sh. A figure the book shows is
# only ever one that an example draws.
FEATURE_EXAMPLES="crazyflie"
# render_figures [DIR]: into DIR instead (the served book's watcher draws into a scratch folder and
# swaps it in whole, so the page never shows half a set).
render_figures() {
  local dir="${1:-$ROOT/book/src/figures}" exe name failed=0
  # Start empty, so a figure no example draws any more cannot linger and hide a broken page.
  rm -rf "$dir"; mkdir -p "$dir"
  step "building the examples"
  (cd "$ROOT" && cargo build --quiet --examples)
  step "rendering the figures into book/src/figures/"
  for src in "$ROOT"/examples/*.rs; do
    name=$(basename "$src" .rs)
    # Examples behind a cargo feature (required-features in Cargo.toml) draw no figure: the
    # crazyflie example talks to a radio, or prints its dry run in real time.
    case " $FEATURE_EXAMPLES " in *" $name "*) continue ;; esac
    exe="$ROOT/target/debug/examples/$name"
    if ! "$exe" --figures "$dir" > /dev/null 2> "$ROOT/target/figure-$name.log" && \
       ! { [ -f "$ROOT/class/edition.toml" ] && \
           python3 "$ROOT/scripts/class_edition.py" --placeholders "$name" "$dir" "$ROOT/target/figure-$name.log"; }; then
      # (In a class edition, a program that waits for a graded task draws placeholders instead.)
      echo "example $name failed while rendering figures:" >&2
      cat "$ROOT/target/figure-$name.log" >&2
      failed=1
    fi
  done
  return $failed
}
