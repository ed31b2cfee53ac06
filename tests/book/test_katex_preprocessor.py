"""The book's math preprocessor (book/katex.mjs): renders `$…$` and `$$…$$` to KaTeX HTML, leaves
code and escaped dollars alone, and stops the build on TeX that KaTeX cannot parse."""

import json
import pathlib
import subprocess

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "book" / "katex.mjs"


def run(*chapters: str) -> subprocess.CompletedProcess:
    items = [
        {"Chapter": {"name": f"c{i}", "content": c, "number": None, "sub_items": [], "path": f"c{i}.md",
                     "source_path": f"c{i}.md", "parent_names": []}}
        for i, c in enumerate(chapters)
    ]
    ctx = {"root": ".", "config": {}, "renderer": "html", "mdbook_version": "0.5.4"}
    return subprocess.run(["node", str(SCRIPT)], input=json.dumps([ctx, {"items": items}]),
                          capture_output=True, text=True)


def contents(out: subprocess.CompletedProcess) -> list[str]:
    assert out.returncode == 0, out.stderr
    return [i["Chapter"]["content"] for i in json.loads(out.stdout)["items"]]


def test_inline_and_display_math_are_rendered_to_html():
    [text] = contents(run("An angle $\\theta_1$ and\n\n$$\n\\frac{a}{b}\n$$\n"))
    assert text.startswith("An angle <span class=\"katex\">")
    assert "<span class=\"katex-display\">" in text
    assert "$" not in text and "\\frac" not in text and "\\theta" not in text
    assert "<math" not in text  # HTML output only, as before


def test_code_and_escaped_dollars_are_left_alone():
    src = "Costs \\$5, `$x$` in code,\n\n```console\n$ cargo run\n$ echo $y\n```\n"
    [text] = contents(run(src))
    assert text == src


def test_nested_chapters_are_rendered():
    items = [{"Chapter": {"name": "p", "content": "$a$", "number": None, "path": "p.md", "source_path": "p.md",
                          "parent_names": [], "sub_items": [
                              {"Chapter": {"name": "c", "content": "$b$", "number": None, "sub_items": [],
                                           "path": "c.md", "source_path": "c.md", "parent_names": ["p"]}}]}},
             "Separator", {"PartTitle": "Part"}]
    out = subprocess.run(["node", str(SCRIPT)], input=json.dumps([{}, {"items": items}]), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    book = json.loads(out.stdout)
    assert "katex" in book["items"][0]["Chapter"]["content"]
    assert "katex" in book["items"][0]["Chapter"]["sub_items"][0]["Chapter"]["content"]


def test_bad_tex_fails_the_build_and_names_the_chapter_and_formula():
    out = run("fine $x$", "broken $\\frac{1}{$ here", "also $$\\undefinedmacro$$")
    assert out.returncode != 0
    assert "c1.md: $\\frac{1}{$" in out.stderr
    assert "c2.md: $$\\undefinedmacro$$" in out.stderr and "Undefined control sequence" in out.stderr
    assert out.stdout == ""


def test_every_renderer_is_supported():
    assert subprocess.run(["node", str(SCRIPT), "supports", "html"]).returncode == 0
