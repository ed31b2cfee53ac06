"""Puts the stub switches of tests/stubs/stubs.toml into a copy of the crate (scripts/stub_proof.sh).

    python3 scripts/stub_proof.py TABLE TREE EXERCISE...

TREE is the copy (never the real src/). EXERCISE... are the exercises scripts/answer.sh lists:
each must have a row in TABLE, and every row must name one of them. For each row the function
`fn FUNCTION` must occur exactly once in FILE (a renamed or duplicated entry point stops the
proof); at the top of its body goes

    if ::std::env::var("UAS_STUB").as_deref() == Ok("EXERCISE") { return STUB; }

Prints one line per row for the shell script, tab-separated: exercise, entry, slow (0 or 1).
Exits 1 with the reason on any problem.
"""

import re
import sys
import tomllib
from pathlib import Path


def fail(message):
    print(f"stub proof: {message}", file=sys.stderr)
    sys.exit(1)


def body_start(source, name, where):
    """The index just after the `{` that opens the body of the one `fn name` in source."""
    matches = [m for m in re.finditer(r"\bfn\s+" + re.escape(name) + r"\b", source)]
    if len(matches) != 1:
        fail(f"{where}: `fn {name}` occurs {len(matches)} times (exactly once expected): "
             "rename the row of tests/stubs/stubs.toml with the entry point")
    i, depth = matches[0].end(), 0
    while i < len(source):
        c = source[i]
        if c in "([":
            depth += 1
        elif c in ")]":
            depth -= 1
        elif c == ";" and depth == 0:
            fail(f"{where}: `fn {name}` has no body")
        elif c == "{" and depth == 0:
            return i + 1
        i += 1
    fail(f"{where}: no body found for `fn {name}`")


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
    for source, exercises, expect in [
        (fn + fn, ["e"], "occurs 2 times"),             # a duplicated entry point
        (fn.replace("fn f(", "fn g("), ["e"], "occurs 0 times"),  # a renamed one
        (fn, ["e", "other"], "has no stub for: other"),  # a new exercise without its row
        (fn, [], "not an exercise"),                     # a row for an exercise that is gone
    ]:
        code, err = attempt(row, source, exercises)
        assert code == 1 and expect in err, (expect, code, err)
    print("stub proof: the insertion's self-test passes (a renamed, duplicated or untabled entry point fails)")


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) < 3:
        fail("usage: stub_proof.py TABLE TREE EXERCISE...")
    table, tree, exercises = Path(sys.argv[1]), Path(sys.argv[2]), sys.argv[3:]
    rows = tomllib.loads(table.read_text())["stub"]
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
    # Insert per file from the last body to the first, so earlier offsets stay valid.
    by_file = {}
    for r in rows:
        for key in ("exercise", "entry", "file", "function", "stub"):
            if key not in r:
                fail(f"{table}: the row of {r.get('exercise', '?')} has no `{key}`")
        by_file.setdefault(r["file"], []).append(r)
    for file, file_rows in by_file.items():
        path = tree / file
        if not path.is_file():
            fail(f"{file} (row of {file_rows[0]['exercise']}): no such file")
        source = path.read_text()
        inserts = []
        for r in file_rows:
            at = body_start(source, r["function"], f"{file} (row of {r['exercise']})")
            switch = (f'\n    if ::std::env::var("UAS_STUB").as_deref() == Ok("{r["exercise"]}") '
                      f'{{ return {r["stub"].strip()}; }}')
            inserts.append((at, switch))
        for at, switch in sorted(inserts, key=lambda x: -x[0]):
            source = source[:at] + switch + source[at:]
        path.write_text(source)
    for r in rows:
        print(f"{r['exercise']}\t{r['entry']}\t{1 if r.get('slow') else 0}")


if __name__ == "__main__":
    main()
