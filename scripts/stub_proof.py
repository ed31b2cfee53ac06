"""Puts the stub switches of tests/stubs/stubs.toml into a copy of the crate (scripts/stub_proof.sh).

    python3 scripts/stub_proof.py [--tasks TASKS ROWS] TABLE TREE EXERCISE...
    python3 scripts/stub_proof.py --stamp ROOT    (what the copy is built from: see source_stamp)
    python3 scripts/stub_proof.py --self-test

TREE is the copy (never the real src/). EXERCISE... are the exercises scripts/answer.sh lists:
each must have a `[[stub]]` row in TABLE, and every row must name one of them. For each row the
function `fn FUNCTION` must occur exactly once in FILE (a renamed or duplicated entry point stops
the proof); at the top of its body, on the line of its `{` (so that every line number of the
copy is the line number of src/), goes

    if ::std::env::var("UAS_STUB").as_deref() == Ok("EXERCISE") { return STUB; }

A `[[wrong]]` row (optional, for the pages' transcripts: scripts/transcripts.py) is a plausible
mistake in the same function: its text `replace`, which must occur exactly once in the function's
body, becomes, on the same line,

    (if ::std::env::var("UAS_WRONG").as_deref() == Ok("EXERCISE") { WITH } else { REPLACE })

so the unswitched copy keeps the library's code and a wrong version never calls itself (WITH may
not call FUNCTION: with the switch still set, that would recurse for ever).

With `--tasks TASKS ROWS`, the `[[task]]` rows of the exercise table TASKS (exercises.toml) get a
switch too, `UAS_STUB=TASK` returning the task's `stub`, and ROWS receives one line per task,
tab-separated: task, the exercises it shows in (comma-separated).

Prints one line per stub row for the shell script, tab-separated: exercise, entry, slow (0 or 1).
Exits 1 with the reason on any problem.
"""

import re
import sys
import tomllib
from pathlib import Path


def fail(message):
    print(f"stub proof: {message}", file=sys.stderr)
    sys.exit(1)


def skip_literal(source, i):
    """If a string, char literal or comment starts at i, the index just after it; else i."""
    c = source[i]
    if source.startswith("//", i):
        j = source.find("\n", i)
        return len(source) if j < 0 else j
    if source.startswith("/*", i):
        j = source.find("*/", i + 2)
        return len(source) if j < 0 else j + 2
    raw = re.match(r'b?r(#*)"', source[i:i + 40])
    if raw and (i == 0 or not (source[i - 1].isalnum() or source[i - 1] == "_")):
        end = '"' + raw.group(1)
        j = source.find(end, i + raw.end())
        return len(source) if j < 0 else j + len(end)
    if c == '"' or source.startswith('b"', i):
        j = i + (2 if c == "b" else 1)
        while j < len(source) and source[j] != '"':
            j += 2 if source[j] == "\\" else 1
        return j + 1
    if c == "'":
        m = re.match(r"'(?:\\(?:x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'])'", source[i:i + 12])
        if m:
            return i + m.end()
    return i


def body_range(source, name, where):
    """(start, end) of the body of the one `fn name` in source: start just after its `{`, end
    at its closing `}`."""
    matches = [m for m in re.finditer(r"\bfn\s+" + re.escape(name) + r"\b", source)]
    if len(matches) != 1:
        fail(f"{where}: `fn {name}` occurs {len(matches)} times (exactly once expected): "
             "rename the row of tests/stubs/stubs.toml with the entry point")
    i, depth, start = matches[0].end(), 0, None
    while i < len(source):
        j = skip_literal(source, i)
        if j != i:
            i = j
            continue
        c = source[i]
        if start is None:
            if c in "([":
                depth += 1
            elif c in ")]":
                depth -= 1
            elif c == ";" and depth == 0:
                fail(f"{where}: `fn {name}` has no body")
            elif c == "{" and depth == 0:
                start, depth = i + 1, 1
        elif c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                return start, i
        i += 1
    fail(f"{where}: no body found for `fn {name}`")


def body_start(source, name, where):
    """The index just after the `{` that opens the body of the one `fn name` in source."""
    return body_range(source, name, where)[0]


def one_line(expression):
    """A Rust expression on one line: its `//` comments dropped (outside strings), each line
    break with its indentation a single space."""
    out, i = [], 0
    while i < len(expression):
        j = skip_literal(expression, i)
        if j == i:
            out.append(expression[i])
            i += 1
        elif expression.startswith("//", i):
            i = j
        else:
            literal = expression[i:j]
            if "\n" in literal:
                fail(f"a string or comment that spans lines cannot go on one line: {literal[:40]}…")
            out.append(literal)
            i = j
    return re.sub(r"\s*\n\s*", " ", "".join(out)).strip()


