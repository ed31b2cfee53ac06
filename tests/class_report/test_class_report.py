"""The class report (scripts/class_report.py) on a small class with every verdict and hostile ids.

    .tools/venv/bin/python -m pytest tests/class_report

verdicts.json beside this file is the fixture: nine students, four graded tasks, every verdict;
ids a student could choose (`<script>alert(1)</script>`, `../../etc/passwd`, a spreadsheet
formula, two ids that sanitise alike, two that differ only in case) and details with HTML in them.
"""
import copy
import csv
import html
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
from markupsafe import escape

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import class_report  # noqa: E402

FIXTURE = Path(__file__).with_name("verdicts.json")
SCRIPT = "<script>alert(1)</script>"
PASSWD = "../../etc/passwd"
FORMULA = '=HYPERLINK("http://example.invalid","click")'
COMMON_WRONG = ("quaternion_compose: line 3 of 9 differs from the pinned answer, at its 2nd number, "
                "after 'q_ab = ['")


@pytest.fixture(scope="module")
def verdicts():
    return json.loads(FIXTURE.read_text())


@pytest.fixture(scope="module")
def report(tmp_path_factory, verdicts):
    out = tmp_path_factory.mktemp("report")
    summary = class_report.render(copy.deepcopy(verdicts), out)
    return out, summary


def text_of(page):
    """What a reader sees of a page, tags stripped and entities decoded (roughly)."""
    return html.unescape(re.sub(r"<[^>]+>", " ", page))


def test_fixture_covers_every_verdict(verdicts):
    seen = {r["verdict"] for s in verdicts["students"] for r in s["tasks"].values()}
    assert seen == set(class_report.VERDICTS)
    ids = [s["id"] for s in verdicts["students"]]
    assert {SCRIPT, PASSWD, FORMULA} <= set(ids)


def test_writes_the_three_outputs(report, verdicts):
    out, _ = report
    assert (out / "index.html").is_file()
    assert (out / "grades.csv").is_file()
    assert len(list((out / "students").glob("*.html"))) == len(verdicts["students"])
    # Nothing is written outside the output folder, whatever the ids say.
    assert {p.relative_to(out).parts[0] for p in out.rglob("*")} == {"index.html", "students", "grades.csv"}


def test_ids_and_details_are_escaped(report):
    out, _ = report
    pages = [out / "index.html", *sorted((out / "students").glob("*.html"))]
    for page in pages:
        text = page.read_text()
        # No script element and no event handler anywhere: every id and detail arrived as text.
        assert "<script" not in text.lower(), page
        assert "<img" not in text.lower(), page
        assert "<b>" not in text, page
        assert not re.search(r"\son\w+=", text.replace("onerror=alert(2)", "")), page
    index = (out / "index.html").read_text()
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in index
    assert "UAV course 2026 &lt;spring&gt; &amp; co" in index
    hostile = (out / "students" / "script-alert-1-script.html").read_text()
    assert "&lt;img src=x onerror=alert(2)&gt; &lt;/pre&gt;&lt;b&gt;bold&lt;/b&gt; &amp; done" in hostile
    assert "&lt;b&gt;edited&lt;/b&gt;" in hostile  # a note, too
    assert SCRIPT in text_of(hostile)


def test_pages_load_nothing(report):
    out, _ = report
    for page in [out / "index.html", *(out / "students").glob("*.html")]:
        text = page.read_text()
        assert "default-src 'none'" in text
        assert not re.search(r"<link\b|@import|url\(|src=\"", text), page
        # Every link stays inside the report.
        for href in re.findall(r'href="([^"]*)"', text):
            assert not re.match(r"[a-z]+:", href), (page, href)
            assert (page.parent / href).resolve().is_file(), (page, href)


