"""No number by hand: a number a page states in its prose is either a keyed reference into a
pinned snapshot or declared on the page as not computed; and no word of the data by hand (below).

A computed value in prose is written `{{#value PATH "LABEL"}}` (PATH relative to the page):
book/values.mjs, an mdBook preprocessor, replaces it at build time with the first number after
LABEL on the one line of the snapshot's body that contains LABEL; `{{#value PATH "LABEL" 2}}`
takes the 2nd number, `{{#value PATH "LABEL" 2 .1}}` rounds it to 1 decimal, and
`{{#value PATH "HEADING" "LABEL"}}` reads the first line containing LABEL in the table under the
one line containing HEADING (up to the next blank line); `word` takes a word instead of a number
(`{{#value PATH "take s18 (parent" word}}`: s14, the parent) and `before` counts back from where
LABEL starts (`{{#value PATH "take s18 (parent" before}}`: 9, the step s18 is taken at). So no
literal is typed, none can go stale, and two numbers of a sentence cannot be swapped unnoticed. Numbers no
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

No word of the data by hand either: the words a trace or an answer decides, that an edited data
file changes while the sentence stays, are checked the same way. They are node names (s17), step
numbers ("step 9", each number of "steps 15 and 16", "its step-9 list") and cells ((3, 5),
(0, 0, 1)) outside math, in prose outside fenced code, code spans and comments. Each must be
  - taken from the snapshot: `{{#value PATH "LABEL" word}}`, `{{#value PATH "LABEL" before}}`;
  - or keyed: a {{#value}} of the same paragraph names the node or cell in its LABEL or HEADING
    ("A* expands s18 at step {{#value … "take s18 (parent" before}}": the reference stops the build
    once no line takes s18). A step number in a label is typed by hand, so it keys nothing;
  - or declared in its paragraph, for a quote of the report or a fact of the data no snapshot
    line prints, with the #[test] that fails when the data no longer agrees:
    `<!-- report words: step 8, s13 s18 held by greedy_matches_the_report_path (why) -->`,
    `<!-- data words: s15 held by course_heuristic_is_not_admissible (why) -->`. The test must exist
    in tests/ (a `#[test] fn NAME`); whether it checks what the paragraph claims is the reviewer's
    to read;
  - or declared for the page as a word no data changes: the exercise's start and goal, a numbered
    step of a derivation, an input a data file gives and no snapshot prints:
    `<!-- fixed words: s0 s23 (why) -->`.
A paragraph is the run of lines up to a blank line (a whole quote or callout, `>` lines
included), so a declaration or a key covers the paragraph it stands in and no other; a word a
paragraph's declaration lists but the paragraph does not state is reported, so declarations stay
as short as what they cover. Words inside the parentheses of a declaration are its why.
Why these three: they are what a sentence about a search names, an edited edge cost or maze
changes them while the sentence stays, and they are seldom anything else (outside the
Path-planning chapter the book writes three steps of a derivation and three cells, all declared),
so the rule has few false alarms. Comparisons ("fewer", "cheaper") and spelled counts ("five
edges") are not checked.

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


# ---- Words of the data: node names, step numbers, cells ----

TESTS = pathlib.Path(__file__).resolve().parents[1]
NODE = re.compile(r"(?<![A-Za-z0-9_])s\d+(?![A-Za-z0-9_])")
STEP = re.compile(r"\b[Ss]teps?(?:\s+|-)(\d+(?:\s*(?:,|and|or|to|–)\s*\d+)*)(?!\w|\.\d)")
TUPLE = re.compile(r"\(\s*-?\d+\s*(?:,\s*-?\d+\s*){1,2}\)")
MATH = re.compile(r"\$\$.*?\$\$|\$[^$]*\$")
COMMENT = re.compile(r"<!--.*?-->")
WORD_DECLARED = re.compile(r"<!--\s*(report words|data words|fixed words):(.*?)-->")
TEST_FN = re.compile(r"#\[test\][^\n]*\n(?:\s*(?:#\[[^\n]*\]|///[^\n]*)\s*\n)*\s*(?:pub\s+)?fn\s+(\w+)\s*\(")


def tuple_word(token: str) -> str:
    """(0,0) and (0, 0) are the same cell."""
    return "(" + ", ".join(t.strip() for t in token.strip("()").split(",")) + ")"


def data_words(prose: str, math: bool = False) -> list[tuple[int, str]]:
    """(position, word) of every word of the data in a piece of prose: node names (s17), step
    numbers ("step 9", each number of "steps 15 and 16"), and cells ((3, 5)) outside math."""
    words = [(m.start(), m.group(0)) for m in NODE.finditer(prose)]
    words += [(m.start(), f"step {n}") for m in STEP.finditer(prose) for n in re.findall(r"\d+", m.group(1))]
    if not math:
        outside = MATH.sub(lambda m: " " * len(m.group(0)), prose)
        words += [(m.start(), tuple_word(m.group(0))) for m in TUPLE.finditer(outside)]
    return sorted(words)


def parse_word_declaration(body: str) -> tuple[set[str], list[str] | None]:
    """The words a declaration lists (outside its parentheses, the why) and the tests after
    `held by` (None if it names none)."""
    cells = []
    body = TUPLE.sub(lambda m: cells.append(tuple_word(m.group(0))) or f" CELL{len(cells) - 1} ", body)
    while True:
        stripped = re.sub(r"\([^()]*\)", " ", body)
        if stripped == body:
            break
        body = stripped
    listed, held, tests = body.partition("held by")
    words = {w for _, w in data_words(listed, math=True)}
    words |= {cells[int(i)] for i in re.findall(r"CELL(\d+)", listed)}
    return words, ([t for t in re.findall(r"[A-Za-z_]\w*", tests) if t not in ("and", "or")] if held else None)


def rust_tests(tests: pathlib.Path) -> set[str]:
    """The #[test] functions of the crate's tests (tests/**/*.rs)."""
    return {m.group(1) for f in sorted(tests.rglob("*.rs")) for m in TEST_FN.finditer(f.read_text(encoding="utf-8"))}


