"""The class edition: the workbook handed out to a class without the answers of its graded tasks.

    python3 scripts/class_edition.py CONFIG OUT     write the edition into OUT (a new git repository);
                                                    scripts/class.sh edition CONFIG OUT calls this
    python3 scripts/class_edition.py --leaks OUT    (in the instructor's tree) the graded pinned
                                                    lines found anywhere in the edition OUT: none
    python3 scripts/class_edition.py --compare EXERCISE PRINTED STATUS
                                                    (scripts/answer.sh in an edition, for a graded
                                                    answer: which line of PRINTED differs)
    python3 scripts/class_edition.py --triage LOG   (scripts/check.sh in an edition) the failed tests
                                                    of a cargo test log: only those that wait for a
                                                    graded task still blank, or need the key?
    python3 scripts/class_edition.py --placeholders EXAMPLE DIR LOG   (scripts/figures.sh in an
                                                    edition) placeholder figures for a program that
                                                    waits for a graded task
    python3 scripts/class_edition.py --self-test

CONFIG is the instructor's small TOML file (see class.example.toml):

    [class]
    name = "UAS, spring 2027"
    salt = "a long random string of the instructor's, one per class"
    graded = ["hamilton_product", "stack_push", ...]      # tasks of exercises.toml

The edition is the instructor's tracked files, except that
  - each graded task's function body is `todo!("TASK")` (as `scripts/task.sh start` writes it),
    its doc comment, the task, kept;
  - the pinned answers that go through a graded task (`shows_in`: snapshots/EXERCISE.snap and its
    variants, EXERCISE.json.snap, EXERCISE_*.snap, and any test-only snapshot that repeats one of
    their lines) hold one salted digest per line instead of the line:
        ---
        graded-salt: SALT
        ---
        graded 4f2a9c0e1b2d3a4f                 (sha256(SALT \\n FILE \\n LINE \\n TEXT), 16 hex digits)
    so the student's check (scripts/task.sh check, cargo test) still says which line differs,
    but the edition never shows a value;
  - the book shows a "graded" box where a page includes such an answer or a transcript that
    quotes it, and "(graded)" where its prose takes a value from it ({{#value}});
  - class/edition.toml records the class, the graded tasks, the digested snapshots and the
    figures their programs draw (scripts/check.sh and figures.sh read it: a graded task still
    blank is "not started", not a failure).
Ungraded tasks keep their answers. A digest hides a value from reading; a short line could be
found by trying every candidate through the salt, so the grade is the grader's
(scripts/grade.py), which compares with the instructor's own key, never the edition's digests.
"""

import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import task  # noqa: E402  (the table, and the one way to blank a body: task.blank)

SALT_HEADER = "graded-salt: "
DIGEST = re.compile(r"^graded [0-9a-f]{16}$")
EDITION = Path("class") / "edition.toml"
# A line that could be any answer's (a header, a rule, a word): not evidence that a test-only
# snapshot repeats a graded answer. Evidence is a line with a digit, at least this long.
DISTINCTIVE = 12
# Examples behind a cargo feature draw no figure (scripts/figures.sh, FEATURE_EXAMPLES).
FEATURE_EXAMPLES = {"crazyflie"}


class ConfigError(Exception):
    """A problem with the instructor's CONFIG: printed with its file and field, exit code 2."""


# ---- digests ----------------------------------------------------------------------------------

def line_digest(salt, file_name, number, line):
    """The digest of line `number` (1-based, of the snapshot's body) of snapshots/`file_name`."""
    text = f"{salt}\n{file_name}\n{number}\n{line}"
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def digest_snapshot(salt, file_name, text):
    """A snapshot's text with its body as digests (its three header lines replaced)."""
    body = text.split("\n")[3:]
    while body and body[-1].strip() == "":
        body.pop()
    lines = [f"graded {line_digest(salt, file_name, i, line)}" for i, line in enumerate(body, 1)]
    return "---\n" + SALT_HEADER + salt + "\n---\n" + "\n".join(lines) + "\n"


