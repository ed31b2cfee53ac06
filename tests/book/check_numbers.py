"""No number by hand: a number a page states in its prose is either a keyed reference into a
pinned snapshot or declared on the page as not computed.

A computed value in prose is written `{{#value PATH "LABEL"}}` (PATH relative to the page):
book/values.mjs, an mdBook preprocessor, replaces it at build time with the first number after
LABEL on the one line of the snapshot's body that contains LABEL; `{{#value PATH "LABEL" 2}}`
takes the 2nd number, `{{#value PATH "LABEL" 2 .1}}` rounds it to 1 decimal, and
`{{#value PATH "HEADING" "LABEL"}}` reads the first line containing LABEL in the table under the
one line containing HEADING (up to the next blank line). So no literal is
typed, none can go stale, and two numbers of a sentence cannot be swapped unnoticed. Numbers no
program computes (quotes of the course report, an input constant named in a derivation) are
declared in a comment, `<!-- report numbers: 24.6 22.3 -->` or `<!-- not computed: 0.01 (why) -->`,
so a reviewer sees each one and why it is typed (numbers inside the parentheses are the why and
are not declared).

Checked outside fenced code: every decimal token (12.5, -0.707, 1.6e-3), and every whole number
that counts something a program counts, a whole number followed by a counted noun ("5 edges",
"11 expanded nodes", "a 16-turn run"; COUNTED lists the nouns). A number is allowed only if the
page declares it; section references (§4.2, "Part 4.6", "Table 1") and version-like tokens are
not numbers. Every `{{#value}}` outside code is resolved by the preprocessor's rules, so a
missing file, a label on no line or on several different lines, or too few numbers on the line
is reported here as it would fail the build (a space in LABEL stands for any run of spaces).

Usage: python check_numbers.py BOOK_SRC_DIR SNAPSHOT_DIR ; exits 1 and lists each offender.
"""

import decimal
import pathlib
import re
import sys

NUMBER = re.compile(r"(?<![\w.\-§/])(-?\d+\.\d+(?:e-?\d+)?)(?![\w.])")
# The nouns of things the workbook's programs count, as the pages use them (plural and singular).
NOUNS = (
    "nodes?|edges?|moves?|steps?|expansions?|cells?|entry|entries|iterations?|samples?|crossings?|"
    "turns?|multiplications?|additions?|frontiers?|legs?|segments?|waypoints?|corridors?|hoops?|"
    "evaluations?|calls?|touch(?:es)?|collisions?"
)
COUNTED = re.compile(
    r"(?<![\w.\-§/−])(\d+)(?:\s+|-)(?:(?:expanded|terminal|list|more|fewer|distinct|new)\s+)?(?:" + NOUNS + r")\b"
)
SECTION = re.compile(r"(§|Part |section |exercise |Exercise |eq\. |figure |Figure |Table |table |listing |Listing )\s*[\d.–\-/, ]*$")
DECLARED = re.compile(r"<!--\s*(?:report numbers|not computed):([^>]*)-->")
ANY_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")
DIRECTIVE = re.compile(r"\{\{#(\w+)\b([^}]*)\}\}")
CODE_SPAN = re.compile(r"(`+).*?(?<!`)\1(?!`)")
FENCE = re.compile(r"^\s*(`{3,}|~{3,})")

# The preprocessor's rules (book/values.mjs: ARGS, NUMBER); keep the two in step.
VALUE_ARGS = re.compile(r'^\s+(\S+)\s+"([^"]+)"(?:\s+"([^"]+)")?(?:\s+(word))?(?:\s+(before))?(?:\s+(\d+))?(?:\s+\.(\d+))?\s*$')
SNAPSHOT_NUMBER = re.compile(r"(?<!\w)(?:(?<=\.\.)|(?<!\.))[-−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?=i?(?!\w|\.\d))", re.ASCII)
SNAPSHOT_WORD = re.compile(r"(?<![A-Za-z0-9_])[A-Za-z][A-Za-z0-9_]*")