def test_page_names_are_safe_and_distinct(report, verdicts):
    out, summary = report
    names = [s["page"] for s in summary["students"]]
    assert len(set(n.casefold() for n in names)) == len(names)
    for n in names:
        assert re.fullmatch(r"[A-Za-z0-9_-][A-Za-z0-9._-]*\.html", n), n
        assert (out / "students" / n).resolve().parent == (out / "students").resolve()
    by_id = {s["id"]: s["page"] for s in summary["students"]}
    assert by_id[PASSWD] == "etc-passwd.html"
    assert by_id[SCRIPT] == "script-alert-1-script.html"
    # Two ids that sanitise alike, and two that differ only in case, each get their own page.
    assert by_id["carol smith"] == "carol-smith.html"
    assert by_id["carol/smith"] == "carol-smith-2.html"
    assert by_id["Dave"] == "Dave.html"
    assert by_id["dave"] == "dave-2.html"
    index = (out / "index.html").read_text()
    for s in summary["students"]:
        assert f'href="students/{s["page"]}"' in index
        page = (out / "students" / s["page"]).read_text()
        assert str(escape(s["id"])) in page
        assert 'href="../index.html"' in page


def test_page_names_of_odd_ids():
    assert class_report.page_names(["", "...", "/", "a" * 200, "a" * 200, "x", "x-2", "x"]) == [
        "student", "student-2", "student-3", "a" * 60, "a" * 60 + "-2", "x", "x-2", "x-3"]


def test_pass_rates(report):
    _, summary = report
    rates = {t["name"]: (t["passed"], t["rate"]) for t in summary["tasks"]}
    assert rates == {"hamilton_product": (4, "44 %"), "relax": (4, "44 %"),
                     "quintic_constraints": (5, "56 %"), "judge_step": (5, "56 %")}
    index = text_of((report[0] / "index.html").read_text())
    assert re.search(r"pass rate\s+4 / 9\s+\(44 %\)\s+4 / 9\s+\(44 %\)\s+5 / 9\s+\(56 %\)\s+5 / 9\s+\(56 %\)", index)


def test_most_common_wrong_quantity(report):
    _, summary = report
    tasks = {t["name"]: t for t in summary["tasks"]}
    # Two students share the first line (their second lines differ), one has another.
    assert tasks["hamilton_product"]["wrong"][0] == (COMMON_WRONG, 2)
    assert tasks["hamilton_product"]["wrong"][1][1] == 1
    assert tasks["hamilton_product"]["wrong_total"] == 3
    assert tasks["relax"]["wrong"] == [(
        "dijkstra_trace: line 7 of 31 differs from the pinned answer, at its 1st number, after 'relax B: cost'", 3)]
    assert tasks["quintic_constraints"]["wrong"] == []
    index = (report[0] / "index.html").read_text()
    assert f"<span class=\"count\">2 of 3</span> <code>{escape(COMMON_WRONG)}</code>" in index
    assert "no wrong answer" in index


def test_most_common_wrong_quantity_lists_at_most_a_few(verdicts):
    v = copy.deepcopy(verdicts)
    firsts = ["a", "b", "c", "b", "c", "c", "d", "e", "c"]
    for i, (s, first) in enumerate(zip(v["students"], firsts, strict=True)):
        s["tasks"]["relax"] = {"verdict": "wrong", "detail": f"\n  {first} differs  \nyours: {i}", "seconds": 1.0}
    top = [t for t in class_report.summarise(v)["tasks"] if t["name"] == "relax"][0]["wrong"]
    # The most common first whatever the order the students come in; a tie in the students' order.
    assert top == [("c differs", 4), ("b differs", 2), ("a differs", 1)]
    assert len(top) == class_report.TOP_WRONG
    assert class_report.first_line("\n  \n") == "(no detail)"


def test_count_of_each_verdict(report):
    _, summary = report
    totals = {v: n for v, _, _, n in summary["totals"]}
    assert totals == {"passed": 18, "wrong": 7, "does not build": 1, "timed out": 2, "crashed": 2, "not started": 6}
    assert sum(totals.values()) == summary["cells"] == 36
    index = text_of((report[0] / "index.html").read_text())
    for word, n in totals.items():
        assert re.search(rf"{re.escape(word)}\s+{n}\b", index), word


def test_every_cell_has_mark_and_word(report, verdicts):
    out, _ = report
    index = (out / "index.html").read_text()
    grid = index[index.index('<table class="grid">'):index.index("</table>")]
    cells = re.findall(r'<span class="v v-(\w+)"><span class="mark" aria-hidden="true">(.)</span> ([a-z ]+)</span>', grid)
    assert len(cells) == 36
    for css, mark, word in cells:
        assert class_report.VERDICTS[word][:2] == (mark, css)