def read_digests(text):
    """(salt, [digest]) of a digested snapshot's text, or None for an ordinary snapshot."""
    lines = text.split("\n")
    if len(lines) < 3 or lines[0] != "---" or not lines[1].startswith(SALT_HEADER):
        return None
    body = [l for l in lines[3:] if l.strip()]
    return lines[1][len(SALT_HEADER):], [l.split()[1] for l in body]


def compare_digests(file_name, text, printed):
    """None if `printed` (lines) is the answer the digests pin, else (line number, what): the
    first line that differs, counted in the program's output."""
    salt, digests = read_digests(text)
    printed = list(printed)
    while printed and printed[-1].strip() == "":
        printed.pop()
    for i, (want, line) in enumerate(zip(digests, printed), 1):
        if line_digest(salt, file_name, i, line) != want:
            return i, "differs from the graded answer"
    if len(printed) != len(digests):
        return min(len(printed), len(digests)) + 1, f"{len(printed)} lines where the graded answer has {len(digests)}"
    return None


# ---- what is graded ---------------------------------------------------------------------------

def load_config(path, table):
    where = str(path)
    try:
        data = tomllib.loads(Path(path).read_text())
    except OSError as e:
        raise ConfigError(f"{where}: cannot read the class file: {e.strerror}")
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{where}: not TOML: {e}")
    c = data.get("class")
    if not isinstance(c, dict):
        raise ConfigError(f"{where}: no [class] table: write [class] with name, salt and graded (see class.example.toml)")
    for key, kind in (("name", str), ("salt", str), ("graded", list)):
        if not isinstance(c.get(key), kind):
            raise ConfigError(f"{where}: [class] `{key}` is missing or not a {kind.__name__} (see class.example.toml)")
    if len(c["salt"]) < 16 or "\n" in c["salt"]:
        raise ConfigError(f"{where}: [class] `salt` must be one line of at least 16 characters, the class's own secret")
    if not c["graded"]:
        raise ConfigError(f"{where}: [class] `graded` names no task")
    for name in c["graded"]:
        if name not in table:
            raise ConfigError(f"{where}: [class] `graded`: no task called '{name}' in exercises.toml "
                              f"(scripts/task.sh list shows them)")
    if len(set(c["graded"])) != len(c["graded"]):
        raise ConfigError(f"{where}: [class] `graded` names a task twice")
    return c["name"], c["salt"], list(c["graded"])


def snapshot_files(root):
    return sorted(p.name for p in (root / "snapshots").glob("*.snap"))


def exercise_of(file_name, exercises):
    """The exercise a snapshot file belongs to: the longest exercise name it starts with."""
    base = file_name[:-len(".snap")]
    best = None
    for e in exercises:
        if base == e or base.startswith(e + ".") or base.startswith(e + "_"):
            if best is None or len(e) > len(best):
                best = e
    return best


def graded_snapshots(root, table, graded):
    """{snapshot file: why} of the snapshots the edition digests."""
    exercises = [p.stem for p in (root / "examples").glob("*.rs")]
    graded_ex = {e for name in graded for e in table[name]["shows_in"]}
    files = snapshot_files(root)
    chosen = {}
    for f in files:
        e = exercise_of(f, exercises)
        if e in graded_ex:
            chosen[f] = f"an answer of {e}, which graded tasks show in"
    text = {f: (root / "snapshots" / f).read_text().split("\n")[3:] for f in files}
    public = {l for f in files if f not in chosen and exercise_of(f, exercises) is not None for l in text[f]}
    secret = {l for f in chosen for l in text[f] if distinctive(l) and l not in public}
    for f in files:
        if f in chosen or exercise_of(f, exercises) is not None:
            continue
        shared = [l for l in text[f] if l in secret]
        if shared:
            chosen[f] = f"a test's snapshot that repeats a graded line ({shared[0].strip()[:40]}…)"
    return chosen


def distinctive(line):
    return len(line.strip()) >= DISTINCTIVE and any(ch.isdigit() for ch in line)


