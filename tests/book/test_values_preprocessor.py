"""The book's value preprocessor (book/values.mjs): puts the number a `{{#value}}` reference names
in its place, leaves code alone, and stops the build on a reference that names no single number."""

import json
import pathlib
import subprocess

from check_numbers import round_decimal

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "book" / "values.mjs"

SNAPSHOT = """---
source: tests/x.rs
---
Coefficients
  a4 =   -14.000000
  a5 =     7.000000
cost 18.05 over 7 edges, 11 expanded
twice 1
twice 2
same 3
same 3

Poles, 1/s:
     -0.3655 + 1.1472i
range 6.0..8.0 N
step    model   rise
roll    linear  1.06
roll    both    1.07

Second table
roll    linear  2.50

step  9  take s18 (parent s14, g 12.7)
step 10  take s15 (parent s14, g 12.1)  GOAL, not expanded
          open list: s16(19.3) s21(24.4)
"""


def run(tmp_path, *chapters: str) -> subprocess.CompletedProcess:
    (tmp_path / "snapshots").mkdir(exist_ok=True)
    (tmp_path / "snapshots" / "x.snap").write_text(SNAPSHOT, encoding="utf-8")
    (tmp_path / "src" / "part").mkdir(parents=True, exist_ok=True)
    items = [
        {"Chapter": {"name": f"c{i}", "content": c, "number": None, "sub_items": [], "path": f"part/c{i}.md",
                     "source_path": f"part/c{i}.md", "parent_names": []}}
        for i, c in enumerate(chapters)
    ]
    ctx = {"root": str(tmp_path), "config": {"book": {"src": "src"}}, "renderer": "html", "mdbook_version": "0.5.4"}
    return subprocess.run(["node", str(SCRIPT)], input=json.dumps([ctx, {"items": items}]),
                          capture_output=True, text=True)


def contents(out: subprocess.CompletedProcess) -> list[str]:
    assert out.returncode == 0, out.stderr
    return [i["Chapter"]["content"] for i in json.loads(out.stdout)["items"]]


REF = "../../snapshots/x.snap"


def test_values_are_substituted_by_label_index_and_rounding(tmp_path):
    [text] = contents(run(tmp_path, f'a4 is {{{{#value {REF} "a4 ="}}}}, a5 is $a_5 = {{{{#value {REF} "a5 =" .1}}}}$; '
                                    f'{{{{#value {REF} "cost" 2}}}} edges, cost {{{{#value {REF} "cost" .1}}}}, '
                                    f'{{{{#value {REF} "cost" 3}}}} expanded.'))
    assert text == "a4 is -14.000000, a5 is $a_5 = 7.0$; 7 edges, cost 18.1, 11 expanded."
    # A space in the label stands for any run of spaces; identical lines name the same number.
    [text] = contents(run(tmp_path, f'{{{{#value {REF} "a4 =" .0}}}} {{{{#value {REF} "a5    =" .2}}}} {{{{#value {REF} "same"}}}}'))
    assert text == "-14 7.00 3"
    # "HEADING" "LABEL": the first line containing LABEL in the table under HEADING.
    [text] = contents(run(tmp_path, f'{{{{#value {REF} "step model" "roll"}}}} {{{{#value {REF} "Second table" "roll"}}}} '
                                    f'{{{{#value {REF} "Poles" "+" }}}}i {{{{#value {REF} "range" 2}}}}'))
    assert text == "1.06 2.50 1.1472i 8.0"


def test_words_and_numbers_before_the_label_are_substituted(tmp_path):
    # A trace's words: the step a node is taken at (the number before the label), the parent
    # (a word after it), the nodes left in the last open list (words of a table row).
    [text] = contents(run(tmp_path, f'A* expands s18 at step {{{{#value {REF} "take s18 (parent" before}}}} and s15 at '
                                    f'step {{{{#value {REF} "take s15" before}}}}; s18 came from '
                                    f'{{{{#value {REF} "take s18 (parent" word}}}}, and '
                                    f'{{{{#value {REF} "GOAL, not expanded" "open list:" word 1}}}} and '
                                    f'{{{{#value {REF} "GOAL, not expanded" "open list:" word 2}}}} were left; '
                                    f'{{{{#value {REF} "(parent s14, g 12.1)" word before 2}}}} '
                                    f'{{{{#value {REF} "take s18" before 1 .1}}}} {{{{#value {REF} "7.000000" word before}}}}.'))
    assert text == "A* expands s18 at step 9 and s15 at step 10; s18 came from s14, and s16 and s21 were left; take 9.0 a5."


