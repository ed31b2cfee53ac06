"""The book's task preprocessor (book/tasks.mjs): in the code a page shows, the body of every task
function (doc comment with `**Task** `NAME``) reads as `scripts/task.sh start` hands it out, and
nothing else changes. Every task of exercises.toml is held to it, so a page can never show the
answer of a task by including its function."""

import json
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "book" / "tasks.mjs"
sys.path.insert(0, str(ROOT / "scripts"))
import task  # noqa: E402  (the exercise table's reader, scripts/task.py)


def run(*chapters: str) -> list[str]:
    items = [
        {"Chapter": {"name": f"c{i}", "content": c, "number": None, "sub_items": [], "path": f"c{i}.md",
                     "source_path": f"c{i}.md", "parent_names": []}}
        for i, c in enumerate(chapters)
    ]
    ctx = {"root": ".", "config": {}, "renderer": "html", "mdbook_version": "0.5.4"}
    out = subprocess.run(["node", str(SCRIPT)], input=json.dumps([ctx, {"items": items}]),
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return [i["Chapter"]["content"] for i in json.loads(out.stdout)["items"]]


BLANK = "    // Your turn: task `{0}` (scripts/task.sh start {0})\n    todo!()\n"


def test_a_task_body_is_blanked_and_its_doc_and_signature_kept():
    code = ("/// Adds.\n///\n/// **Task** `adding` (`scripts/task.sh start adding`). Return a + b.\n"
            "pub fn add<'a>(a: &'a [f64], b: f64) -> f64 {\n    let s = \"}{\";\n    let c = '}';\n"
            "    a[0] + b // }\n}\n\nfn after() {}\n")
    [text] = run(f"Prose **Task** `x`.\n\n```rust,ignore\n{code}```\n")
    assert text == ("Prose **Task** `x`.\n\n```rust,ignore\n/// Adds.\n///\n/// **Task** `adding` "
                    "(`scripts/task.sh start adding`). Return a + b.\n"
                    "pub fn add<'a>(a: &'a [f64], b: f64) -> f64 {\n" + BLANK.format("adding") +
                    "}\n\nfn after() {}\n```\n")


def test_a_method_keeps_its_indent_and_the_rest_of_its_impl():
    code = ("impl P {\n    /// **Task** `step` (…).\n    pub fn update(&mut self) -> f64 {\n        1.0\n    }\n\n"
            "    fn other(&self) -> f64 {\n        2.0\n    }\n}\n")
    [text] = run(f"```rust\n{code}```\n")
    assert "        // Your turn: task `step` (scripts/task.sh start step)\n        todo!()\n    }\n" in text
    assert "1.0" not in text and "fn other(&self) -> f64 {\n        2.0\n    }\n}\n" in text


def test_code_without_the_task_paragraph_is_left_alone():
    page = ("```rust\n/// The clearance to a wall.\npub fn clearance(p: f64) -> f64 {\n    p - 1.0\n}\n```\n\n"
            "A sentence about **Task** `x`:\n\n```text\n/// **Task** `x`\nfn y() { 1 }\n```\n")
    [text] = run(page)
    assert "p - 1.0" in text
    # A task paragraph outside Rust is blanked too: the rule is the doc comment, not the language.
    assert "fn y() {\n" in text and "{ 1 }" not in text


def test_every_task_of_the_table_is_blanked():
    """Each task's doc comment and function, as its file has them, shown on a page: the body is
    gone, the signature and the task paragraph are there."""
    shown, rows = [], []
    for name, row in task.load_table().items():
        source, start, end = task.body(row)
        fn = list(re.finditer(r"\bfn\s+" + re.escape(row["function"]) + r"\b", source[:start]))[-1]
        first = source.rfind("\n", 0, source.rfind("**Task**", 0, fn.start())) + 1
        last = source.find("\n", end) + 1
        shown.append(f"```rust,ignore\n{source[first:last]}```\n")
        rows.append((name, row, source[start:end].strip(), source[fn.start():start]))
    for text, (name, row, body, signature) in zip(run(*shown), rows):  # one run for the table
        assert body not in text, f"task {name}: the body of fn {row['function']} is still shown"
        assert f"// Your turn: task `{name}`" in text, f"task {name}: not blanked"
        assert signature in text, f"task {name}: its signature is gone"
