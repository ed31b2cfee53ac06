"""Every example is shown in the book, and every example the book runs exists.

    python tests/book/check_examples.py EXAMPLES_DIR BOOK_SRC

An example is shown when a page tells the reader how to run it (`cargo run --example NAME`, with
`--release` or `--features …` as it needs) or includes its source (`{{#include …examples/NAME.rs`).
Its name anywhere else (a figure's file name, a snapshot's include, prose) is not enough: a
reader cannot run what no page says how to run. Exit code 1 with one line per problem.
"""

import pathlib
import re
import sys

RUN = re.compile(r"cargo run(?: --release)?(?: --features [a-z0-9_,-]+)? --example ([a-z0-9_]+)")
INCLUDE = re.compile(r"\{\{#(?:rustdoc_)?include [^}]*?examples/([a-z0-9_]+)\.rs")


def problems(examples_dir: pathlib.Path, book_src: pathlib.Path) -> list[str]:
    examples = {p.stem for p in examples_dir.glob("*.rs")}
    run, shown = set(), set()
    for page in sorted(book_src.rglob("*.md")):
        text = page.read_text(encoding="utf-8")
        for m in RUN.finditer(text):
            run.add(m.group(1))
        for m in INCLUDE.finditer(text):
            shown.add(m.group(1))
    out = [f"examples/{n}.rs is not shown in any chapter: no `cargo run --example {n}` line and no include of its source"
           for n in sorted(examples - run - shown)]
    out += [f"the book tells readers to run --example {n}, which does not exist (examples/{n}.rs)" for n in sorted(run - examples)]
    return out


def main() -> int:
    examples_dir, book_src = map(pathlib.Path, sys.argv[1:3])
    found = problems(examples_dir, book_src)
    for line in found:
        print(line)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
