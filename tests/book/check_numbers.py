"""No number by hand: every decimal number a page states in its prose must be one it pins.

A page shows computed answers by including snapshot bodies. Prose around them may repeat a
number (in an erratum, a caption, a sentence of explanation), but then the number must occur in
one of the snapshots that page includes, so a changed answer cannot leave a stale sentence
behind. Numbers no program computes (quotes of the course report, an input constant named in a
derivation) are declared on the page in a comment, `<!-- report numbers: 24.6 22.3 -->` or
`<!-- not computed: 0.01 (why) -->`, so a reviewer sees each one and why it is typed.

Checked: every token like 12.5, -0.707 or 1.6e-3 outside code blocks and include lines, except
section references (§4.2, "Part 4.6", "report §1.3–1.6") and version-like tokens.
Usage: python check_numbers.py BOOK_SRC_DIR SNAPSHOT_DIR ; exits 1 and lists each offender.
"""

import pathlib
import re
import sys

NUMBER = re.compile(r"(?<![\w.\-§/])(-?\d+\.\d+(?:e-?\d+)?)(?![\w.])")
SECTION = re.compile(r"(§|Part |section |exercise |Exercise |eq\. |figure |Figure |Table |table |listing |Listing )\s*[\d.–\-/, ]*$")
INCLUDE = re.compile(r"\{\{#(?:rustdoc_)?include\s+([^\s:}]+)")
DECLARED = re.compile(r"<!--\s*(?:report numbers|not computed):([^>]*)-->")


def canonical(token: str) -> str:
    """1.50 and 1.5 are the same number; -0.0 is 0."""
    try:
        v = float(token)
    except ValueError:
        return token
    return repr(abs(v) if v == 0 else v)


def numbers_in(text: str) -> set[str]:
    return {canonical(m.group(1)) for m in NUMBER.finditer(text)}


def floats_in(text: str) -> list[float]:
    return [float(m.group(1)) for m in NUMBER.finditer(text)]


def decimals(token: str) -> int:
    mantissa = token.split("e")[0]
    return len(mantissa.split(".")[1]) if "." in mantissa else 0


def rounds_to(token: str, pinned: list[float]) -> bool:
    """Prose may round a pinned value: 0.967 stands for a pinned 0.966943, |-0.5| for -0.500000."""
    if "e" in token:
        return False
    d, v = decimals(token), abs(float(token))
    return any(abs(round(abs(p), d) - v) < 0.5 * 10.0 ** (-d - 3) for p in pinned)


def check_page(page: pathlib.Path, snapshots: pathlib.Path) -> list[str]:
    text = page.read_text(encoding="utf-8")
    pinned: list[float] = []
    for m in INCLUDE.finditer(text):
        target = (page.parent / m.group(1)).resolve()
        if (target.suffix == ".snap" or target.name.endswith(".txt")) and target.exists():
            pinned += floats_in(target.read_text(encoding="utf-8"))
    declared: set[str] = set()
    for m in DECLARED.finditer(text):
        declared |= numbers_in(m.group(1))

    problems = []
    in_code = False
    for lineno, line in enumerate(text.splitlines(), 1):
        if line.lstrip().startswith("```"):
            in_code = not in_code
            continue
        if in_code or "{{#" in line or DECLARED.search(line):
            continue
        for m in NUMBER.finditer(line):
            before = line[: m.start()]
            if SECTION.search(before):
                continue
            value = canonical(m.group(1))
            if value in declared or rounds_to(m.group(1), pinned):
                continue
            problems.append(
                f"{page}:{lineno}: {m.group(1)} is stated by hand: include it from a snapshot this page "
                f"pins, or, if it quotes the report, declare it with <!-- report numbers: {m.group(1)} -->"
            )
    return problems


def main() -> int:
    book, snapshots = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    problems = []
    pages = sorted(book.rglob("*.md"))
    for page in pages:
        problems += check_page(page, snapshots)
    for p in problems:
        print(p)
    bad_pages = {p.split(":")[0] for p in problems}
    print(f"pages: {len(pages) - len(bad_pages)} passed, {len(bad_pages)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
