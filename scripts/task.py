"""The student's commands for the tasks of exercises.toml (run through scripts/task.sh).

    scripts/task.sh list                 the tasks, by chapter, with their pages
    scripts/task.sh start NAME           the task's function body becomes todo!(); its doc comment is the task
    scripts/task.sh check NAME [--show]  the verdict: its named checks first, then the pinned answers
                                         it shows in (--show prints the pinned lines that differ)
    scripts/task.sh status               every task: solved, wrong or not started
    scripts/task.sh watch NAME           check again on every save of the task's file
    scripts/task.sh reset NAME           the library's version back
    python3 scripts/task.py --check-table   (the check command) the table against the code, the
                                         named checks, the pages and the exercises
    python3 scripts/task.py --self-test     (the check command, first) that --check-table fails
                                         on each kind of disagreement

A task's named checks are the module `NAME` of tests/tasks/CHAPTER.rs (`cargo test --test tasks
NAME::`): small inputs worked by hand, each failure saying in the task's words what is wrong.
Only when they all pass are the study programs that go through the function run and compared
with their pinned answers (snapshots/EXERCISE.snap), line by line, as scripts/answer.sh does; a
difference names the line and the quantity, and shows the pinned value only with --show.

`start` keeps the library's body in .tasks/NAME.rs (git-ignored) and `reset` puts it back, so a
task can be started, tried and reset as often as wanted; nothing here writes a snapshot. The
checks and the study programs are built with the dev profile as it stands (our crate at opt-level
1), so both link one build of the library: after an edit it is rebuilt once, in a few seconds, and
the studies run about five times faster than unoptimised (min_snap_hoops: 2 s against 11 s).
"""

import hashlib
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import stub_proof  # noqa: E402  (one reader of a Rust function's body: stub_proof.body_range)

TABLE = ROOT / "exercises.toml"
SAVED = ROOT / ".tasks"
VERDICTS = ROOT / "target" / "tasks" / "verdicts.json"
KEYS = ("name", "chapter", "page", "file", "function", "shows_in", "stub", "hint")
TODO = "todo!("
# A chapter's library module, where it is not named as the chapter (README, Layout: `mission`
# for the Simulation chapter, whose pages, tests and named checks say `simulation`).
MODULE = {"simulation": "mission"}
# The shared rooms the flying chapters' studies stand on (README, Layout): a task's function may
# live there too when its chapter's study is what reads it (the hoop gap of the Hardware chapter
# is world geometry, src/world/hoops.rs).
SHARED_ROOMS = ("world", "sim")


class TaskError(Exception):
    """A problem with the table or a command's argument: printed, exit code 2."""


def load_table(path=None):
    path = path or TABLE
    try:
        data = tomllib.loads(path.read_text())
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise TaskError(f"{path.relative_to(ROOT)}: {e}")
    rows = data.get("task", [])
    for i, row in enumerate(rows, 1):
        for key in KEYS:
            if key not in row:
                raise TaskError(f"{path.relative_to(ROOT)}: task {i} ({row.get('name', '?')}) has no `{key}`")
    return {row["name"]: row for row in rows}


def task(name, table=None):
    table = table if table is not None else load_table()
    if name not in table:
        raise TaskError(f"no task called '{name}'. The tasks: {' '.join(table)} (scripts/task.sh list)")
    return table[name]


def body(row):
    """(source, start, end) of the task function's body in the work tree."""
    path = ROOT / row["file"]
    source = path.read_text()
    try:
        start, end = _body_range(source, row["function"], row["file"])
    except SystemExit:
        raise TaskError(f"{row['file']}: cannot find the one body of `fn {row['function']}` "
                        f"(task {row['name']}): was the function renamed or duplicated?")
    return source, start, end


def _body_range(source, function, where):
    # stub_proof's reader reports a problem on stderr and exits; here it is a TaskError.
    import contextlib
    import io
    with contextlib.redirect_stderr(io.StringIO()):
        return stub_proof.body_range(source, function, where)