def canonical(token: str) -> str:
    """1.50 and 1.5 are the same number; -0.0 is 0."""
    try:
        v = float(token)
    except ValueError:
        return token
    return repr(abs(v) if v == 0 else v)


def declared_numbers(text: str) -> set[str]:
    """The numbers a declaration lists: those outside its parentheses (the why)."""
    while True:
        stripped = re.sub(r"\([^()]*\)", " ", text)
        if stripped == text:
            break
        text = stripped
    return {canonical(t) for t in ANY_NUMBER.findall(text)}


def snapshot_body(text: str) -> tuple[list[str], int]:
    """The lines after insta's `---` header, and the file line number of the first one."""
    lines = text.split("\n")
    if lines and lines[0] == "---" and "---" in lines[1:]:
        end = lines.index("---", 1)
        return lines[end + 1 :], end + 2
    return lines, 1


def label_pattern(label: str) -> re.Pattern:
    """LABEL's text exactly, each run of spaces standing for any run of spaces."""
    return re.compile("".join(r"\s+" if i % 2 else re.escape(part) for i, part in enumerate(re.split(r"(\s+)", label))))


def find_line(lines, first, start, label, file, first_only):
    """(index, pattern, None) of the one line from `start` on containing `label` (identical lines
    count once), or with `first_only` the first before a blank line; (None, None, error) if none."""
    pattern = label_pattern(label)
    hits = []
    for i in range(start, len(lines)):
        if first_only and not lines[i].strip():
            break
        if pattern.search(lines[i]):
            hits.append(i)
            if first_only:
                break
    if not hits:
        return None, None, f'no line of {file} contains "{label}"'
    if any(lines[i] != lines[hits[0]] for i in hits):
        where = ", ".join(str(first + i) for i in hits[:5]) + (", …" if len(hits) > 5 else "")
        return None, None, (f'{len(hits)} lines of {file} contain "{label}" (lines {where}): make the label longer, '
                            f'or name the table first ("HEADING" "LABEL"), so that it names one line')
    return hits[0], pattern, None


def resolve_value(args: str, page_dir: pathlib.Path) -> tuple[str | None, str | None]:
    """(value, None) or (None, error) for the text after `#value`, as book/values.mjs resolves it."""
    a = VALUE_ARGS.match(args)
    if not a:
        return None, ('malformed: write {{#value PATH "LABEL"}} or {{#value PATH "HEADING" "LABEL"}}, '
                      "optionally followed by `word`, `before`, an index (2) and a rounding (.1), in that order")
    file, one, two, word, before, index, places = a.groups()
    heading, label = (None, one) if two is None else (one, two)
    n = 1 if index is None else int(index)
    kind = "word" if word else "number"
    if n < 1:
        return None, f"the {kind} index counts from 1"
    if word and places is not None:
        return None, "a word cannot be rounded: drop the .D"
    target = (page_dir / file).resolve()
    if not target.is_file():
        return None, f"no file {file} (looked for {target})"
    lines, first = snapshot_body(target.read_text(encoding="utf-8"))
    start = 0
    if heading is not None:
        h, _, error = find_line(lines, first, 0, heading, file, False)
        if error:
            return None, error
        start = h + 1
    i, pattern, error = find_line(lines, first, start, label, file, heading is not None)
    if error:
        if heading is None:
            return None, error
        return None, f'no line after "{heading}" (before the next blank line) of {file} contains "{label}"'
    line = lines[i]
    found = pattern.search(line)
    every = list((SNAPSHOT_WORD if word else SNAPSHOT_NUMBER).finditer(line))
    if before:
        tokens = [m.group(0) for m in reversed(every) if m.end() <= found.start()]
    else:
        tokens = [m.group(0) for m in every if m.start() >= found.end()]
    if len(tokens) < n:
        where = "before" if before else "after"
        return None, f'line {first + i} of {file} has {len(tokens)} {kind}(s) {where} "{label}", not {n}: {line.strip()}'
    value = tokens[n - 1]
    return (value if places is None else round_decimal(value, int(places))), None


