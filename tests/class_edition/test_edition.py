"""The class edition (scripts/class_edition.py), made from this tree with class.example.toml's
graded tasks: what a student receives holds no graded answer, and what it holds instead still
tells a right answer from a wrong one. (Its own check command, run in a whole edition, is tried
by hand: it builds everything again; For instructors, "Teaching a class", records how.)

    .tools/venv/bin/python -m pytest tests/class_edition
"""

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import class_edition  # noqa: E402
import task  # noqa: E402

CONFIG = ROOT / "class.example.toml"


@pytest.fixture(scope="module")
def edition(tmp_path_factory):
    out = tmp_path_factory.mktemp("edition") / "class"
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "class_edition.py"), str(CONFIG), str(out)],
                         cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stdout + run.stderr
    return out


def graded():
    return tomllib.loads(CONFIG.read_text())["class"]["graded"]


def test_every_graded_body_is_blank_and_every_other_task_keeps_its_answer(edition):
    table = task.load_table()
    for name, row in table.items():
        source = (edition / row["file"]).read_text()
        s, e = class_edition.task._body_range(source, row["function"], row["file"])
        if name in graded():
            assert f'todo!("{name}")' in source[s:e], name
        else:
            mine = (ROOT / row["file"]).read_text()
            ms, me = class_edition.task._body_range(mine, row["function"], row["file"])
            assert source[s:e] == mine[ms:me], f"ungraded task {name} changed"


def test_no_graded_pinned_line_appears_anywhere_in_the_edition(edition):
    secret = class_edition.secret_lines(ROOT, task.load_table(), graded())
    assert len(secret) > 50, "the graded answers have lines to look for"
    assert class_edition.find_leaks(edition) == []
    # ... and the scan finds one that is put back.
    line = sorted(secret)[0]
    (edition / "notes.txt").write_text(f"copied from a friend:\n{line}\n")
    try:
        assert class_edition.find_leaks(edition) == [f"notes.txt: {line}"]
    finally:
        (edition / "notes.txt").unlink()


def test_the_digests_accept_the_key_and_name_the_first_wrong_line(edition):
    for f in tomllib.loads((edition / "class" / "edition.toml").read_text())["class"]["digested"]:
        text = (edition / "snapshots" / f).read_text()
        key = (ROOT / "snapshots" / f).read_text().split("\n")[3:]
        assert class_edition.compare_digests(f, text, key) is None, f
        numbered = [i for i, l in enumerate(key) if any(c.isdigit() for c in l)]
        if not numbered:
            continue
        i = numbered[-1]
        wrong = list(key)
        wrong[i] = wrong[i].replace("1", "2") if "1" in wrong[i] else wrong[i] + "0"
        assert class_edition.compare_digests(f, text, wrong) == (i + 1, "differs from the graded answer"), f


def test_the_edition_digests_every_answer_of_the_graded_tasks_exercises(edition):
    table = task.load_table()
    digested = set(tomllib.loads((edition / "class" / "edition.toml").read_text())["class"]["digested"])
    for name in graded():
        for exercise in table[name]["shows_in"]:
            assert f"{exercise}.snap" in digested, exercise
    # Ungraded answers are handed out as they are.
    for f in sorted((ROOT / "snapshots").glob("*.snap")):
        if f.name not in digested:
            assert (edition / "snapshots" / f.name).read_text() == f.read_text(), f.name


def test_no_page_includes_a_digested_answer_and_each_says_what_to_run(edition):
    digested = tomllib.loads((edition / "class" / "edition.toml").read_text())["class"]["digested"]
    boxes = 0
    for page in (edition / "book" / "src").rglob("*.md"):
        text = page.read_text()
        for m in list(class_edition.INCLUDE.finditer(text)) + list(class_edition.VALUE.finditer(text)):
            target = (page.parent / m.group(1)).resolve()
            assert target not in {edition.resolve() / "snapshots" / f for f in digested}, f"{page.relative_to(edition)}: {m.group(0)}"
        boxes += text.count("**Graded in this class.**")
    assert boxes >= len(graded())


def test_a_bad_class_file_is_refused_with_its_field(tmp_path):
    bad = tmp_path / "class.toml"
    cases = {
        '[class]\nname = "x"\nsalt = "0123456789abcdef"\ngraded = ["no_such_task"]\n': "no task called 'no_such_task'",
        '[class]\nname = "x"\nsalt = "short"\ngraded = ["relax"]\n': "`salt` must be one line of at least 16",
        '[class]\nname = "x"\ngraded = ["relax"]\n': "`salt` is missing",
        'name = "x"\n': "no [class] table",
        '[class\n': "not TOML",
    }
    for text, expect in cases.items():
        bad.write_text(text)
        run = subprocess.run([sys.executable, str(ROOT / "scripts" / "class_edition.py"), str(bad), str(tmp_path / "out")],
                             cwd=ROOT, capture_output=True, text=True)
        assert run.returncode == 2 and expect in run.stderr and str(bad) in run.stderr, (text, run.stderr)
        assert "Traceback" not in run.stderr


def test_the_self_test_passes():
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "class_edition.py"), "--self-test"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
