"""The number check must catch a number typed by hand, a count included, and a `{{#value}}` that
names no single number; it accepts a keyed reference or a declared quote, and agrees with the
book's preprocessor (book/values.mjs) on every reference of the book."""

import json
import pathlib
import re
import subprocess

from check_numbers import TESTS, check_page, prose_lines, resolve_value, rust_tests, value_references

ROOT = pathlib.Path(__file__).resolve().parents[2]
SNAPSHOT = """---
source: x
---
max |v| = 1.875000 at t = 0.500000 s
path length: 5 edges, cost 22.300
expanded nodes: 18 (the goal not counted)
BFS      18    23     5    22.3
DFS      23    39    19    66.4

step  9  take s18 (parent s14, g 12.7)
step 10  take s15 (parent s14, g 12.1)  GOAL, not expanded
          open list: s16(19.3) s21(24.4)
"""


def page_with(tmp_path, prose: str) -> list[str]:
    (tmp_path / "answer.snap").write_text(SNAPSHOT, encoding="utf-8")
    page = tmp_path / "page.md"
    page.write_text("# Page\n\n```text\n{{#include answer.snap:4:}}\n```\n\n" + prose + "\n", encoding="utf-8")
    return check_page(page, tmp_path)


def test_a_page_of_keyed_references_passes(tmp_path):
    prose = ('The peak speed is {{#value answer.snap "max |v| ="}} m/s at {{#value answer.snap "at t =" .1}} s.\n'
             'The path has {{#value answer.snap "path length:"}} edges and costs {{#value answer.snap "cost" .1}};\n'
             'BFS takes {{#value answer.snap "BFS"}} expansions, DFS {{#value answer.snap "DFS"}} expansions.')
    assert page_with(tmp_path, prose) == []


def test_a_literal_decimal_is_caught_even_when_it_is_right(tmp_path):
    problems = page_with(tmp_path, "The peak speed is 1.875 m/s.")
    assert len(problems) == 1
    assert "page.md:7: 1.875 is stated by hand" in problems[0]
    assert '{{#value FILE "LABEL"}}' in problems[0] and "<!-- report numbers: 1.875 -->" in problems[0]


def test_a_swapped_pair_of_decimals_is_caught(tmp_path):
    # The old check accepted both sentences: each number is somewhere in the snapshot.
    right = page_with(tmp_path, "The peak speed is 1.875 m/s at 0.5 s.")
    swapped = page_with(tmp_path, "The peak speed is 0.5 m/s at 1.875 s.")
    assert len(right) == 2 and len(swapped) == 2
    assert "0.5 is stated by hand" in swapped[0] and "1.875 is stated by hand" in swapped[1]


def test_a_changed_count_is_caught(tmp_path):
    for prose in ("The path has 5 edges.", "The path has 4 edges.", "BFS expands 18 nodes.",
                  "It took 11 expanded nodes.", "A 16-turn run.", "It scans 962 list\nentries."):
        problems = page_with(tmp_path, prose)
        assert len(problems) == 1, (prose, problems)
        assert "(the count" in problems[0] and "is stated by hand" in problems[0]


def test_whole_numbers_that_count_nothing_are_not_numbers(tmp_path):
    prose = ("<!-- fixed words: step 9 s15 (a trace's words, which the word check reads, not this one) -->\n"
             "In 2024, version 0.5.4, §4.2 and Table 1 list 3 cases; step 9 expands s15; rotors 1 and 3 spin;\n"
             "1. a list item\n- a degree 7 polynomial, Exercise 6, eq. (5), axis 2, 10 s at 1 m, 30 % walls.")
    assert page_with(tmp_path, prose) == []


def test_declared_quotes_and_section_references_pass(tmp_path):
    prose = ("<!-- report numbers: 24.6 19 (the report's counts, as quoted: 7 here is not declared) -->\n"
             "The report (§4.4, Part 4.6) wrote 24.6 and 19 expanded nodes.")
    assert page_with(tmp_path, prose) == []
    problems = page_with(tmp_path, prose.replace("19 expanded", "7 expanded"))
    assert len(problems) == 1 and "7 (the count" in problems[0]


def test_a_value_whose_label_is_missing_or_ambiguous_is_caught(tmp_path):
    missing = page_with(tmp_path, 'Cost {{#value answer.snap "price"}}.')
    assert len(missing) == 1 and 'no line of answer.snap contains "price"' in missing[0]
    assert 'page.md:7: {{#value answer.snap "price"}}' in missing[0]
    ambiguous = page_with(tmp_path, 'Cost {{#value answer.snap "FS"}}.')
    assert len(ambiguous) == 1 and '2 lines of answer.snap contain "FS" (lines 7, 8)' in ambiguous[0]
    short = page_with(tmp_path, 'Cost {{#value answer.snap "cost" 2}}.')
    assert len(short) == 1 and 'has 1 number(s) after "cost", not 2' in short[0]
    no_file = page_with(tmp_path, 'Cost {{#value nowhere.snap "cost"}}.')
    assert len(no_file) == 1 and "no file nowhere.snap" in no_file[0]