def read_table(table, exercises):
    """The table's stub rows and wrong rows, checked against the exercises."""
    data = tomllib.loads(table.read_text())
    rows, wrong = data["stub"], data.get("wrong", [])
    names = [r["exercise"] for r in rows]
    for n in set(names):
        if names.count(n) > 1:
            fail(f"{table}: exercise {n} has {names.count(n)} rows")
    missing = [e for e in exercises if e not in names]
    if missing:
        fail(f"{table} has no stub for: {' '.join(missing)} (every exercise of "
             "scripts/answer.sh --list needs its row: the function its page names and a trivial stub)")
    unknown = [n for n in names if n not in exercises]
    if unknown:
        fail(f"{table}: not an exercise (no examples/NAME.rs with snapshots/NAME.snap): {' '.join(unknown)}")
    for r in rows:
        for key in ("exercise", "entry", "file", "function", "stub"):
            if key not in r:
                fail(f"{table}: the row of {r.get('exercise', '?')} has no `{key}`")
    by_name = {r["exercise"]: r for r in rows}
    seen = set()
    for w in wrong:
        for key in ("exercise", "what", "replace", "with"):
            if key not in w:
                fail(f"{table}: the [[wrong]] row of {w.get('exercise', '?')} has no `{key}`")
        if w["exercise"] not in by_name:
            fail(f"{table}: the [[wrong]] row of {w['exercise']} has no [[stub]] row (it names the function)")
        if w["exercise"] in seen:
            fail(f"{table}: exercise {w['exercise']} has more than one [[wrong]] row")
        seen.add(w["exercise"])
        function = by_name[w["exercise"]]["function"]
        if re.search(r"\b" + re.escape(function) + r"\s*\(", one_line(w["with"])):
            fail(f"{table}: the wrong version of {w['exercise']} calls `{function}` itself, which with "
                 "UAS_WRONG set would recurse for ever: write the mistake out in `with`")
        w.update(file=by_name[w["exercise"]]["file"], function=function)
    return rows, wrong


def wrong_site(source, w, where):
    """The index of the one occurrence of w['replace'] in the body of w['function']."""
    start, end = body_range(source, w["function"], where)
    body = source[start:end]
    n = body.count(w["replace"])
    if n != 1:
        fail(f"{where}: the [[wrong]] row's `replace` text occurs {n} times in the body of "
             f"`fn {w['function']}` (exactly once expected): {w['replace']!r}")
    return start + body.index(w["replace"])


def apply_switches(source, file, stubs, wrongs):
    """The source with the switches of its rows, every line where it was."""
    for w in wrongs:
        where = f"{file} (wrong version of {w['exercise']})"
        if "\n" in w["replace"]:
            fail(f"{where}: `replace` must be text on one line")
        at = wrong_site(source, w, where)
        switch = (f'(if ::std::env::var("UAS_WRONG").as_deref() == Ok("{w["exercise"]}") '
                  f'{{ {one_line(w["with"])} }} else {{ {w["replace"]} }})')
        source = source[:at] + switch + source[at + len(w["replace"]):]
        # A tail expression in parentheses is linted (unused_parens): allow it on this function,
        # on the line of its `fn`.
        m = re.search(r"\bfn\s+" + re.escape(w["function"]) + r"\b", source)
        line = source.rfind("\n", 0, m.start()) + 1
        indent = len(source[line:]) - len(source[line:].lstrip(" \t"))
        source = source[:line + indent] + "#[allow(unused_parens)] " + source[line + indent:]
    inserts = []
    for r in stubs:
        at = body_start(source, r["function"], f"{file} (row of {r['exercise']})")
        switch = (f' if ::std::env::var("UAS_STUB").as_deref() == Ok("{r["exercise"]}") '
                  f'{{ return {one_line(r["stub"])}; }}')
        inserts.append((at, switch))
    for at, switch in sorted(inserts, key=lambda x: -x[0]):
        source = source[:at] + switch + source[at:]
    return source