def not_started(row):
    source, start, end = body(row)
    return TODO in source[start:end]


def body_hash(row):
    source, start, end = body(row)
    return hashlib.sha256(source[start:end].encode()).hexdigest()


def task_text(row):
    """The task paragraph of the function's doc comment (from its **Task** line on)."""
    source, start, _ = body(row)
    m = list(re.finditer(r"\bfn\s+" + re.escape(row["function"]) + r"\b", source[:start]))[-1]
    lines = source[:source.rfind("\n", 0, m.start()) + 1].splitlines()
    doc = []
    for line in reversed(lines):
        s = line.strip()
        if s.startswith("///"):
            doc.append(s[4:] if s.startswith("/// ") else s[3:])
        elif s.startswith("#[") or s.startswith("// ANCHOR") or s == "":
            if doc and s == "":
                break
            continue
        else:
            break
    doc.reverse()
    text = "\n".join(doc)
    i = text.find("**Task**")
    return text[i:] if i >= 0 else text


# ---- start, reset ---------------------------------------------------------------------------

def blank(source, row):
    """`source` (the text of the task's file) with the task function's body replaced by todo!():
    what `start` writes, and what the class edition hands out for a graded task."""
    s, e = _body_range(source, row["function"], row["file"])
    name = row["name"]
    line_start = source.rfind("\n", 0, s) + 1
    fn_line = source[line_start:s]
    indent = fn_line[:len(fn_line) - len(fn_line.lstrip())]
    # A line of the signature may be the closing `) -> T {`: indent from the `fn` line.
    m = list(re.finditer(r"^([ \t]*)(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?fn\s+" + re.escape(row["function"]) + r"\b",
                         source[:s], re.M))
    if m:
        indent = m[-1].group(1)
    inner = indent + "    "
    filler = (f"\n{inner}// Your turn: the task is the doc comment above; check it with "
              f"scripts/task.sh check {name}\n{inner}todo!(\"{name}\")\n{indent}")
    return source[:s] + filler + source[e:]


def start(name):
    row = task(name)
    source, s, e = body(row)
    if TODO in source[s:e]:
        print(f"{name} is already started: fn {row['function']} in {row['file']} says todo!(). "
              f"scripts/task.sh reset {name} brings the library's version back.")
        return 0
    SAVED.mkdir(exist_ok=True)
    saved = SAVED / f"{name}.rs"
    if not saved.exists():
        saved.write_text(source[s:e])
    (ROOT / row["file"]).write_text(blank(source, row))
    print(f"started {name}: the body of fn {row['function']} in {row['file']} is now todo!().")
    print()
    print(task_text(row))
    print()
    print(f"Write it, then: scripts/task.sh check {name}   (or scripts/task.sh watch {name}: "
          "checks on every save)")
    print(f"The library's version comes back with scripts/task.sh reset {name}.")
    return 0


def reset(name):
    row = task(name)
    saved = SAVED / f"{name}.rs"
    if not saved.exists():
        print(f"{name} was not started here: fn {row['function']} in {row['file']} is as it was "
              "(git diff shows any change of yours).")
        return 0
    source, s, e = body(row)
    (ROOT / row["file"]).write_text(source[:s] + saved.read_text() + source[e:])
    saved.unlink()
    print(f"reset {name}: fn {row['function']} in {row['file']} is the library's version again.")
    return 0


# ---- check ----------------------------------------------------------------------------------

def cargo(args, **kw):
    env = dict(os.environ, CARGO_TERM_COLOR="never")
    env.pop("CARGO_PROFILE_DEV_OPT_LEVEL", None)
    env.update(kw.pop("env", {}))
    return subprocess.run(["cargo", *args], cwd=ROOT, env=env, capture_output=True, text=True, **kw)


def first_compiler_error(stderr):
    lines = stderr.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("error"):
            block = [line]
            for more in lines[i + 1:]:
                if more.strip() == "" or more.startswith("error") or more.startswith("warning"):
                    break
                block.append(more)
            return "\n".join(block[:25])
    return "\n".join(lines[-15:])


