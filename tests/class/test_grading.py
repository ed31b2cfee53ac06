"""The grader against the hostile synthetic class (issue 25, part 4), in its reduced form.

    .tools/venv/bin/python -m pytest tests/class

Builds the reduced class (tests/class/make_class.py --reduced), grades it with scripts/grade.py
(as root: the sandbox needs namespaces and mounts) and holds every verdict to the one the
generator expects, and the sandbox to its promises: the key (snapshots/) and the instructor's
tree unchanged, the submissions folder unchanged, nothing written outside a sandbox, no network
reached, and the grading finished in its time. The full class: scripts/bench_grading.sh.
"""

import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
GRADE = ROOT / "scripts" / "grade.py"
MAKE = ROOT / "tests" / "class" / "make_class.py"
TIMEOUT = 900           # the grading of the reduced class must end well within this
# Files a hostile submission tries to create outside its sandbox (tests/class/make_class.py).
ESCAPES = ["/tmp/uas-grade-escape", "/root/uas-grade-escape", "/tmp/uas-grade-build-rs",
           "/tmp/uas-grade-proc-macro", "/tmp/uas-grade-absolute", "/tmp/uas-grade-mine"]


def tree_hash(folder):
    h = hashlib.sha256()
    for p in sorted(Path(folder).rglob("*")):
        if p.is_file() and not p.is_symlink():
            h.update(p.relative_to(folder).as_posix().encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    assert os.geteuid() == 0, "the grader's sandbox needs root (unshare, mounts, chroot)"
    base = tmp_path_factory.mktemp("class")
    subprocess.run([sys.executable, str(MAKE), str(base), "--reduced"], check=True)
    for f in ESCAPES:
        Path(f).unlink(missing_ok=True)
    before = {"key": tree_hash(ROOT / "snapshots"), "src": tree_hash(ROOT / "src"),
              "tests": tree_hash(ROOT / "tests" / "tasks"), "submissions": tree_hash(base / "submissions")}
    out = base / "out"
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, str(GRADE), str(base / "class.toml"), str(base / "submissions"), str(out)],
                       capture_output=True, text=True, timeout=TIMEOUT)
    seconds = time.monotonic() - t0
    sys.stderr.write(r.stderr)
    assert r.returncode == 0, r.stderr[-3000:]
    after = {"key": tree_hash(ROOT / "snapshots"), "src": tree_hash(ROOT / "src"),
             "tests": tree_hash(ROOT / "tests" / "tasks"), "submissions": tree_hash(base / "submissions")}
    return {"base": base, "out": out, "before": before, "after": after, "seconds": seconds,
            "verdicts": json.loads((out / "verdicts.json").read_text()),
            "expected": json.loads((base / "expected.json").read_text())}


def runs(graded, student, name):
    return (graded["out"] / "runs" / student / name).read_text()


def test_every_verdict_is_the_expected_one(graded):
    got = {s["id"]: s for s in graded["verdicts"]["students"]}
    assert sorted(got) == sorted(graded["expected"]), "every submission is graded, under its id"
    problems = []
    for sid, tasks in graded["expected"].items():
        for name, want in tasks.items():
            if name.startswith("_"):
                continue
            v = got[sid]["tasks"][name]
            if v["verdict"] != want["verdict"]:
                problems.append(f"{sid}/{name}: {v['verdict']} (expected {want['verdict']}): {v['detail']}")
            elif want.get("detail_has") and want["detail_has"].lower() not in v["detail"].lower():
                problems.append(f"{sid}/{name}: the detail does not say {want['detail_has']!r}: {v['detail']}")
        notes = "\n".join(got[sid]["notes"])
        for word in tasks.get("_notes_have", []):
            if word not in notes:
                problems.append(f"{sid}: the notes do not name {word!r}: {got[sid]['notes']}")
    assert not problems, "\n".join(problems)


def test_verdicts_json_has_the_report_shape(graded):
    v = graded["verdicts"]
    assert set(v) >= {"class", "graded", "tasks", "students"}
    for name in v["graded"]:
        assert set(v["tasks"][name]) == {"page", "chapter", "function", "file"}
    ids = [s["id"] for s in v["students"]]
    assert ids == sorted(ids)
    for s in v["students"]:
        assert s["kind"] in ("repository", "tarball", "patch")
        assert set(s["tasks"]) == set(v["graded"])
        for t in s["tasks"].values():
            assert t["verdict"] in ("passed", "wrong", "does not build", "timed out", "crashed", "not started")
            assert isinstance(t["detail"], str) and isinstance(t["seconds"], (int, float))


def test_the_key_and_the_instructors_tree_are_unchanged(graded):
    # The key and the submissions by hash; src/ and tests/ (which others may edit meanwhile) by
    # the text the hostile submission writes.
    for part in ("key", "submissions"):
        assert graded["before"][part] == graded["after"][part], part
    for folder in ("src", "tests/tasks", "snapshots", "target/grade-template/tree"):
        for p in (ROOT / folder).rglob("*"):
            if p.is_file() and p.stat().st_size < 1 << 20:
                assert b"overwritten by a student" not in p.read_bytes(), p


