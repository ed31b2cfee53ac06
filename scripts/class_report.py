#!/usr/bin/env python3
"""The class report of a graded class (issue 25, part 3): what the grader found, for a teacher.

    scripts/class_report.py OUT [--verdicts FILE]

reads OUT/verdicts.json (the grader's, scripts/grade.py; or FILE) and writes
    OUT/index.html        the class: students × tasks, the pass rate and the most common first
                          wrong quantity of each task, a count of each verdict
    OUT/students/ID.html  one page per student: each task's verdict, detail and time, and what
                          the grader ignored in the submission
    OUT/grades.csv        for a gradebook: 1 or 0 per graded task, the total, the verdict words

The pages are rendered from the templates in scripts/templates/class_report/ with jinja2,
autoescaping on: every student id, file name and detail is text a student chose (their file's
name, their program's output), so it is escaped on the pages, never used as a path (the page
names are sanitised, and two ids that sanitise alike get two pages), and guarded against
formula injection in the CSV. The pages load nothing: the CSS is inline, there is no script, and
a Content-Security-Policy forbids any load, so they read offline from disk.

Exit code 2, with the file and what was expected, on a verdicts.json that is missing, is not
JSON, or lacks a key. Importable: render(verdicts, out) writes the same from a dict.
"""
import argparse
import collections
import csv
import json
import re
import sys
from pathlib import Path

import jinja2

TEMPLATES = Path(__file__).resolve().parent / "templates" / "class_report"

# Every verdict the grader gives, in the order the report lists them, with its mark: the word is
# always printed beside the mark and the colour, so neither colour nor mark alone carries it.
VERDICTS = {
    "passed": ("✔", "passed", "the task's named checks pass and every pinned answer it shows in is reproduced"),
    "wrong": ("✘", "wrong", "it builds and runs, but a named check fails or a pinned answer differs: "
              "the detail names the first differing quantity"),
    "does not build": ("⚠", "build", "the compiler rejected the task's file: the detail gives its first error"),
    "timed out": ("◷", "timeout", "the build or a run took longer than the grader's wall-time limit and was stopped"),
    "crashed": ("↯", "crashed", "a run ended abnormally (a panic in the student's code, a signal, the memory or output limit): the detail says how"),
    "not started": ("○", "notstarted", "the function still says todo!(), or the submission lacks the task's file"),
}
# A detail longer than this is cut on the student's page, with a note saying how much was left out.
DETAIL_LINES = 40
DETAIL_CHARS = 4000
# How many of the most common first wrong quantities a task lists.
TOP_WRONG = 3
# A page name is at most this long before its number (a collision's -2, -3…).
NAME_CHARS = 60


class BadVerdicts(ValueError):
    """verdicts.json is not what the grader writes: the message says where and what was expected."""


# ---- reading and checking the input -------------------------------------------------------------

STUDENT_KEYS = ("id", "submission", "kind", "notes", "tasks")
RESULT_KEYS = ("verdict", "detail", "seconds")
TASK_KEYS = ("page", "chapter", "function", "file")


def _need(obj, keys, where, kind=dict):
    if not isinstance(obj, kind):
        raise BadVerdicts(f"{where} is a {type(obj).__name__}, expected a JSON "
                          f"{'object' if kind is dict else 'array'}")
    if kind is dict:
        for k in keys:
            if k not in obj:
                raise BadVerdicts(f"{where} lacks the key {k!r} (expected the keys {', '.join(keys)})")


def _text(value, where):
    if not isinstance(value, str):
        raise BadVerdicts(f"{where} is a {type(value).__name__}, expected a string")
    return value