def self_test():
    """Cheap proof that the insertion fails loudly: run by stub_proof.sh before the real one."""
    import contextlib
    import io
    import tempfile

    def attempt(rows, source, exercises):
        with tempfile.TemporaryDirectory() as d:
            (Path(d) / "src").mkdir()
            (Path(d) / "src/a.rs").write_text(source)
            (Path(d) / "t.toml").write_text(rows)
            sys.argv = ["stub_proof.py", f"{d}/t.toml", d, *exercises]
            err = io.StringIO()
            try:
                with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
                    main()
            except SystemExit as e:
                return e.code, err.getvalue()
            return 0, (Path(d) / "src/a.rs").read_text()

    row = '[[stub]]\nexercise = "e"\nentry = "uas::f"\nfile = "src/a.rs"\nfunction = "f"\nstub = "vec![]"\n'
    fn = "pub fn f(x: &[usize; 3]) -> Vec<u8> {\n    x.to_vec()\n}\n"
    code, out = attempt(row, fn, ["e"])
    assert code == 0 and 'Ok("e") { return vec![]; }' in out and out.index("return vec![]") < out.index("x.to_vec"), out
    assert out.count("\n") == fn.count("\n"), out  # every line where it was
    wrong = ("[[wrong]]\nexercise = \"e\"\nwhat = \"w\"\nreplace = \"x.to_vec()\"\n"
             "with = '''\n{\n    let y = x.to_vec(); // a comment\n    y.into_iter().rev().collect()\n}'''\n")
    code, out = attempt(row + wrong, fn, ["e"])
    assert code == 0 and out.count("\n") == fn.count("\n"), out
    assert ('Ok("e") { { let y = x.to_vec(); y.into_iter().rev().collect() } } else { x.to_vec() })' in out
            and out.startswith("#[allow(unused_parens)] pub fn f(") and "comment" not in out), out
    braces = fn.replace("x.to_vec()", "let s = \"}\"; let c = '{'; x.to_vec()")
    code, out = attempt(row + wrong, braces, ["e"])
    assert code == 0 and "else { x.to_vec() })" in out, out  # braces in literals are not the body's
    for rows, source, exercises, expect in [
        (row, fn + fn, ["e"], "occurs 2 times"),             # a duplicated entry point
        (row, fn.replace("fn f(", "fn g("), ["e"], "occurs 0 times"),  # a renamed one
        (row, fn, ["e", "other"], "has no stub for: other"),  # a new exercise without its row
        (row, fn, [], "not an exercise"),                     # a row for an exercise that is gone
        (row + wrong, fn.replace("x.to_vec()", "x.iter().map(|&v| v as u8).collect()"), ["e"], "occurs 0 times in the body"),
        (row + wrong, fn.replace("x.to_vec()", "x.to_vec(); x.to_vec()"), ["e"], "occurs 2 times in the body"),
        (row + wrong.replace("y.into_iter()", "f(x).into_iter()"), fn, ["e"], "recurse for ever"),
        (row + wrong.replace('"e"', '"z"'), fn, ["e"], "has no [[stub]] row"),
    ]:
        code, err = attempt(rows, source, exercises)
        assert code == 1 and expect in err, (expect, code, err)
    print("stub proof: the insertion's self-test passes (a renamed, duplicated or untabled entry point fails;"
          " a wrong version's text is found once in its function, which it does not call)")


# What the copy's examples are built from (scripts/stub_proof.sh copies these, and snapshots/,
# which no example reads): the copy's build is current while their stamp is unchanged.
STAMPED = ("Cargo.toml", "Cargo.lock", "rustfmt.toml", "src", "examples", "benches", "tests/tasks.rs", "tests/tasks")


def source_stamp(root):
    """A SHA-256 over the path and content of every file the copy's build is made from."""
    import hashlib

    h = hashlib.sha256()
    root = Path(root)
    for top in STAMPED:
        base = root / top
        files = [base] if base.is_file() else sorted(p for p in base.rglob("*") if p.is_file())
        for f in files:
            h.update(f.relative_to(root).as_posix().encode() + b"\0")
            h.update(f.read_bytes() + b"\0")
    return h.hexdigest()


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if sys.argv[1:2] == ["--stamp"] and len(sys.argv) == 3:
        return print(source_stamp(sys.argv[2]))
    args = sys.argv[1:]
    tasks, task_rows_out = [], None
    if args[:1] == ["--tasks"]:
        if len(args) < 3:
            fail("usage: stub_proof.py --tasks TASKS ROWS TABLE TREE EXERCISE...")
        tasks = tomllib.loads(Path(args[1]).read_text()).get("task", [])
        task_rows_out, args = Path(args[2]), args[3:]
    if len(args) < 2:
        fail("usage: stub_proof.py [--tasks TASKS ROWS] TABLE TREE EXERCISE...")
    table, tree, exercises = Path(args[0]), Path(args[1]), args[2:]
    rows, wrong = read_table(table, exercises)
    for t in tasks:
        if t["name"] in exercises:
            fail(f"task {t['name']} has an exercise's name: the switch would stub both")
    task_stubs = [{"exercise": t["name"], "file": t["file"], "function": t["function"], "stub": t["stub"]} for t in tasks]
    files = {}
    for kind, table_rows in enumerate((rows + task_stubs, wrong)):
        for r in table_rows:
            files.setdefault(r["file"], ([], []))[kind].append(r)
    for file, (stubs, wrongs) in files.items():
        path = tree / file
        if not path.is_file():
            fail(f"{file} (row of {(stubs or wrongs)[0]['exercise']}): no such file")
        path.write_text(apply_switches(path.read_text(), file, stubs, wrongs))
    for r in rows:
        print(f"{r['exercise']}\t{r['entry']}\t{1 if r.get('slow') else 0}")
    if task_rows_out:
        task_rows_out.write_text("".join(f"{t['name']}\t{','.join(t['shows_in'])}\n" for t in tasks))


if __name__ == "__main__":
    main()