def secret_lines(root, table, graded, chosen=None):
    """The graded pinned lines the edition must not contain: the distinctive lines of the
    digested snapshots that no answer the edition keeps also prints."""
    chosen = chosen if chosen is not None else graded_snapshots(root, table, graded)
    files = snapshot_files(root)
    public = {l.strip() for f in files if f not in chosen
              for l in (root / "snapshots" / f).read_text().split("\n")[3:]}
    out = set()
    for f in chosen:
        for l in (root / "snapshots" / f).read_text().split("\n")[3:]:
            if distinctive(l) and l.strip() not in public:
                out.add(l.strip())
    return out


# ---- the book ---------------------------------------------------------------------------------

INCLUDE = re.compile(r"\{\{#include\s+([^}\s:]+)(?::[^}]*)?\}\}")
VALUE = re.compile(r"\{\{#value\s+(\S+)[^}]*\}\}")


def graded_box(exercises):
    runs = " · ".join(f"`scripts/answer.sh {e}`" for e in sorted(exercises))
    return ("> [!NOTE]\n"
            "> **Graded in this class.** This output is your program's, once you have written the graded task"
            " it goes through: " + runs + " runs it and says which of its lines differ from the key, without "
            "showing the key.\n")


def rewrite_page(text, page_dir, hidden):
    """A page with every include of a hidden file (snapshot or transcript, path → exercises) as a
    graded box and every {{#value}} from one as "(graded)". Returns (text, changed)."""
    def target(path):
        return (page_dir / path).resolve()

    lines = text.split("\n")
    out, changed, i = [], False, 0
    while i < len(lines):
        line = lines[i]
        m = INCLUDE.search(line)
        if m and target(m.group(1)) in hidden:
            exercises = hidden[target(m.group(1))]
            # The block around the include: a fenced code block, or an explorer's <script>, which
            # goes (the text trace's box says what to run).
            script = False
            if out and (out[-1].lstrip().startswith("```") or out[-1].lstrip().startswith("<script")):
                script = out.pop().lstrip().startswith("<script")
                close = "</script>" if script else "```"
                j = i + 1
                while j < len(lines) and not lines[j].strip().startswith(close):
                    j += 1
                i = j + 1
            else:
                i += 1
            changed = True
            if not script:
                out.extend(graded_box(exercises).rstrip("\n").split("\n"))
            continue
        out.append(line)
        i += 1
    text = "\n".join(out)

    def value(m):
        nonlocal changed
        if target(m.group(1)) not in hidden:
            return m.group(0)
        changed = True
        before = text[:m.start()].split("\n")[-1]
        return r"\boxed{?}" if before.count("$") % 2 == 1 else "*(graded)*"
    text = VALUE.sub(value, text)
    return text, changed


# ---- the edition ------------------------------------------------------------------------------

def tracked_files(root):
    r = subprocess.run(["git", "ls-files", "-z"], cwd=root, capture_output=True, text=True, check=True)
    return [f for f in r.stdout.split("\0") if f]