def test_student_page(report):
    out, _ = report
    bob = (out / "students" / "bob.html").read_text()
    assert "ignored: build.rs (only task files are graded)" in bob
    assert "error[E0308]: mismatched types" in bob
    assert "<pre>" in bob and "60.0 s" in bob and "9.7 s" in bob
    assert "1 of 4 graded tasks passed" in bob
    passwd = (out / "students" / "etc-passwd.html").read_text()
    assert passwd.count("not started") >= 4
    assert "Nothing: the submission held only task files." in passwd


def test_long_detail_is_truncated_with_a_note(report, verdicts):
    out, _ = report
    carol = (out / "students" / "carol-smith.html").read_text()
    long = verdicts["students"][5]["tasks"]["quintic_constraints"]["detail"]
    assert long.count("\n") + 1 == 80
    pre = re.findall(r"<pre>(.*?)</pre>", carol, re.S)
    shown = [html.unescape(p) for p in pre if "panicked" in p][0]
    # Its 80 lines of 115 characters are cut at 4000 characters, inside the 35th line.
    assert len(shown) == class_report.DETAIL_CHARS and len(shown.splitlines()) == 35
    assert long.startswith(shown)
    assert f"truncated: {len(long) - 4000} more characters (45 more lines)" in carol
    assert "the whole text is in verdicts.json" in carol
    # A short detail is shown whole, without a note.
    bob = (out / "students" / "bob.html").read_text()
    assert "truncated" not in bob


def test_truncation_by_lines_and_characters():
    shown, note = class_report.truncate("\n".join(str(i) for i in range(100)))
    assert shown.splitlines() == [str(i) for i in range(40)] and "(60 more lines)" in note
    shown, note = class_report.truncate("x" * 10_000)
    assert len(shown) == class_report.DETAIL_CHARS and note.startswith("truncated: 6000 more characters,")
    assert class_report.truncate("a\r\nb\n") == ("a\nb", None)


def read_csv(out):
    with open(out / "grades.csv", newline="", encoding="utf-8") as f:
        return list(csv.reader(f))


def test_csv(report, verdicts):
    out, _ = report
    rows = read_csv(out)
    graded = verdicts["graded"]
    assert rows[0] == ["student", *graded, "total", *[f"{t} verdict" for t in graded]]
    assert len(rows) == 1 + len(verdicts["students"])
    by_id = {r[0]: r for r in rows[1:]}
    assert by_id["alice"] == ["alice", "1", "1", "1", "1", "4", "passed", "passed", "passed", "passed"]
    assert by_id["bob"] == ["bob", "0", "0", "0", "1", "1", "wrong", "does not build", "timed out", "passed"]
    assert by_id[SCRIPT][1:] == ["0", "0", "0", "0", "0", "wrong", "wrong", "crashed", "wrong"]
    assert by_id[PASSWD][5] == "0" and by_id[PASSWD][6:] == ["not started"] * 4
    # A formula id is text to a spreadsheet: quoted with a leading apostrophe.
    assert FORMULA not in by_id
    assert by_id["'" + FORMULA][1:6] == ["0", "0", "1", "1", "2"]
    for r in rows[1:]:
        assert r[0][:1] not in "=+-@"
        assert int(r[5]) == sum(int(x) for x in r[1:5])


@pytest.mark.parametrize("value, cell", [
    ("=1+1", "'=1+1"), ("+1", "'+1"), ("-1", "'-1"), ("@SUM(A1)", "'@SUM(A1)"), ("\t=1", "'\t=1"),
    ("alice", "alice"), ("a=b", "a=b"), ("", ""),
])
def test_spreadsheet_safe(value, cell):
    assert class_report.spreadsheet_safe(value) == cell


def test_a_class_with_no_students(tmp_path, verdicts):
    v = {**copy.deepcopy(verdicts), "students": []}
    class_report.render(v, tmp_path)
    assert "No submissions were graded." in (tmp_path / "index.html").read_text()
    assert read_csv(tmp_path) == [read_csv_header(verdicts)]