def round_decimal(token: str, places: int) -> str:
    """The number as printed, rounded on its decimal digits, halves away from zero (values.mjs's
    roundDecimal): 2.5 → 3, -0.25 → -0.3; a result of zero has no sign."""
    sign = token[0] if token[0] in "-−" else ""
    q = decimal.Decimal(token.lstrip("-−")).quantize(decimal.Decimal(1).scaleb(-places), rounding=decimal.ROUND_HALF_UP)
    out = f"{q:f}"
    return out if q == 0 else sign + out


def fix_hint(token: str) -> str:
    return (
        f'write it as {{{{#value FILE "LABEL"}}}} (FILE the snapshot, relative to the page; LABEL text that '
        f"names the one line holding this quantity), or, if no program computes it, declare it on the page: "
        f"<!-- report numbers: {token} --> for a quote of the report, <!-- not computed: {token} (why) --> "
        f"for an input constant"
    )


def value_references(line: str) -> list[re.Match]:
    """The {{#value}} references of a line of prose outside its code spans, as the preprocessor sees them."""
    code = [(m.start(), m.end()) for m in CODE_SPAN.finditer(line)]
    return [m for m in DIRECTIVE.finditer(line) if m.group(1) == "value" and not any(a <= m.start() < b for a, b in code)]


def prose_lines(text: str):
    """(line number, line) of every line outside fenced code."""
    fence = None
    for lineno, line in enumerate(text.splitlines(), 1):
        opener = FENCE.match(line)
        if fence:
            if opener and opener.group(1)[0] == fence[0] and len(opener.group(1)) >= len(fence) and line.strip() == opener.group(1):
                fence = None
            continue
        if opener:
            fence = opener.group(1)
            continue
        yield lineno, line


def check_page(page: pathlib.Path, snapshots: pathlib.Path | None = None) -> list[str]:
    text = page.read_text(encoding="utf-8")
    declared: set[str] = set()
    for m in DECLARED.finditer(text):
        declared |= declared_numbers(m.group(1))

    problems = []
    lines = text.splitlines()
    for lineno, line in prose_lines(text):
        if DECLARED.search(line):
            continue
        # Resolve every {{#value}} outside code spans; then blank every directive (a value, an
        # include) so that its path and label are not read as prose.
        for m in value_references(line):
            _, error = resolve_value(m.group(2), page.parent)
            if error:
                problems.append(f"{page}:{lineno}: {m.group(0)}: {error}")
        prose = DIRECTIVE.sub(" VALUE ", line)
        tokens = [(m.start(), m.group(1), None) for m in NUMBER.finditer(prose)]
        # A count's noun may open the next line of the paragraph ("962 list\nentries").
        joined = prose + " " + DIRECTIVE.sub(" VALUE ", lines[lineno] if lineno < len(lines) else "")
        tokens += [(m.start(), m.group(1), m.group(0)) for m in COUNTED.finditer(joined) if m.start() < len(prose)]
        for start, token, count in sorted(tokens):
            if SECTION.search(prose[:start]) or canonical(token) in declared:
                continue
            what = f"{token} is stated by hand" if count is None else f'{token} (the count "{count}") is stated by hand'
            problems.append(f"{page}:{lineno}: {what}: {fix_hint(token)}")
    return problems


def main() -> int:
    book = pathlib.Path(sys.argv[1])
    snapshots = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else None
    problems = []
    pages = sorted(p for p in book.rglob("*.md") if "katex" not in p.relative_to(book).parts)
    for page in pages:
        problems += check_page(page, snapshots)
    for p in problems:
        print(p)
    bad_pages = {p.split(":")[0] for p in problems}
    print(f"pages: {len(pages) - len(bad_pages)} passed, {len(bad_pages)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