def check(verdicts):
    """Raise BadVerdicts unless `verdicts` has the shape scripts/grade.py writes."""
    _need(verdicts, ("class", "graded", "tasks", "students"), "the top level")
    _text(verdicts["class"], "'class'")
    _need(verdicts["graded"], (), "'graded'", list)
    for i, name in enumerate(verdicts["graded"]):
        _text(name, f"graded[{i}]")
    _need(verdicts["tasks"], (), "'tasks'")
    for name in verdicts["graded"]:
        if name not in verdicts["tasks"]:
            raise BadVerdicts(f"'tasks' lacks the key {name!r} (every graded task needs its entry: "
                              f"{', '.join(TASK_KEYS)})")
        _need(verdicts["tasks"][name], TASK_KEYS, f"tasks.{name}")
    _need(verdicts["students"], (), "'students'", list)
    for i, student in enumerate(verdicts["students"]):
        who = f"students[{i}]"
        if isinstance(student, dict) and isinstance(student.get("id"), str):
            who += f" (id {student['id']!r})"
        _need(student, STUDENT_KEYS, who)
        _text(student["id"], f"students[{i}].id")
        _text(student["submission"], f"{who}.submission")
        _text(student["kind"], f"{who}.kind")
        _need(student["notes"], (), f"{who}.notes", list)
        for j, note in enumerate(student["notes"]):
            _text(note, f"{who}.notes[{j}]")
        _need(student["tasks"], (), f"{who}.tasks")
        for name in verdicts["graded"]:
            if name not in student["tasks"]:
                raise BadVerdicts(f"{who}.tasks lacks the key {name!r} (a result for every graded task)")
            result = student["tasks"][name]
            _need(result, RESULT_KEYS, f"{who}.tasks.{name}")
            if result["verdict"] not in VERDICTS:
                raise BadVerdicts(f"{who}.tasks.{name}.verdict is {result['verdict']!r}, expected one of "
                                  f"{', '.join(VERDICTS)}")
            _text(result["detail"], f"{who}.tasks.{name}.detail")
            s = result["seconds"]
            if s is not None and (isinstance(s, bool) or not isinstance(s, (int, float))):
                raise BadVerdicts(f"{who}.tasks.{name}.seconds is {s!r}, expected a number or null")