def figures_of(root, exercises):
    """{exercise: [figure file]} of what each exercise's program draws (the instructor's build)."""
    subprocess.run(["cargo", "build", "--examples"], cwd=root, check=True)  # (its progress shows)
    target = Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    out = {}
    for e in sorted(exercises):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([str(target / "debug" / "examples" / e), "--figures", d], cwd=root,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
            out[e] = sorted(os.listdir(d))
    return out


def write_edition(config, out, root=ROOT, progress=print):
    table = task.load_table(root / "exercises.toml")
    name, salt, graded = load_config(config, table)
    out = Path(out)
    if out.exists() and any(out.iterdir()):
        raise ConfigError(f"{out}: the folder exists and is not empty: name a new one")
    chosen = graded_snapshots(root, table, graded)
    exercises = [p.stem for p in (root / "examples").glob("*.rs")]
    graded_ex = sorted({e for t in graded for e in table[t]["shows_in"]})
    progress(f"class edition '{name}': {len(graded)} graded tasks, showing in {', '.join(graded_ex)}")
    for f, why in sorted(chosen.items()):
        progress(f"  digests for snapshots/{f}: {why}")

    progress("  copying the tracked files")
    for f in tracked_files(root):
        src, dst = root / f, out / f
        if not src.is_file():
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)

    for t in graded:
        row = table[t]
        path = out / row["file"]
        path.write_text(task.blank(path.read_text(), row))
        progress(f"  blank: fn {row['function']} in {row['file']} (task {t})")
    for f in chosen:
        p = out / "snapshots" / f
        p.write_text(digest_snapshot(salt, f, p.read_text()))

    # Transcripts (snapshots/flows/) that quote a digested answer's lines go too.
    secret = secret_lines(root, table, graded, chosen)
    hidden = {}
    for f in chosen:
        e = exercise_of(f, exercises) or f.split(".")[0]
        hidden[(root / "snapshots" / f).resolve()] = {e} & set(exercises) or {e}
    for flow in sorted((root / "snapshots" / "flows").glob("*.txt")):
        lines = {l.strip() for l in flow.read_text().split("\n")}
        if lines & secret:
            e = flow.name.split(".")[0]
            hidden[flow.resolve()] = {e} if e in exercises else set(graded_ex)
            (out / "snapshots" / "flows" / flow.name).write_text(
                "(graded in this class: this transcript quoted the key)\n")
            progress(f"  transcript snapshots/flows/{flow.name}: quotes a graded line, replaced")

    pages = 0
    for page in sorted((root / "book" / "src").rglob("*.md")):
        text = page.read_text()
        new, changed = rewrite_page(text, page.parent, hidden)
        if changed:
            (out / page.relative_to(root)).write_text(new)
            pages += 1
    progress(f"  {pages} pages show graded boxes instead of the graded answers")

    # Of every program: an ungraded one may go through a graded task too, and wait for it.
    progress("  the figures each program draws, for the edition's placeholders (a minute or two) …")
    figures = figures_of(root, [e for e in exercises if e not in FEATURE_EXAMPLES])
    (out / "class").mkdir(exist_ok=True)
    edition = ["# Written by scripts/class_edition.py: this repository is a class edition.",
               "[class]", f"name = {json.dumps(name)}", f"salt = {json.dumps(salt)}",
               f"graded = {json.dumps(graded)}",
               f"digested = {json.dumps(sorted(chosen))}",
               "", "[figures]"]
    edition += [f"{e} = {json.dumps(fs)}" for e, fs in figures.items()]
    (out / EDITION).write_text("\n".join(edition) + "\n")

    subprocess.run(["git", "init", "-q", "-b", "main"], cwd=out, check=True)
    subprocess.run(["git", "add", "-A"], cwd=out, check=True)
    subprocess.run(["git", "-c", "user.name=class edition", "-c", "user.email=class@localhost",
                    "commit", "-q", "-m", f"Class edition: {name}"], cwd=out, check=True)
    leaks = find_leaks(out, root, table, graded)
    if leaks:
        raise ConfigError("the edition still shows graded lines:\n" + "\n".join(leaks[:10]))
    progress(f"class edition written to {out}: no graded pinned line in it")
    return 0


def find_leaks(edition, root=ROOT, table=None, graded=None):
    """Where the edition shows a graded pinned line: ["FILE: LINE", …] (every file, git-tracked
    or not, except .git/ and target/)."""
    table = table or task.load_table(root / "exercises.toml")
    if graded is None:
        graded = tomllib.loads((Path(edition) / EDITION).read_text())["class"]["graded"]
    secret = secret_lines(root, table, graded)
    found = []
    for dirpath, dirnames, filenames in os.walk(edition):
        dirnames[:] = [d for d in dirnames if d not in (".git", "target", "node_modules", ".tools")]
        for f in filenames:
            p = Path(dirpath) / f
            try:
                text = p.read_text()
            except (UnicodeDecodeError, OSError):
                continue
            for line in text.split("\n"):
                if line.strip() in secret:
                    found.append(f"{p.relative_to(edition)}: {line.strip()}")
                    break
    return found