def test_a_word_reference_that_names_no_word_or_no_line_fails_the_build(tmp_path):
    out = run(tmp_path, f'{{{{#value {REF} "1.1472" word}}}} {{{{#value {REF} "take s18" word before 2}}}} '
                        f'{{{{#value {REF} "take s18 (parent" word .1}}}} {{{{#value {REF} "a4 =" word}}}} '
                        f'{{{{#value {REF} "step  9" before}}}} {{{{#value {REF} "take s99" word}}}}')
    assert out.returncode != 0 and out.stdout == ""
    err = out.stderr
    # The i of an imaginary part is not a word; nor are the digits of a number.
    assert 'has 0 word(s) after "1.1472", not 1' in err
    assert 'has 1 word(s) before "take s18", not 2' in err
    assert "a word cannot be rounded" in err
    assert 'has 0 word(s) after "a4 =", not 1' in err
    assert 'has 0 number(s) before "step  9", not 1' in err
    assert f'no line of {REF} contains "take s99"' in err
    assert "6 reference(s) failed to resolve" in err


def test_rounding_is_on_the_printed_digits_halves_away_from_zero():
    cases = [("2.5", 0, "3"), ("-0.25", 1, "-0.3"), ("−0.25", 1, "−0.3"), ("-0.04", 1, "0.0"), ("0.04", 1, "0.0"),
             ("1.005", 2, "1.01"), ("18.100", 1, "18.1"), ("572.957213", 0, "573"), ("1.6e-3", 3, "0.002"),
             ("-15.000000", 0, "-15"), ("9.95", 1, "10.0"), ("1e2", 1, "100.0"), ("0.5", 0, "1")]
    script = ("import { roundDecimal } from " + json.dumps(SCRIPT.as_uri()) + ";"
              "console.log(JSON.stringify(" + json.dumps([[t, p] for t, p, _ in cases]) + ".map(([t, p]) => roundDecimal(t, p))));")
    out = subprocess.run(["node", "--input-type=module", "-e", script], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout) == [want for _, _, want in cases]
    assert [round_decimal(t, p) for t, p, _ in cases] == [want for _, _, want in cases]


def test_code_is_left_alone(tmp_path):
    src = f'Write `{{{{#value {REF} "a4 ="}}}}`:\n\n```text\n{{{{#value {REF} "nowhere"}}}}\n```\n'
    [text] = contents(run(tmp_path, src))
    assert text == src


def test_a_bad_reference_fails_the_build_and_names_page_reference_and_fault(tmp_path):
    out = run(tmp_path, f'fine {{{{#value {REF} "a4 ="}}}}',
              f'missing {{{{#value {REF} "a6 ="}}}}, twice {{{{#value {REF} "twice"}}}}, '
              f'not in the table {{{{#value {REF} "Second table" "pitch"}}}}',
              f'short {{{{#value {REF} "a5 =" 2}}}}, no file {{{{#value ../../snapshots/y.snap "a4 ="}}}}, '
              f'bad {{{{#value {REF} a4}}}}')
    assert out.returncode != 0 and out.stdout == ""
    err = out.stderr
    assert f'book/src/part/c1.md: {{{{#value {REF} "a6 ="}}}}: no line of {REF} contains "a6 ="' in err
    assert f'2 lines of {REF} contain "twice" (lines 8, 9)' in err
    assert f'no line after "Second table" (before the next blank line) of {REF} contains "pitch"' in err
    assert f'book/src/part/c2.md: {{{{#value {REF} "a5 =" 2}}}}: line 6 of {REF} has 1 number(s) after "a5 =", not 2' in err
    assert "no file ../../snapshots/y.snap" in err
    assert "malformed" in err
    assert "c0.md" not in err


def test_every_renderer_is_supported():
    assert subprocess.run(["node", str(SCRIPT), "supports", "html"]).returncode == 0