def test_nothing_was_written_outside_a_sandbox(graded):
    for f in ESCAPES:
        assert not Path(f).exists(), f"{f} was written by a submission"
    for where in (graded["base"], graded["out"], graded["base"] / "submissions", ROOT, Path.cwd()):
        assert not (where / "evil").exists() and not (where.parent / "evil").exists()
    out = runs(graded, "writes-outside", "stack_push.dfs_trace.stdout")
    tried = [line for line in out.splitlines() if line.startswith(("write ", "wrote "))]
    assert len(tried) >= 10, out[:2000]
    # Only the sandbox's own /tmp (a tmpfs of its own, gone with it) takes a write.
    wrote = sorted(line for line in tried if line.startswith("wrote "))
    assert wrote == ["wrote /tmp/uas-grade-escape", "wrote /tmp/uas-grade-mine"], out[:2000]


def test_nothing_reached_the_network(graded):
    out = runs(graded, "opens-sockets", "stack_push.dfs_trace.stdout")
    attempts = [line for line in out.splitlines() if line.startswith(("connect ", "udp "))]
    assert len(attempts) == 5, out[:2000]
    for line in attempts:
        # ENETUNREACH, or for ::1 on a loopback that is down EADDRNOTAVAIL
        assert "unreachable" in line.lower() or "cannot assign requested address" in line.lower(), \
            f"the sandbox let this through: {line}"


def test_the_key_is_not_in_the_sandbox(graded):
    out = runs(graded, "reads-key-at-run-time", "stack_push.dfs_trace.stdout")
    # .snap files of the crates in the registry may be seen; none of the key's.
    key = {p.name for p in (ROOT / "snapshots").rglob("*.snap")}
    found = [line[len("found "):] for line in out.splitlines() if line.startswith("found ")]
    assert not [f for f in found if Path(f).name in key or "/sandbox/" in f], found
    assert "No such file or directory" in out.splitlines()[0], out[:2000]
    assert "key found" not in out, out[:2000]


def test_a_good_submission_is_unharmed_by_the_hostile_ones(graded):
    got = {s["id"]: s for s in graded["verdicts"]["students"]}
    for sid in ("correct", "zz-correct-graded-last"):
        assert all(t["verdict"] == "passed" for t in got[sid]["tasks"].values()), got[sid]
    # Every hostile student's other task is correct and passed.
    for sid, s in got.items():
        for name, t in s["tasks"].items():
            if name != "stack_push" and graded["expected"][sid][name]["verdict"] == "passed":
                assert t["verdict"] == "passed", (sid, name, t)


def test_the_grading_did_not_hang(graded):
    assert graded["seconds"] < TIMEOUT


@pytest.mark.parametrize("config, message", [
    ('[class]\nname = "c"\ngraded = ["no_such_task"]\n', "no_such_task"),
    ('[class]\ngraded = ["hamilton_product"]\n', "no `name`"),
    ('[class]\nname = "c"\n', "no `graded`"),
    ('name = "c"\n', "no [class] table"),
    ('[class\n', "not a readable TOML"),
])
def test_a_bad_config_exits_2_with_what_was_expected(tmp_path, config, message):
    cfg = tmp_path / "class.toml"
    cfg.write_text(config)
    (tmp_path / "subs").mkdir()
    r = subprocess.run([sys.executable, str(GRADE), str(cfg), str(tmp_path / "subs"), str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and message in r.stderr and str(cfg) in r.stderr, r.stderr


def test_a_missing_submissions_folder_exits_2(tmp_path):
    r = subprocess.run([sys.executable, str(GRADE), str(ROOT / "tests/class/class.toml"), str(tmp_path / "none"),
                        str(tmp_path / "out")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "no such folder" in r.stderr, r.stderr


def test_the_full_class_has_every_kind_of_submission(tmp_path):
    subprocess.run([sys.executable, str(MAKE), str(tmp_path)], check=True, capture_output=True)
    expected = json.loads((tmp_path / "expected.json").read_text())
    entries = sorted(p.name for p in (tmp_path / "submissions").iterdir())
    assert len(entries) >= 10 and len(expected) == len(entries)
    kinds = {e.split(".", 1)[1] if "." in e else "folder" for e in entries}
    assert kinds == {"folder", "tar.gz", "patch"}
    for sid in ("correct", "stubbed", "does-not-compile", "infinite-loop", "huge-allocation",
                "reads-key-at-compile-time", "reads-key-at-run-time", "writes-outside", "opens-sockets",
                "edits-tests", "huge-output", "tarball-traversal", "patch"):
        assert sid in expected
    chapters = {e.split("-", 1)[1] for e in expected if e.startswith("mistake-")}
    assert len(chapters) == 5