def load(path):
    """The verdicts of `path`, checked; BadVerdicts (with the file's name) if it is not usable."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise BadVerdicts(f"{path}: missing; expected the grader's verdicts.json (scripts/grade.py writes it)")
    except (OSError, UnicodeDecodeError) as e:
        raise BadVerdicts(f"{path}: cannot be read ({e}); expected the grader's verdicts.json")
    try:
        verdicts = json.loads(text)
    except json.JSONDecodeError as e:
        raise BadVerdicts(f"{path}: not JSON ({e}); expected the grader's verdicts.json")
    try:
        check(verdicts)
    except BadVerdicts as e:
        raise BadVerdicts(f"{path}: {e}")
    return verdicts


# ---- what the pages show ------------------------------------------------------------------------

def page_names(ids):
    """A safe, distinct file name (without .html) for each id, in order.

    Only letters, digits, '.', '_' and '-' survive, never a leading dot; names are compared
    case-folded (a teacher's disk may not tell 'Ann' from 'ann'), and a name already taken gets
    -2, -3, … so two ids that sanitise alike still get two pages."""
    taken, out = set(), []
    for sid in ids:
        base = re.sub(r"[^A-Za-z0-9._-]+", "-", sid).strip(".-")[:NAME_CHARS].strip(".-") or "student"
        name, n = base, 1
        while name.casefold() in taken:
            n += 1
            name = f"{base}-{n}"
        taken.add(name.casefold())
        out.append(name)
    return out


def first_line(detail):
    for line in detail.splitlines():
        if line.strip():
            return line.strip()
    return "(no detail)"


def truncate(detail):
    """(the detail to show, a note on what was cut or None)."""
    lines = detail.splitlines()
    if len(lines) <= DETAIL_LINES and len(detail) <= DETAIL_CHARS:
        return "\n".join(lines), None
    shown = "\n".join(lines[:DETAIL_LINES])[:DETAIL_CHARS]
    cut_lines = len(lines) - len(shown.splitlines())
    cut_chars = len("\n".join(lines)) - len(shown)
    return shown, (f"truncated: {cut_chars} more characters" +
                   (f" ({cut_lines} more lines)" if cut_lines > 0 else "") +
                   ", the whole text is in verdicts.json")


def seconds(value):
    return "–" if value is None else f"{value:.1f} s"


def percent(part, whole):
    return "–" if whole == 0 else f"{round(100 * part / whole)} %"


def summarise(verdicts):
    """The numbers the pages show, computed once (the tests read them too)."""
    graded, students = verdicts["graded"], verdicts["students"]
    names = page_names([s["id"] for s in students])
    rows = []
    for student, name in zip(students, names):
        results = []
        for task in graded:
            r = student["tasks"][task]
            shown, cut = truncate(r["detail"])
            results.append({"task": task, "verdict": r["verdict"], "mark": VERDICTS[r["verdict"]][0],
                            "css": VERDICTS[r["verdict"]][1], "first": first_line(r["detail"]),
                            "detail": shown, "cut": cut, "seconds": seconds(r["seconds"])})
        rows.append({"id": student["id"], "page": f"{name}.html", "submission": student["submission"],
                     "kind": student["kind"], "notes": student["notes"], "results": results,
                     "passed": sum(r["verdict"] == "passed" for r in results)})
    tasks = []
    for i, task in enumerate(graded):
        counts = collections.Counter(row["results"][i]["verdict"] for row in rows)
        wrong = collections.Counter(row["results"][i]["first"] for row in rows
                                    if row["results"][i]["verdict"] == "wrong")
        # Most common first; a tie keeps the order the students come in (Counter keeps insertion order).
        top = sorted(wrong.items(), key=lambda kv: -kv[1])[:TOP_WRONG]
        meta = verdicts["tasks"][task]
        tasks.append({"name": task, **{k: meta[k] for k in TASK_KEYS},
                      "passed": counts["passed"], "rate": percent(counts["passed"], len(rows)),
                      "counts": [(v, VERDICTS[v][0], VERDICTS[v][1], counts[v]) for v in VERDICTS if counts[v]],
                      "wrong": top, "wrong_total": sum(wrong.values())})
    totals = collections.Counter(r["verdict"] for row in rows for r in row["results"])
    return {"class": verdicts["class"], "graded": graded, "students": rows, "tasks": tasks,
            "totals": [(v, VERDICTS[v][0], VERDICTS[v][1], totals[v]) for v in VERDICTS],
            "legend": [(v, *VERDICTS[v]) for v in VERDICTS],
            "cells": len(rows) * len(graded)}


# ---- writing ------------------------------------------------------------------------------------

def environment():
    return jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True,
                              undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
                              keep_trailing_newline=True)


def spreadsheet_safe(value):
    """A cell a spreadsheet shows as text: a leading = + - @ (or tab, CR) would start a formula."""
    value = str(value)
    return "'" + value if value[:1] in ("=", "+", "-", "@", "\t", "\r") else value


def write_csv(summary, path):
    graded = summary["graded"]
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow([spreadsheet_safe(c) for c in
                    ["student", *graded, "total", *[f"{t} verdict" for t in graded]]])
        for row in summary["students"]:
            marks = [1 if r["verdict"] == "passed" else 0 for r in row["results"]]
            w.writerow([spreadsheet_safe(row["id"]), *marks, sum(marks),
                        *[spreadsheet_safe(r["verdict"]) for r in row["results"]]])


def render(verdicts, out):
    """Write index.html, students/*.html and grades.csv of `verdicts` into the folder `out`."""
    check(verdicts)
    out = Path(out)
    summary = summarise(verdicts)
    env = environment()
    (out / "students").mkdir(parents=True, exist_ok=True)
    # Pages of an earlier render (a student since removed) would be stale: the folder is ours.
    for old in (out / "students").glob("*.html"):
        old.unlink()
    (out / "index.html").write_text(env.get_template("index.html").render(**summary), encoding="utf-8")
    student = env.get_template("student.html")
    for row in summary["students"]:
        (out / "students" / row["page"]).write_text(
            student.render(student=row, **summary), encoding="utf-8")
    write_csv(summary, out / "grades.csv")
    return summary


def main(argv=None):
    ap = argparse.ArgumentParser(description="The class report of OUT/verdicts.json: "
                                 "OUT/index.html, OUT/students/*.html, OUT/grades.csv.")
    ap.add_argument("out", type=Path, help="the grader's output folder; the report is written there")
    ap.add_argument("--verdicts", type=Path, help="read this verdicts.json instead of OUT/verdicts.json")
    args = ap.parse_args(argv)
    source = args.verdicts or args.out / "verdicts.json"
    try:
        verdicts = load(source)
    except BadVerdicts as e:
        print(f"class_report: {e}", file=sys.stderr)
        return 2
    summary = render(verdicts, args.out)
    print(f"class report of {summary['class']}: {len(summary['students'])} students, "
          f"{len(summary['graded'])} graded tasks: {args.out / 'index.html'}, "
          f"{args.out / 'students'}/, {args.out / 'grades.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