def test_words_and_numbers_before_a_label_resolve_as_the_preprocessor_resolves_them(tmp_path):
    (tmp_path / "answer.snap").write_text(SNAPSHOT, encoding="utf-8")
    cases = {
        '"take s18 (parent" before': ("9", None),
        '"take s15" before': ("10", None),
        '"take s18 (parent" word': ("s14", None),
        '"GOAL, not expanded" "open list:" word 2': ("s21", None),
        '"(parent s14, g 12.1)" word before 2': ("take", None),
        '"take s18" before 1 .1': ("9.0", None),
        '"expanded nodes:" word': ("the", None),
        '"at t =" word before': ("v", None),
        '"max |v| =" word': ("at", None),
    }
    for args, want in cases.items():
        assert resolve_value(" answer.snap " + args, tmp_path) == want, args
    # The preprocessor gives the same words and numbers.
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "answer.snap").write_text(SNAPSHOT, encoding="utf-8")
    items = [{"Chapter": {"name": f"c{i}", "content": "{{#value answer.snap " + args + "}}", "number": None,
                          "sub_items": [], "path": "c.md", "source_path": "c.md", "parent_names": []}}
             for i, args in enumerate(cases)]
    ctx = {"root": str(tmp_path), "config": {"book": {"src": "src"}}, "renderer": "html"}
    out = subprocess.run(["node", str(ROOT / "book" / "values.mjs")], input=json.dumps([ctx, {"items": items}]),
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert [i["Chapter"]["content"] for i in json.loads(out.stdout)["items"]] == [v for v, _ in cases.values()]
    for args, fault in {
        '"1.875000" word 4': 'has 3 word(s) after "1.875000", not 4',
        '"take s18" word before 2': 'has 1 word(s) before "take s18", not 2',
        '"take s18 (parent" word .1': "a word cannot be rounded",
        '"step  9" before': 'has 0 number(s) before "step  9", not 1',
        '"take s18" word 0': "the word index counts from 1",
        '"take s18" before word': "malformed",
    }.items():
        value, error = resolve_value(" answer.snap " + args, tmp_path)
        assert value is None and fault in error, (args, error)


def test_a_value_in_code_is_only_shown(tmp_path):
    assert page_with(tmp_path, 'Write `{{#value answer.snap "price"}}` for the price.') == []


def test_the_checker_and_the_preprocessor_agree_on_every_reference_of_the_book():
    src = ROOT / "book" / "src"
    items, expected = [], []
    for page in sorted(src.rglob("*.md")):
        if "katex" in page.relative_to(src).parts:
            continue
        refs = [m.group(0) for _, line in prose_lines(page.read_text(encoding="utf-8")) for m in value_references(line)]
        for i, ref in enumerate(refs):
            value, error = resolve_value(ref[len("{{#value"):-2], page.parent)
            assert error is None, (page, ref, error)
            expected.append(value)
            rel = str(page.relative_to(src))
            items.append({"Chapter": {"name": f"{rel}#{i}", "content": ref, "number": None, "sub_items": [],
                                      "path": rel, "source_path": rel, "parent_names": []}})
    assert len(items) > 50
    ctx = {"root": str(ROOT / "book"), "config": {"book": {"src": "src"}}, "renderer": "html"}
    out = subprocess.run(["node", str(ROOT / "book" / "values.mjs")], input=json.dumps([ctx, {"items": items}]),
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    got = [i["Chapter"]["content"] for i in json.loads(out.stdout)["items"]]
    assert got == expected
    assert all(re.fullmatch(r"[-−]?\d+(\.\d+)?(e[-+]?\d+)?|[A-Za-z][A-Za-z0-9_]*", v) for v in got)
    assert any(re.fullmatch(r"s\d+", v) for v in got), "the book takes node names from its traces"


# ---- words of the data ----

TEST_FILE = """#[test]
fn greedy_matches_the_report_path() {}

/// A documented test.
#[test]
#[should_panic(expected = "an attribute between #[test] and fn")]
fn astar_values_match_the_report_table() {}

fn a_helper_not_a_test() {}
"""


def words_page(tmp_path, prose: str) -> list[str]:
    (tmp_path / "answer.snap").write_text(SNAPSHOT, encoding="utf-8")
    (tmp_path / "tests").mkdir(exist_ok=True)
    (tmp_path / "tests" / "search.rs").write_text(TEST_FILE, encoding="utf-8")
    page = tmp_path / "page.md"
    page.write_text("# Page\n\n" + prose + "\n", encoding="utf-8")
    return check_page(page, tmp_path, tmp_path / "tests")


def test_a_stale_sentence_about_a_trace_is_caught(tmp_path):
    problems = words_page(tmp_path, "A* expands s18 at step 9, and s15 at steps 10 and 11.")
    assert [p.split(": ")[1] for p in problems] == [
        "s18 is a word of the data stated by hand", "step 9 is a word of the data stated by hand",
        "s15 is a word of the data stated by hand", "step 10 is a word of the data stated by hand",
        "step 11 is a word of the data stated by hand"]
    assert all("page.md:3:" in p and '{{#value FILE "LABEL" word}}' in p and "<!-- report words:" in p for p in problems)
    # Cells too, outside math; a step-9 list is step 9.
    problems = words_page(tmp_path, "From (0, 0) to (3,5, 1) and $p_0 = (1, 1)$: its step-9 list.")
    assert [p.split(": ")[1] for p in problems] == [
        "(0, 0) is a word of the data stated by hand", "(3, 5, 1) is a word of the data stated by hand",
        "step 9 is a word of the data stated by hand"]
    assert words_page(tmp_path, "$$\nq = (1, 0, 0)\n$$\nThe node `s18` and\n\n```text\nstep 9 take s18\n```") == []


def test_a_reference_passes_and_keys_its_node(tmp_path):
    prose = ('A* expands s18 at step {{#value answer.snap "take s18 (parent" before}}, from '
             '{{#value answer.snap "take s18 (parent" word}};\nand s15 at step {{#value answer.snap "take s15" before}}.')
    assert words_page(tmp_path, prose) == []
    # The key holds in its own paragraph only, and a label's step number is typed, not keyed.
    problems = words_page(tmp_path, prose + "\n\nLater s18 again, at step 9.")
    assert [p.split(": ")[1] for p in problems] == ["s18 is a word of the data stated by hand",
                                                   "step 9 is a word of the data stated by hand"]
    problems = words_page(tmp_path, 'At step 9 it takes {{#value answer.snap "step  9  take" word}}.')
    assert [p.split(": ")[1] for p in problems] == ["step 9 is a word of the data stated by hand"]


def test_a_declared_report_quote_passes_in_its_paragraph_only(tmp_path):
    quote = ('<!-- report words: step 8, s13 s18 held by greedy_matches_the_report_path and astar_values_match_the_report_table '
             '(the report\'s list at step 8; s99 here is the why) -->\n'
             '> [!CAUTION]\n> The report\'s list at step 8 ends "s18(s13)".\n>\n> s18 is not s13.')
    assert words_page(tmp_path, quote) == []
    problems = words_page(tmp_path, quote + "\n\nOurs takes s18 at step 8.")
    assert [p.split(": ")[1] for p in problems] == ["s18 is a word of the data stated by hand",
                                                   "step 8 is a word of the data stated by hand"]
    # A word no data changes is declared once for the page.
    fixed = "<!-- fixed words: s0 s23 (the exercise's start and goal) -->\n\nFrom s0 to s23.\n\nAgain s0."
    assert words_page(tmp_path, fixed) == []


def test_a_declaration_names_a_test_that_exists_and_only_words_it_covers(tmp_path):
    no_test = words_page(tmp_path, "<!-- report words: s18 (a quote) -->\nThe report: s18.")
    assert len(no_test) == 1 and "page.md:3: <!-- report words: … --> names no test" in no_test[0]
    missing = words_page(tmp_path, "<!-- data words: s18 held by a_helper_not_a_test, nowhere -->\nOurs: s18.")
    assert len(missing) == 2
    assert "page.md:3: <!-- data words: … held by a_helper_not_a_test -->: no #[test] fn a_helper_not_a_test" in missing[0]
    assert "page.md:3: <!-- data words: … held by nowhere -->: no #[test] fn nowhere" in missing[1]
    unused = words_page(tmp_path, "<!-- report words: s18 s19 held by greedy_matches_the_report_path -->\nThe report: s18.")
    assert len(unused) == 1 and "page.md:3: s19 is declared but its paragraph does not state it" in unused[0]


def test_a_declaration_shown_in_a_code_span_declares_nothing(tmp_path):
    # A page that explains the syntax shows it in a code span: no test named, no word covered.
    shown = "Declare it: `<!-- report words: step 8, s13 held by TEST (why) -->`, then s13."
    assert [p.split(": ")[1] for p in words_page(tmp_path, shown)] == ["s13 is a word of the data stated by hand"]


def test_a_word_reference_whose_label_is_missing_is_caught(tmp_path):
    problems = words_page(tmp_path, 'Its parent is {{#value answer.snap "take s99 (parent" word}}.')
    assert len(problems) == 1 and 'no line of answer.snap contains "take s99 (parent"' in problems[0]


def test_the_tests_a_page_names_are_found():
    names = rust_tests(TESTS)
    assert {"dijkstra_values_match_the_report_tables", "greedy_frontiers_match_the_report_table",
            "route_maze_reproduces_the_report_route"} <= names
    assert "course" not in names and "path_of" not in names