def compare_command(exercise, printed_file, status):
    """scripts/answer.sh in a class edition, for a graded answer: exit 0 if it is the key's."""
    snapshot = ROOT / "snapshots" / f"{exercise}.snap"
    printed = Path(printed_file).read_text().split("\n")
    differs = compare_digests(snapshot.name, snapshot.read_text(), printed)
    if differs is None and status == "0":
        print(f"✔ {exercise}: the answer is the graded one (snapshots/{exercise}.snap holds its digests)")
        return 0
    if differs is None:
        print(f"✘ {exercise}: the answer is the graded one, but the program stopped with exit code {status}")
        return 1
    line, what = differs
    print(f"✘ {exercise}: line {line} {what} (graded in this class: the edition holds digests of the "
          "key's lines, not the lines)")
    if line <= len(printed):
        print(f"  yours: {printed[line - 1]}")
    if status != "0":
        print(f"  the program stopped with exit code {status} (its message is above)")
    return 1


# ---- the edition's own check command ------------------------------------------------------------

FAILED_TEST = re.compile(r"^---- (.+?) stdout ----\n(.*?)(?=^---- .+? stdout ----$|^failures:$|\Z)", re.M | re.S)
RESULT = re.compile(r"^test result: (?:ok|FAILED)\. (\d+) passed; (\d+) failed", re.M)
NEEDS_THE_KEY = "[graded: needs the key]"


def triage(log_text, graded):
    """(ok, lines to print) for `cargo test --no-fail-fast`'s output in a class edition: every
    failed test must wait for a graded task still blank (its todo!() panicked) or need the key
    (tests/common's NEEDS_THE_KEY); any other failure, or a build that failed, is a failure."""
    failed = [(m.group(1), m.group(2)) for m in FAILED_TEST.finditer(log_text)]
    counted = sum(int(m.group(2)) for m in RESULT.finditer(log_text))
    waiting, key, other = {}, [], []
    for test, text in failed:
        task_name = next((t for t in graded if f"not yet implemented: {t}" in text), None)
        if task_name:
            waiting.setdefault(task_name, []).append(test)
        elif NEEDS_THE_KEY in text:
            key.append(test)
        else:
            other.append(test)
    lines = [f"class edition: {len(failed)} tests did not pass, of which"]
    for t in graded:
        lines.append(f"  · {t}: not started ({len(waiting.get(t, []))} tests wait for it)")
    lines.append(f"  · {len(key)} need the text of a graded answer, which only the instructor's key holds")
    ok = True
    if other:
        ok = False
        lines.append(f"  ✘ {len(other)} failed for another reason: {', '.join(other[:10])}")
    if counted != len(failed):
        ok = False
        lines.append(f"  ✘ the test binaries report {counted} failures where {len(failed)} are shown: "
                     "a binary that did not build or stopped?")
    if re.search(r"^error(\[E\d+\])?: (?!(?:doc)?test failed, to rerun|\d+ targets? failed)", log_text, re.M):
        ok = False
        lines.append("  ✘ a build failed (the compiler's error is above)")
    return ok, lines


PLACEHOLDER = """<svg xmlns="http://www.w3.org/2000/svg" width="640" height="160" viewBox="0 0 640 160">
<rect x="1" y="1" width="638" height="158" fill="#f6f6f6" stroke="#999" stroke-dasharray="6 4"/>
<text x="320" y="62" font-family="sans-serif" font-size="18" text-anchor="middle">Graded in this class: your program draws this figure</text>
<text x="320" y="98" font-family="monospace" font-size="14" text-anchor="middle">cargo run --example {example} -- --figures book/src/figures</text>
<text x="320" y="126" font-family="sans-serif" font-size="13" text-anchor="middle">(once {tasks} is written)</text>
</svg>
"""


def placeholders(example, folder, log_file):
    """scripts/figures.sh in a class edition: if `example` stopped at a graded task's todo!(),
    draws a placeholder for each figure it would have drawn and exits 0; else exits 1."""
    edition = tomllib.loads((ROOT / EDITION).read_text())
    log = Path(log_file).read_text(errors="replace")
    tasks = [t for t in edition["class"]["graded"] if f"not yet implemented: {t}" in log]
    if not tasks:
        return 1
    for f in edition.get("figures", {}).get(example, []):
        text = "{}\n" if f.endswith(".json") else PLACEHOLDER.format(example=example, tasks=", ".join(tasks))
        (Path(folder) / f).write_text(text)
    print(f"{example}: waits for graded task {', '.join(tasks)}: placeholder figures drawn", file=sys.stderr)
    return 0