def word_hint(word: str) -> str:
    return (
        f'take it from the snapshot ({{{{#value FILE "LABEL" word}}}} for a node, {{{{#value FILE "LABEL" before}}}} '
        f"for the step a node is taken at), key a {{{{#value}}}} of this paragraph on it (its LABEL names {word}), "
        f"or declare it in the paragraph: <!-- report words: {word} held by TEST (why) --> for a quote of the "
        f"report whose agreement with the data the test TEST (in tests/) holds, <!-- data words: {word} held by "
        f"TEST (why) --> for a fact of the data no snapshot line prints, or on the page <!-- fixed words: {word} "
        f"(why) --> for a word no data can change (the exercise's start and goal, a step of a derivation)"
    )


def check_words(page: pathlib.Path, text: str, tests: pathlib.Path) -> list[str]:
    """Every word of the data in prose is a reference, keyed on by a reference of its paragraph,
    or declared: block by block (a paragraph, a list, a whole quote: lines up to a blank one)."""
    lines = text.splitlines()
    block, blocks = 0, []
    for line in lines:
        block += not line.strip()
        blocks.append(block)
    prose = dict(prose_lines(text))
    fixed: set[str] = set()
    held: dict[int, dict[str, int]] = {}  # block -> word -> line of its declaration
    anchored: dict[int, set[str]] = {}
    problems, known = [], None
    for lineno, line in enumerate(lines, 1):
        b = blocks[lineno - 1]
        # A declaration shown in a code span (a page that explains the syntax) declares nothing.
        for m in WORD_DECLARED.finditer(CODE_SPAN.sub(lambda m: " " * len(m.group(0)), line)):
            words, names = parse_word_declaration(m.group(2))
            if m.group(1) == "fixed words":
                fixed |= words
                continue
            if not names:
                problems.append(f"{page}:{lineno}: <!-- {m.group(1)}: … --> names no test: a word of the data is "
                                f"declared only with the test that fails when the data no longer agrees "
                                f"(<!-- {m.group(1)}: WORDS held by TEST (why) -->)")
            known = rust_tests(tests) if known is None else known
            for name in names or []:
                if name not in known:
                    problems.append(f"{page}:{lineno}: <!-- {m.group(1)}: … held by {name} -->: no #[test] fn {name} in {tests}")
            for w in words:
                held.setdefault(b, {}).setdefault(w, lineno)
        if lineno in prose:
            for r in value_references(line):
                a = VALUE_ARGS.match(r.group(2))
                if a:
                    # A node or a cell the LABEL (or HEADING) names; not a step number, which
                    # a label can only type by hand.
                    label = " ".join(filter(None, a.groups()[1:3]))
                    anchored.setdefault(b, set()).update(w for _, w in data_words(label) if not w.startswith("step"))
    used: set[tuple[int, str]] = set()
    math = False
    for lineno, line in prose.items():
        if line.strip() == "$$":
            math = not math
            continue
        b = blocks[lineno - 1]
        bare = DIRECTIVE.sub(" VALUE ", CODE_SPAN.sub(lambda m: " " * len(m.group(0)), COMMENT.sub(" ", line)))
        for _, w in data_words(bare, math):
            if w in held.get(b, {}):
                used.add((b, w))
            elif w not in fixed and w not in anchored.get(b, set()):
                problems.append(f"{page}:{lineno}: {w} is a word of the data stated by hand: {word_hint(w)}")
    for b, words in held.items():
        for w, lineno in words.items():
            if (b, w) not in used:
                problems.append(f"{page}:{lineno}: {w} is declared but its paragraph does not state it: "
                                f"drop it from the declaration")
    return sorted(problems, key=lambda p: int(p.split(":")[1]))


def check_page(page: pathlib.Path, snapshots: pathlib.Path | None = None, tests: pathlib.Path = TESTS) -> list[str]:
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
    return problems + check_words(page, text, tests)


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