def build_checks():
    """The tasks test binary (its path), or a TaskError with the compiler's first error."""
    r = cargo(["test", "--test", "tasks", "--no-run", "--message-format=json-render-diagnostics"])
    if r.returncode != 0:
        raise BuildFailed(first_compiler_error(r.stderr))
    for line in r.stdout.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and msg["target"]["name"] == "tasks":
            return msg["executable"]
    raise TaskError("cargo built no tasks test binary (tests/tasks.rs)")


class BuildFailed(Exception):
    pass


PANIC = re.compile(r"panicked at ([^:\n]+):(\d+):\d+:\n(.*?)(?:\nnote: |\Z)", re.S)


def run_named_checks(executable, name, timeout=60):
    """[(check, passed, message, where)] for the task's named checks."""
    try:
        r = subprocess.run([executable, f"::{name}::", "--test-threads=1", "--color=never"],
                           cwd=ROOT, capture_output=True, text=True, timeout=timeout,
                           env=dict(os.environ, RUST_BACKTRACE="0"))
    except subprocess.TimeoutExpired:
        return [("(all)", False, f"the checks did not finish in {timeout} s: does your function loop for ever?", None)]
    results = []
    for m in re.finditer(r"^test (\S+) \.\.\. (ok|FAILED)$", r.stdout, re.M):
        results.append([m.group(1), m.group(2) == "ok", "", None])
    for res in results:
        if res[1]:
            continue
        section = re.search(r"^---- " + re.escape(res[0]) + r" stdout ----\n(.*?)(?=^---- |^failures:$)", r.stdout, re.M | re.S)
        text = section.group(1) if section else ""
        p = PANIC.search(text)
        if p:
            res[2], res[3] = p.group(3).strip(), (p.group(1), int(p.group(2)))
        else:
            res[2] = text.strip()[:400]
    if not results:
        return [("(all)", False, f"no named check ran (tests/tasks/*.rs has no module {name}?)\n{r.stdout[-400:]}", None)]
    return [tuple(x) for x in results]


def short(check):
    return check.split("::")[-1].replace("_", " ")