def triage_command(log_file):
    edition = tomllib.loads((ROOT / EDITION).read_text())["class"]
    ok, lines = triage(Path(log_file).read_text(errors="replace"), edition["graded"])
    print("\n".join(lines))
    return 0 if ok else 1


# ---- self-test ----------------------------------------------------------------------------------

def self_test():
    salt = "a salt of the class, long enough"
    snap = "---\nsource: tests/x.rs\n---\nstep 1 take s0\nstep 2 take s4\n"
    d = digest_snapshot(salt, "x.snap", snap)
    assert read_digests(d)[0] == salt and len(read_digests(d)[1]) == 2, d
    assert "take" not in d
    assert compare_digests("x.snap", d, ["step 1 take s0", "step 2 take s4", ""]) is None
    assert compare_digests("x.snap", d, ["step 1 take s0", "step 2 take s5"])[0] == 2
    assert compare_digests("x.snap", d, ["step 1 take s0"])[0] == 2
    assert compare_digests("y.snap", d, ["step 1 take s0", "step 2 take s4"])[0] == 1, "the file name is salted in"
    assert read_digests(snap) is None
    hidden = {Path("/b/snapshots/x.snap"): {"x"}}
    page = "a\n```text\n{{#include ../snapshots/x.snap:4:}}\n```\nIt takes {{#value ../snapshots/x.snap \"s0\"}} and $g = {{#value ../snapshots/x.snap \"g\"}}$.\n"
    new, changed = rewrite_page(page, Path("/b/book"), hidden)
    assert changed and "{{#include" not in new and "Graded in this class" in new, new
    assert "*(graded)*" in new and r"\boxed{?}" in new, new
    page = '<script type="application/json">\n{{#include ../snapshots/x.snap:4:}}\n</script>\nok\n'
    new, _ = rewrite_page(page, Path("/b/book"), hidden)
    assert new == "ok\n", new
    log = ("---- a::waits stdout ----\nthread 'a' panicked at src/x.rs:3:5:\nnot yet implemented: t1\n\n"
           "---- a::key stdout ----\n[graded: needs the key] reads x\n\nfailures:\n    a::waits\n\n"
           "test result: FAILED. 3 passed; 2 failed; 0 ignored\n")
    assert triage(log, ["t1", "t2"])[0], triage(log, ["t1", "t2"])
    assert not triage(log, ["t2"])[0], "a todo!() of an ungraded task is a failure"
    assert not triage(log.replace("2 failed", "3 failed"), ["t1"])[0], "a failure not shown"
    assert not triage(log + "error[E0308]: mismatched types\n", ["t1"])[0], "a build error"
    for summary in ("error: test failed, to rerun pass `--lib`", "error: doctest failed, to rerun pass `--doc`",
                    "error: 18 targets failed:", "error: 1 target failed:"):
        assert triage(log + summary + "\n", ["t1"])[0], f"cargo's summary of failed tests: {summary}"
    print("class edition: self-test passes (digests, their comparison, the page rewrites, the triage)")
    return 0


def main(argv):
    try:
        if argv[:1] == ["--self-test"]:
            return self_test()
        if argv[:1] == ["--leaks"] and len(argv) == 2:
            leaks = find_leaks(Path(argv[1]))
            for l in leaks:
                print(l)
            print(f"{len(leaks)} files of {argv[1]} show a graded pinned line")
            return 1 if leaks else 0
        if argv[:1] == ["--placeholders"] and len(argv) == 4:
            return placeholders(*argv[1:])
        if argv[:1] == ["--triage"] and len(argv) == 2:
            return triage_command(argv[1])
        if argv[:1] == ["--compare"] and len(argv) == 4:
            return compare_command(*argv[1:])
        if len(argv) != 2 or argv[0].startswith("-"):
            print(__doc__.split("\n\n")[1], file=sys.stderr)
            return 2
        return write_edition(Path(argv[0]), Path(argv[1]))
    except (ConfigError, task.TaskError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
