"""The transcripts the book's pages include (snapshots/flows/*.txt): real output, never typed.

    python3 scripts/transcripts.py --check   regenerate them, fail naming each file that differs
    python3 scripts/transcripts.py --write   rewrite them (scripts/regenerate.sh does)

Both run the programs of the stub proof's copy (target/stub-proof/tree, built by
`scripts/stub_proof.sh` or `scripts/stub_proof.sh --build-only`; a copy built from other sources
than src/, examples/, ... as they are now is refused). Two flows:

A student's check (book/src/how-to-use.md), for each [[wrong]] row of tests/stubs/stubs.toml:
  EXERCISE.stub.txt      `git diff src/` of the function's body replaced by its stub (the
                         [[stub]] row), then `scripts/answer.sh EXERCISE` run with UAS_STUB set
  EXERCISE.wrong.txt     the same for the wrong version (the [[wrong]] row, UAS_WRONG set)
  EXERCISE.restored.txt  `git checkout -- src/`, then `scripts/answer.sh EXERCISE` unswitched
scripts/answer.sh itself runs each time, on the copy's program (UAS_ANSWER_EXAMPLES): what it
prints, stdout and stderr as a terminal interleaves them. The diffs are `git diff` of a scratch
repository holding src/'s file and the file a student would have written.

An instructor's data change (book/src/maintaining.md), in a scratch copy of two data files:
the cheapest edge out of the start of examples/data/course-graph.toml and the `duration` of
examples/data/quintic.toml, each doubled:
  instructor.data.txt    `git diff examples/data/` of that change
  instructor.answers.txt `git diff` of snapshots/dijkstra_trace.snap and snapshots/quintic.snap
                         as scripts/regenerate.sh would leave them: the copy's programs run on the
                         changed files, the snapshots' header kept; the first EXCERPT lines of
                         each file's diff, and how many more there are.

Absolute paths of the machine are removed from everything shown, so a transcript is the same on
every machine and every run. Plain python3 (3.11, standard library), like the stub proof.
"""

import difflib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
sys.dont_write_bytecode = True
import stub_proof  # noqa: E402  (the table's reader and the copy's stamp, one implementation)

WORK = ROOT / "target/stub-proof"
TREE = WORK / "tree"
BIN = ROOT / "target/feature-build/feature-build/examples"
TABLE = ROOT / "tests/stubs/stubs.toml"
FLOWS = ROOT / "snapshots/flows"
EXCERPT = 24  # lines of each changed answer's diff shown (its headers aside)
REFRESH = ("scripts/regenerate.sh, or only these files: scripts/stub_proof.sh --build-only && "
           "python3 scripts/transcripts.py --write; then review them with git diff snapshots/flows/")


def fail(message):
    print(f"transcripts: {message}", file=sys.stderr)
    sys.exit(1)


def scrub(text, *extra):
    """The text without the machine's absolute paths (the copy's, the repository's, home)."""
    for base in (*extra, TREE, ROOT):
        text = text.replace(f"{base}/", "").replace(str(base), ".")
    return text.replace(f"{Path.home()}/", "~/")


def git_diff(files, args, command):
    """`$ COMMAND` and what `git diff ARGS` prints when each of `files` (path → (old, new)) was
    OLD in the index and is NEW in the working tree: a scratch repository, no user config; without
    the `index` line of hashes."""
    with tempfile.TemporaryDirectory() as d:
        env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": d, "GIT_CONFIG_NOSYSTEM": "1",
               "GIT_CONFIG_GLOBAL": os.devnull, "LC_ALL": "C.UTF-8"}
        git = ["git", "-c", "init.defaultBranch=main", "-c", "core.autocrlf=false"]

        def run(*a):
            return subprocess.run([*git, *a], cwd=d, env=env, check=True, capture_output=True, text=True).stdout

        run("init", "-q")
        for path, (old, _) in files.items():
            (Path(d) / path).parent.mkdir(parents=True, exist_ok=True)
            (Path(d) / path).write_text(old)
        run("add", "--", *files)
        for path, (_, new) in files.items():
            (Path(d) / path).write_text(new)
        out = run("diff", "--no-color", "--no-ext-diff", *args)
    # Git's `index OLD..NEW` line is left out: its blob hashes change with any edit anywhere in
    # the file, which would make every such edit a stale transcript, and say nothing to a reader.
    out = re.sub(r"(?m)^index [0-9a-f]+\.\.[0-9a-f]+(?: \d+)?\n", "", out)
    if not out:
        fail(f"`{command}` would show no change")
    return f"$ {command}\n{out}"