def run_exercise(exercise, figures):
    """(exit code, printed lines, message) of the study program, built like the named checks."""
    r = cargo(["build", "--quiet", "--example", exercise])
    if r.returncode != 0:
        raise BuildFailed(first_compiler_error(r.stderr))
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    program = target / "debug" / "examples" / exercise
    try:
        p = subprocess.run([str(program), "--figures", str(figures)], cwd=ROOT, capture_output=True,
                           text=True, timeout=300, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return None, [], "did not finish in 300 s"
    return p.returncode, p.stdout.splitlines(), p.stderr


NUMBER = re.compile(r"[-−]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def quantity(pinned, printed):
    """The first quantity of two lines that differs: (the words before it, its position)."""
    a, b = NUMBER.findall(pinned), NUMBER.findall(printed)
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            m = list(NUMBER.finditer(pinned))[i]
            words = re.sub(r"\s+", " ", pinned[:m.start()]).strip()[-50:]
            return words or "the line's first number", i + 1
    if len(a) != len(b):
        return f"{len(b)} numbers where the pinned line has {len(a)}", None
    return "its words", None


def compare_answer(exercise, show, name="NAME"):
    """None if the program reproduces its pinned answer, else what differs (a few lines)."""
    with tempfile.TemporaryDirectory() as figures:
        code, printed, message = run_exercise(exercise, figures)
    return compare_printed(exercise, pinned_lines(exercise), code, printed, message, show, name)


def pinned_lines(exercise, root=None):
    """The pinned answer of an exercise: the body of snapshots/EXERCISE.snap, as lines."""
    return ((root or ROOT) / "snapshots" / f"{exercise}.snap").read_text().splitlines()[3:]


def compare_printed(exercise, pinned, code, printed, message, show, name="NAME"):
    """None if `printed` (with exit code `code`, None: it did not finish) is the pinned answer,
    else what differs: the grader (scripts/grade.py) compares what a sandbox printed this way."""
    pinned, printed = list(pinned), list(printed)
    if code is None:
        return [f"{exercise}: the program {message}: does your function loop for ever?"]
    import class_edition  # (here: it imports this module) a class edition's digests
    snapshot = ROOT / "snapshots" / f"{exercise}.snap"
    text = snapshot.read_text() if snapshot.exists() else ""
    if class_edition.read_digests(text):
        # A class edition's graded answer: which line differs, never the key's line.
        differs = class_edition.compare_digests(snapshot.name, text, printed)
        if differs is None and code == 0:
            return None
        if differs is None:
            return [f"{exercise}: the answer is the graded one but the program then stopped with exit code {code}: "
                    f"{message.strip()[-300:]}"]
        line, what = differs
        out = [f"{exercise}: line {line} {what} (this class edition keeps digests of the key, not its lines)"]
        if line <= len(printed):
            out.append(f"    yours:  {printed[line - 1]}")
        return out
    while pinned and pinned[-1].strip() == "":
        pinned.pop()
    while printed and printed[-1].strip() == "":
        printed.pop()
    for i, (a, b) in enumerate(zip(pinned, printed), 1):
        if a != b:
            words, position = quantity(a, b)
            ordinal = {1: "1st", 2: "2nd", 3: "3rd"}.get(position, f"{position}th")
            where = f"its {ordinal} number, after '{words}'" if position else words
            out = [f"{exercise}: line {i} of {len(pinned)} differs from the pinned answer, at {where}:",
                   f"    yours:  {b}"]
            if show:
                out.append(f"    pinned: {a}")
            else:
                out.append(f"    (scripts/task.sh check {name} --show prints the pinned line)")
            return out
    if len(pinned) != len(printed):
        out = [f"{exercise}: printed {len(printed)} lines where the pinned answer has {len(pinned)}"]
        if code != 0:
            out.append(f"    the program stopped with exit code {code}: {message.strip().splitlines()[-1] if message.strip() else ''}")
        return out
    if code != 0:
        return [f"{exercise}: the answer is the pinned one but the program then stopped with exit code {code}: "
                f"{message.strip()[-300:]}"]
    return None


def verdict(name, show=False, quiet=False):
    """'solved', 'wrong' or 'not started', with what the student reads printed (unless quiet)."""
    row = task(name)
    say = (lambda *a, **k: None) if quiet else print

    def progress(text):
        say(text, file=sys.stderr)
    if not_started(row):
        say(f"· {name}: not started (fn {row['function']} in {row['file']} still says todo!())")
        return "not started"
    progress(f"checking {name} …")
    try:
        executable = build_checks()
    except BuildFailed as e:
        say(f"✘ {name}: does not build. The compiler's first error:\n{e}")
        return "wrong"
    results = run_named_checks(executable, name)
    failed = [r for r in results if not r[1]]
    if failed:
        todo_elsewhere = all("not yet implemented" in r[2] for r in failed)
        say(f"✘ {name}: {len(failed)} of {len(results)} named checks fail (tests/tasks/{row['chapter']}.rs, module {name}):")
        for check, _, message, where in failed:
            own = where and where[0].replace("\\", "/").endswith(row["file"])
            if own:
                say(f"  ✘ {short(check)}: your function panicked at {where[0]}:{where[1]}: {message}")
            else:
                say(f"  ✘ {short(check)}: {message}")
        if todo_elsewhere:
            say("  (a todo!() the checks reach is still in place)")
        say(f"  hint: {row['hint']}")
        return "wrong"
    progress(f"  ✔ {len(results)} named checks pass")
    for exercise in row["shows_in"]:
        progress(f"  running {exercise} …")
        try:
            diff = compare_answer(exercise, show, name)
        except BuildFailed as e:
            say(f"✘ {name}: {exercise} does not build. The compiler's first error:\n{e}")
            return "wrong"
        if diff:
            say(f"✘ {name}: the named checks pass, but a pinned answer that goes through it differs:")
            for line in diff:
                say(f"  {line}")
            say(f"  hint: {row['hint']}")
            return "wrong"
    say(f"✔ {name}: solved: {len(results)} named checks pass, and the pinned answers of "
        f"{', '.join(row['shows_in'])} are reproduced")
    return "solved"


def remember(name, result):
    VERDICTS.parent.mkdir(parents=True, exist_ok=True)
    try:
        known = json.loads(VERDICTS.read_text())
    except (OSError, json.JSONDecodeError):
        known = {}
    known[name] = {"body": body_hash(task(name)), "verdict": result}
    VERDICTS.write_text(json.dumps(known, indent=1))


def check(name, show=False):
    result = verdict(name, show)
    remember(name, result)
    return 0 if result == "solved" else 1


def status():
    table = load_table()
    try:
        known = json.loads(VERDICTS.read_text())
    except (OSError, json.JSONDecodeError):
        known = {}
    counts = {"solved": 0, "wrong": 0, "not started": 0}
    chapter = None
    for name, row in table.items():
        if row["chapter"] != chapter:
            chapter = row["chapter"]
            print(f"{chapter}:")
        if not (SAVED / f"{name}.rs").exists() and not not_started(row):
            result, note = "not started", f"scripts/task.sh start {name}"
        elif not_started(row):
            result, note = "not started", "todo!()"
        else:
            cached = known.get(name, {})
            if cached.get("body") == body_hash(row):
                result = cached["verdict"]
            else:
                result = verdict(name, quiet=True)
                remember(name, result)
            note = "" if result == "solved" else f"scripts/task.sh check {name}"
        counts[result] += 1
        mark = {"solved": "✔", "wrong": "✘", "not started": "·"}[result]
        print(f"  {mark} {name:<16} {result:<12} {row['page']:<28} {note}")
    print(f"{counts['solved']} solved, {counts['wrong']} wrong, {counts['not started']} not started, "
          f"of {len(table)} tasks")
    return 0


def listing():
    chapter = None
    for name, row in load_table().items():
        if row["chapter"] != chapter:
            chapter = row["chapter"]
            print(f"{chapter}:")
        print(f"  {name:<16} {row['page']:<28} fn {row['function']} in {row['file']}")
    return 0


def watch(name):
    row = task(name)
    try:
        from watchdog.events import FileSystemEventHandler
        from watchdog.observers import Observer
    except ImportError:
        raise TaskError("watch needs the watchdog package: run it as scripts/task.sh watch NAME "
                        "(which installs it into .tools/task-venv once)")
    path = (ROOT / row["file"]).resolve()
    changed = []

    class OnSave(FileSystemEventHandler):
        def on_any_event(self, event):
            if event.event_type in ("modified", "created", "moved", "closed"):
                target = getattr(event, "dest_path", "") or event.src_path
                if Path(target).resolve() == path or Path(event.src_path).resolve() == path:
                    changed.append(time.monotonic())

    observer = Observer()
    observer.schedule(OnSave(), str(path.parent), recursive=False)
    observer.start()
    print(f"watching {row['file']} for {name} (Ctrl-C stops)")
    try:
        check(name)
        while True:
            time.sleep(0.2)
            # A save is often several events: wait until the file has been quiet for 0.3 s.
            if changed and time.monotonic() - changed[-1] > 0.3:
                changed.clear()
                print(f"\n{row['file']} saved: checking {name} again")
                check(name)
    except KeyboardInterrupt:
        pass
    finally:
        observer.stop()
        observer.join()
    return 0


# ---- the table's own check (run by scripts/check.sh) ----------------------------------------

def exercises():
    return sorted(p.stem for p in (ROOT / "examples").glob("*.rs") if (ROOT / "snapshots" / f"{p.stem}.snap").exists())


def edition_graded():
    """The graded tasks of a class edition (class/edition.toml), blank by design; none here."""
    try:
        return tomllib.loads((ROOT / "class" / "edition.toml").read_text())["class"]["graded"]
    except OSError:
        return []


def check_table():
    problems = []
    table = load_table()
    known_exercises = exercises()
    summary = (ROOT / "book/src/SUMMARY.md").read_text()
    modules = {}
    for f in (ROOT / "tests/tasks").glob("*.rs"):
        for m in re.finditer(r"^mod (\w+) \{", f.read_text(), re.M):
            modules[m.group(1)] = f.stem
    for name, row in table.items():
        where = f"exercises.toml, task {name}"
        if name in known_exercises:
            problems.append(f"{where}: the name is an exercise's too (scripts/answer.sh {name}): tasks need names of their own")
        try:
            source, s, e = body(row)
            if TODO in source[s:e] and name not in edition_graded():
                problems.append(f"{where}: fn {row['function']} in {row['file']} is todo!() (started and not reset?)")
            if f"**Task** `{name}`" not in source[:s]:
                problems.append(f"{where}: the doc comment of fn {row['function']} in {row['file']} has no '**Task** `{name}`' paragraph")
        except (TaskError, OSError) as err:
            problems.append(f"{where}: {err}")
        module = MODULE.get(row["chapter"], row["chapter"])
        if not any(row["file"].startswith(f"src/{m}/") for m in (module, *SHARED_ROOMS)):
            rooms = ", ".join(f"src/{m}/" for m in SHARED_ROOMS)
            problems.append(f"{where}: {row['file']} is neither in the chapter's module src/{module}/ nor in a shared room ({rooms})")
        if modules.get(name) != row["chapter"]:
            problems.append(f"{where}: its named checks, `mod {name} {{ … }}`, are not in tests/tasks/{row['chapter']}.rs")
        for ex in row["shows_in"]:
            if ex not in known_exercises:
                problems.append(f"{where}: shows_in names {ex}, which is no exercise (scripts/answer.sh --list)")
        if not row["shows_in"]:
            problems.append(f"{where}: shows_in is empty: the task must show in a pinned answer")
        page = ROOT / "book/src" / row["page"]
        if not row["page"].startswith(f"{row['chapter']}/"):
            problems.append(f"{where}: page {row['page']} is not in the chapter's folder book/src/{row['chapter']}/")
        if f"({row['page']})" not in summary:
            problems.append(f"{where}: page {row['page']} is not in SUMMARY.md")
        elif not page.exists():
            problems.append(f"{where}: page {row['page']} does not exist")
        else:
            text = page.read_text()
            if not re.search(r"^#+\s*Your turn", text, re.M):
                problems.append(f"{where}: page {row['page']} has no 'Your turn' section")
            if row["hint"] not in text:
                problems.append(f"{where}: page {row['page']} does not give the table's hint (word for word, folded)")
            if f"scripts/task.sh start {name}" not in text:
                problems.append(f"{where}: page {row['page']}'s 'Your turn' does not pose it (no `scripts/task.sh start {name}`)")
    for module, chapter in modules.items():
        if module not in table:
            problems.append(f"tests/tasks/{chapter}.rs: `mod {module}` is no task of exercises.toml")
    for page in (ROOT / "book/src").rglob("*.md"):
        for m in re.finditer(r"scripts/task\.sh (?:start|check|watch|reset) (\w+)", page.read_text()):
            n = m.group(1)
            if n == "NAME":
                continue
            rel = page.relative_to(ROOT / "book/src").as_posix()
            if n not in table:
                problems.append(f"book/src/{rel}: names task {n}, which exercises.toml does not have")
            elif table[n]["page"] != rel and rel not in ("how-to-use.md", "for-instructors.md", "maintaining.md"):
                problems.append(f"book/src/{rel}: poses task {n}, whose page is {table[n]['page']}")
    for p in problems:
        print(p)
    print(f"task table: {len(table)} tasks, {len(problems)} problems")
    return 1 if problems else 0


def self_test():
    """Proof that --check-table fails on each kind of disagreement, on a small tree of its own."""
    global ROOT, TABLE
    import contextlib
    import io
    import shutil

    files = {
        "exercises.toml": '[[task]]\nname = "t1"\nchapter = "control"\npage = "control/p.md"\n'
                          'file = "src/control/a.rs"\nfunction = "f"\nshows_in = ["ex"]\nstub = "0"\nhint = "Hint H."\n',
        "src/control/a.rs": "/// **Task** `t1`: return 1.\npub fn f() -> u8 {\n    1\n}\n",
        "tests/tasks/control.rs": "mod t1 {\n}\n",
        "book/src/SUMMARY.md": "- [P](control/p.md)\n",
        "book/src/control/p.md": "# P\n\n## Your turn\n\n> scripts/task.sh start t1\n>\n> Hint H.\n",
        "examples/ex.rs": "fn main() {}\n",
        "snapshots/ex.snap": "---\nsource: x\n---\n1\n",
    }
    cases = [
        (None, None, None, ""),
        ("src/control/a.rs", "fn f()", "fn g()", "cannot find the one body of `fn f`"),  # renamed
        ("src/control/a.rs", "**Task** `t1`", "Task", "has no '**Task** `t1`' paragraph"),
        ("tests/tasks/control.rs", "mod t1", "mod t2", "`mod t2` is no task"),          # checks missing
        ("book/src/control/p.md", "start t1", "start t9", "names task t9"),               # another task
        ("book/src/control/p.md", "Hint H.", "Another hint.", "does not give the table's hint"),
        ("book/src/control/p.md", "## Your turn", "## Notes", "has no 'Your turn' section"),
        ("exercises.toml", '["ex"]', '["gone"]', "shows_in names gone"),
        ("exercises.toml", '"src/control/a.rs"', '"src/search/a.rs"', "neither in the chapter's module"),
        ("book/src/SUMMARY.md", "control/p.md", "control/q.md", "is not in SUMMARY.md"),
        ("exercises.toml", 'name = "t1"', 'name = "ex"', "the name is an exercise's too"),
    ]
    saved = ROOT, TABLE
    try:
        for file, old, new, expect in cases:
            with tempfile.TemporaryDirectory() as d:
                root = Path(d)
                for name, text in files.items():
                    (root / name).parent.mkdir(parents=True, exist_ok=True)
                    (root / name).write_text(text.replace(old, new) if name == file else text)
                ROOT, TABLE = root, root / "exercises.toml"
                out = io.StringIO()
                with contextlib.redirect_stdout(out):
                    try:
                        code = check_table()
                    except TaskError as e:
                        code, _ = 1, print(e)
                if file is None:
                    assert code == 0, out.getvalue()
                else:
                    assert code == 1 and expect in out.getvalue(), (file, old, new, expect, out.getvalue())
    finally:
        ROOT, TABLE = saved
    print(f"task table: the check's self-test passes ({len(cases) - 1} kinds of disagreement caught, the good table passes)")


def main(argv):
    if argv[:1] == ["--check-table"]:
        return check_table()
    if argv[:1] == ["--self-test"]:
        return self_test()
    usage = ("usage: scripts/task.sh list | start NAME | check NAME [--show] | status | watch NAME | reset NAME\n"
             "  (the tasks: scripts/task.sh list; each is posed in the 'Your turn' box of its page)")
    if not argv or argv[0] in ("-h", "--help", "help"):
        print(usage)
        return 0 if argv else 2
    command, rest = argv[0], argv[1:]
    show = "--show" in rest
    rest = [a for a in rest if a != "--show"]
    try:
        if command == "list" and not rest:
            return listing()
        if command == "status" and not rest:
            return status()
        if command in ("start", "check", "watch", "reset") and len(rest) == 1:
            return {"start": start, "reset": reset, "watch": watch,
                    "check": lambda n: check(n, show)}[command](rest[0])
    except TaskError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(usage, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