def read_csv_header(verdicts):
    return ["student", *verdicts["graded"], "total", *[f"{t} verdict" for t in verdicts["graded"]]]


def test_a_new_render_removes_stale_student_pages(tmp_path, verdicts):
    class_report.render(copy.deepcopy(verdicts), tmp_path)
    v = copy.deepcopy(verdicts)
    v["students"] = v["students"][:2]
    class_report.render(v, tmp_path)
    assert sorted(p.name for p in (tmp_path / "students").iterdir()) == ["alice.html", "bob.html"]


# ---- the command and its bad input ----------------------------------------------------------------

def run(*args):
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "class_report.py"), *map(str, args)],
                          capture_output=True, text=True)


def test_command_renders_out(tmp_path):
    (tmp_path / "verdicts.json").write_text(FIXTURE.read_text())
    r = run(tmp_path)
    assert r.returncode == 0, r.stderr
    assert "9 students, 4 graded tasks" in r.stdout
    assert (tmp_path / "index.html").is_file() and (tmp_path / "grades.csv").is_file()


def test_command_reads_another_verdicts_file(tmp_path):
    r = run(tmp_path / "out", "--verdicts", FIXTURE)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "students" / "alice.html").is_file()


def without(d, *path):
    d = copy.deepcopy(d)
    inner = d
    for k in path[:-1]:
        inner = inner[k]
    del inner[path[-1]]
    return d


def changed(d, value, *path):
    d = copy.deepcopy(d)
    inner = d
    for k in path[:-1]:
        inner = inner[k]
    inner[path[-1]] = value
    return d


BAD = {
    "no class": (lambda v: without(v, "class"), "the top level lacks the key 'class'"),
    "no students": (lambda v: without(v, "students"), "the top level lacks the key 'students'"),
    "no task entry": (lambda v: without(v, "tasks", "relax"), "'tasks' lacks the key 'relax'"),
    "no task file": (lambda v: without(v, "tasks", "relax", "file"), "tasks.relax lacks the key 'file'"),
    "no student id": (lambda v: without(v, "students", 1, "id"), "students[1] lacks the key 'id'"),
    "no notes": (lambda v: without(v, "students", 1, "notes"), "students[1] (id 'bob') lacks the key 'notes'"),
    "no result": (lambda v: without(v, "students", 1, "tasks", "relax"),
                  "students[1] (id 'bob').tasks lacks the key 'relax'"),
    "no verdict": (lambda v: without(v, "students", 1, "tasks", "relax", "verdict"),
                   "students[1] (id 'bob').tasks.relax lacks the key 'verdict'"),
    "unknown verdict": (lambda v: changed(v, "solved", "students", 1, "tasks", "relax", "verdict"),
                        "verdict is 'solved', expected one of passed, wrong, does not build"),
    "seconds a string": (lambda v: changed(v, "12", "students", 1, "tasks", "relax", "seconds"),
                         "seconds is '12', expected a number or null"),
    "students an object": (lambda v: changed(v, {}, "students"), "'students' is a dict, expected a JSON array"),
    "top level a list": (lambda v: [v], "the top level is a list, expected a JSON object"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_input_exits_2(tmp_path, verdicts, case):
    make, message = BAD[case]
    path = tmp_path / "verdicts.json"
    path.write_text(json.dumps(make(verdicts)))
    r = run(tmp_path)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert str(path) in r.stderr and message in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "index.html").exists()


def test_missing_verdicts_exits_2(tmp_path):
    r = run(tmp_path)
    assert r.returncode == 2
    assert f"{tmp_path / 'verdicts.json'}: missing; expected the grader's verdicts.json" in r.stderr


def test_not_json_exits_2(tmp_path):
    (tmp_path / "verdicts.json").write_text("{\"class\": ")
    r = run(tmp_path)
    assert r.returncode == 2
    assert f"{tmp_path / 'verdicts.json'}: not JSON" in r.stderr and "expected the grader's verdicts.json" in r.stderr
    assert "Traceback" not in r.stderr


def test_render_refuses_a_bad_dict(tmp_path, verdicts):
    with pytest.raises(class_report.BadVerdicts, match="lacks the key 'graded'"):
        class_report.render(without(verdicts, "graded"), tmp_path)