def excerpt(diff):
    """Each file's diff cut to its headers and the first EXCERPT lines, with what was left out."""
    parts = re.split(r"(?m)^(?=diff --git )", diff)
    out = [parts[0]]
    for part in parts[1:]:
        lines = part.splitlines(keepends=True)
        head = next(i for i, line in enumerate(lines) if line.startswith("+++ ")) + 1
        body = lines[head:]
        out += lines[:head] + body[:EXCERPT]
        if len(body) > EXCERPT:
            out.append(f"… ({len(body) - EXCERPT} more lines of this file's diff)\n")
    return "".join(out)


def unswitched_env():
    """This process's environment without the stub proof's switches: the library's own code."""
    return {k: v for k, v in os.environ.items() if k not in ("UAS_STUB", "UAS_WRONG")}


def answer(exercise, env_name, figures):
    """`$ scripts/answer.sh EXERCISE` and what it prints, run on the copy's program; its exit code."""
    env = unswitched_env()
    env.update(UAS_ANSWER_EXAMPLES=str(BIN), CARGO_TARGET_DIR=str(figures))
    if env_name:
        env[env_name] = exercise
    p = subprocess.run(["bash", "scripts/answer.sh", exercise], cwd=ROOT, env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    return f"$ scripts/answer.sh {exercise}\n" + scrub(p.stdout.decode(), figures), p.returncode


def indented(text, indent):
    """Text's lines after the first indented by `indent` (the first goes where the old text was)."""
    lines = text.strip("\n").split("\n")
    return "\n".join([lines[0]] + [indent + line if line.strip() else "" for line in lines[1:]])


def student_files(stub, wrong):
    """The function's file as a student would have it: (stubbed source, wrong source)."""
    path = ROOT / stub["file"]
    source = path.read_text()
    where = f"{stub['file']} (row of {stub['exercise']})"
    start, end = stub_proof.body_range(source, stub["function"], where)
    body_lines = [line for line in source[start:end].split("\n") if line.strip()]
    indent = re.match(r"[ \t]*", body_lines[0]).group(0) if body_lines else "    "
    closing = source[source.rfind("\n", 0, end) + 1:end]
    # The book's include anchors inside the body stay (a student replaces the code, not them).
    anchors = "".join(line + "\n" for line in body_lines if re.match(r"\s*// ANCHOR(_END)?:", line))
    stubbed = (source[:start] + "\n" + anchors + indent + indented(stub["stub"], indent) + "\n"
               + closing + source[end:])
    at = stub_proof.wrong_site(source, wrong, f"{stub['file']} (wrong version of {stub['exercise']})")
    line_start = source.rfind("\n", 0, at) + 1
    line_indent = re.match(r"[ \t]*", source[line_start:]).group(0)
    mistaken = source[:at] + indented(wrong["with"], line_indent) + source[at + len(wrong["replace"]):]
    return source, stubbed, mistaken


def student_flow(figures):
    """{file name: transcript} of a student's check, for each [[wrong]] row."""
    exercises = [f.stem for f in sorted((ROOT / "examples").glob("*.rs")) if (ROOT / f"snapshots/{f.stem}.snap").is_file()]
    stubs, wrongs = stub_proof.read_table(TABLE, exercises)
    by_name = {r["exercise"]: r for r in stubs}
    out = {}
    for w in wrongs:
        e = w["exercise"]
        original, stubbed, mistaken = student_files(by_name[e], w)
        file = by_name[e]["file"]
        for kind, source, switch, want in (("stub", stubbed, "UAS_STUB", 1), ("wrong", mistaken, "UAS_WRONG", 1)):
            shown, code = answer(e, switch, figures)
            if code != want or f"✘ {e}:" not in shown:
                fail(f"the {kind} version of {e} does not fail its answer check (exit code {code}): "
                     f"the transcript would show no mistake; change its row in {TABLE.relative_to(ROOT)}\n{shown}")
            out[f"{e}.{kind}.txt"] = git_diff({file: (original, source)}, ["--", "src/"], "git diff src/") + shown
        shown, code = answer(e, None, figures)
        if code != 0 or f"✔ {e}:" not in shown:
            fail(f"the library's own {e} does not pass its answer check (exit code {code}): the pinned "
                 f"answers are not those of the data and code as they are (scripts/regenerate.sh writes them)\n{shown}")
        out[f"{e}.restored.txt"] = "$ git checkout -- src/\n" + shown
    return out


def edit_line(text, lines, key, value, where):
    """Text with the value of the `key = ...` line among line numbers `lines` replaced."""
    rows = text.split("\n")
    hits = [i for i in lines if re.match(rf"\s*{key}\s*=", rows[i])]
    if len(hits) != 1:
        fail(f"{where}: expected one `{key} = …` line, found {len(hits)}")
    i = hits[0]
    m = re.match(rf"(\s*{key}\s*=\s*)([^#]*?)(\s*(?:#.*)?)$", rows[i])
    rows[i] = m.group(1) + value + m.group(3)
    return "\n".join(rows)


def number(x):
    """x as the data files write it: 4.4, 2.0."""
    return repr(float(round(x, 9)))


def instructor_flow(figures):
    """{file name: transcript} of an instructor's data change, regenerated answers and their diff."""
    graph_file, quintic_file = "examples/data/course-graph.toml", "examples/data/quintic.toml"
    graph_text, quintic_text = (ROOT / graph_file).read_text(), (ROOT / quintic_file).read_text()
    graph = tomllib.loads(graph_text)
    edges = graph.get("edge", [])
    out_of_start = [i for i, e in enumerate(edges) if graph["start"] in e["between"]]
    if not out_of_start:
        fail(f"{graph_file}: no [[edge]] touches the start {graph['start']}: the instructor's example "
             "in scripts/transcripts.py needs one")
    k = min(out_of_start, key=lambda i: edges[i]["cost"])
    rows = graph_text.split("\n")
    heads = [i for i, line in enumerate(rows) if line.strip() == "[[edge]]"] + [len(rows)]
    if len(heads) != len(edges) + 1:
        fail(f"{graph_file}: {len(edges)} edges but {len(heads) - 1} `[[edge]]` lines")
    new_graph = edit_line(graph_text, range(heads[k], heads[k + 1]), "cost", number(2 * edges[k]["cost"]),
                          f"{graph_file}, edge {edges[k]['between']}")
    want = tomllib.loads(graph_text)
    want["edge"][k]["cost"] = float(number(2 * edges[k]["cost"]))
    quintic = tomllib.loads(quintic_text)
    first_table = next((i for i, line in enumerate(quintic_text.split("\n")) if line.startswith("[")), None)
    new_quintic = edit_line(quintic_text, range(0, first_table or len(quintic_text.split("\n"))), "duration",
                            number(2 * quintic["duration"]), quintic_file)
    want_q = dict(quintic, duration=float(number(2 * quintic["duration"])))
    if tomllib.loads(new_graph) != want or tomllib.loads(new_quintic) != want_q:
        fail("the scratch edit of the data changed more than one cost and the duration (a bug of scripts/transcripts.py)")
    out = {"instructor.data.txt": git_diff({graph_file: (graph_text, new_graph), quintic_file: (quintic_text, new_quintic)},
                                           ["--", "examples/data/"], "git diff examples/data/")}

    answers = {}
    with tempfile.TemporaryDirectory() as d:
        for name, flag, data_file, text in (("dijkstra_trace", "--graph", graph_file, new_graph),
                                            ("quintic", "--data", quintic_file, new_quintic)):
            data = Path(d) / Path(data_file).name
            data.write_text(text)
            p = subprocess.run([str(BIN / name), flag, str(data), "--figures", str(figures / "instructor")],
                               capture_output=True, env=unswitched_env())
            if p.returncode != 0:
                fail(f"{name} {flag} (the changed {data_file}) stops with exit code {p.returncode}:\n"
                     + scrub(p.stderr.decode(errors="replace"), Path(d)))
            pinned = (ROOT / f"snapshots/{name}.snap").read_text()
            header = "".join(pinned.splitlines(keepends=True)[:3])
            answers[f"snapshots/{name}.snap"] = (pinned, header + p.stdout.decode())
    paths = sorted(answers)
    out["instructor.answers.txt"] = excerpt(git_diff(answers, ["--", *paths], "git diff " + " ".join(paths)))
    return out


def generate():
    stamp = WORK / "source.stamp"
    if not stamp.is_file() or stamp.read_text().strip() != stub_proof.source_stamp(ROOT):
        fail("the stub proof's copy (target/stub-proof/tree) is not built from src/, examples/, ... as they "
             "are now: run scripts/stub_proof.sh --build-only (or scripts/stub_proof.sh) first")
    figures = Path(tempfile.mkdtemp(prefix="uas-transcripts-"))
    try:
        return {**student_flow(figures), **instructor_flow(figures)}
    finally:
        shutil.rmtree(figures, ignore_errors=True)


def main():
    mode = sys.argv[1:]
    if mode not in (["--check"], ["--write"]):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        sys.exit(2)
    t0 = time.time()
    made = generate()
    for name, text in made.items():
        if "````" in text:
            fail(f"{name} holds a run of four backticks: the pages include the transcripts in "
                 "````console blocks, which would end there")
    if mode == ["--write"]:
        FLOWS.mkdir(parents=True, exist_ok=True)
        for old in FLOWS.glob("*.txt"):
            if old.name not in made:
                old.unlink()
        for name, text in made.items():
            (FLOWS / name).write_text(text)
        print(f"transcripts: {len(made)} files written into snapshots/flows/ ({time.time() - t0:.1f}s)")
        return
    problems = []
    for name, text in made.items():
        path = FLOWS / name
        rel = path.relative_to(ROOT)
        if not path.is_file():
            problems.append(f"{rel} is missing (the programs print it now)")
            continue
        old = path.read_text()
        if old != text:
            diff = list(difflib.unified_diff(old.splitlines(), text.splitlines(), f"{rel} (as it is)",
                                             f"{rel} (the programs now)", n=0, lineterm=""))
            shown = "\n".join("    " + line for line in diff[:8]) + ("\n    …" if len(diff) > 8 else "")
            problems.append(f"{rel} differs from what the programs print now:\n{shown}")
    for path in sorted(FLOWS.glob("*.txt")):
        if path.name not in made:
            problems.append(f"{path.relative_to(ROOT)} is made by nothing (no flow writes it)")
    for p in problems:
        print(f"transcripts: {p}")
    if problems:
        print(f"transcripts: the pages' transcripts are stale ({len(problems)} of snapshots/flows/). Refresh them with {REFRESH}")
        sys.exit(1)
    print(f"transcripts: the {len(made)} transcripts of snapshots/flows/ are what the programs print "
          f"({time.time() - t0:.1f}s)")


if __name__ == "__main__":
    main()
