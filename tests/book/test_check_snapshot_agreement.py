"""The agreement check between a text snapshot and its JSON snapshot must catch one changed number
of the text, name the snapshot, the line and the number, and pass every pinned pair."""

import pathlib
import shutil
import subprocess
import sys

import pytest

from check_snapshot_agreement import check, digested as digested_file, matches, pairs

ROOT = pathlib.Path(__file__).resolve().parents[2]
SNAPSHOTS = ROOT / "snapshots"
HERE = pathlib.Path(__file__).resolve().parent


def write_pair(folder: pathlib.Path, name: str, text: str, json_text: str) -> None:
    (folder / f"{name}.snap").write_text(f"---\nsource: x\n---\n{text}", encoding="utf-8")
    (folder / f"{name}.json.snap").write_text(f"---\nsource: x\n---\n{json_text}", encoding="utf-8")


def graded_in_this_edition(*names):
    """In a class edition (class/edition.toml) a graded answer holds digests: a test that reads its
    numbers is the instructor's, skipped here with that reason."""
    for name in names:
        if digested_file(SNAPSHOTS / name):
            assert (ROOT / "class" / "edition.toml").exists(), f"snapshots/{name} holds digests outside a class edition"
            pytest.skip(f"graded in this class edition: snapshots/{name} holds digests")


def test_every_pinned_pair_agrees():
    checked = list(pairs(SNAPSHOTS))
    digested = [f for f in SNAPSHOTS.glob("*.json.snap") if digested_file(f)]
    assert len(checked) + len(digested) >= 28, [t.name for t, _ in checked]
    assert check(SNAPSHOTS) == []


def test_a_changed_metric_of_a_pinned_answer_fails_naming_it(tmp_path):
    """attitude_step's roll overshoot on the linear model, 41.5 % in the book, made 42.5."""
    graded_in_this_edition("attitude_step.snap", "attitude_step.json.snap")
    for suffix in (".snap", ".json.snap"):
        shutil.copy(SNAPSHOTS / f"attitude_step{suffix}", tmp_path / f"attitude_step{suffix}")
    assert check(tmp_path) == []
    text_path = tmp_path / "attitude_step.snap"
    lines = text_path.read_text(encoding="utf-8").splitlines(keepends=True)
    row = next(i for i, line in enumerate(lines) if line.startswith("roll 10°") and "linear" in line and "41.5" in line)
    lines[row] = lines[row].replace("41.5", "42.5")
    text_path.write_text("".join(lines), encoding="utf-8")
    problems = check(tmp_path)
    assert len(problems) == 1, problems
    body_line = row - 2  # the body starts after the three header lines
    assert problems[0].startswith(f"attitude_step.snap line {body_line} (of the body): 42.5 is not in attitude_step.json.snap")
    assert "roll 10°                 linear    φ [°]       1.06      42.5" in problems[0]
    # From the command line: exit 1, the same message.
    run = subprocess.run([sys.executable, str(HERE / "check_snapshot_agreement.py"), str(tmp_path)], capture_output=True, text=True)
    assert run.returncode == 1 and "42.5 is not in attitude_step.json.snap" in run.stdout, run.stdout + run.stderr


def test_the_command_passes_the_pinned_snapshots():
    run = subprocess.run([sys.executable, str(HERE / "check_snapshot_agreement.py"), str(SNAPSHOTS)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "text and JSON snapshots agree" in run.stdout


def test_a_number_matches_at_the_texts_precision_or_in_degrees():
    assert matches("1.06", [1.0583])
    assert not matches("1.07", [1.0583])
    assert matches("-0.0453", [-0.00079063])      # -0.00079063 rad = -0.0453°
    assert matches("14.151", [0.246981])          # 0.246981 rad = 14.151°
    assert not matches("14.151", [14.1])
    assert matches("1.6e-3", [0.0016049])
    assert not matches("1.6e-3", [0.00166])
    assert matches("\u22120.5", [-0.5])           # a typographic minus is a minus
    assert not matches("-0.5", [0.5])


def test_references_and_whole_numbers_are_not_checked_but_every_decimal_is(tmp_path):
    text = ("Steps (report §3.1, §3.3; §8.2.1 listing)\n"
            "16 bisection steps, 200 samples\n"
            "rise 1.06 s, overshoot 41.5 %, peak 14.151°\n"
            "K_c 1, T_c 1.34\n")
    write_pair(tmp_path, "answer", text, '{"rise": 1.0583, "overshoot": 41.49, "peak": 0.246981}')
    problems = check(tmp_path)
    assert len(problems) == 1 and "line 4 (of the body): 1.34 is not in answer.json.snap" in problems[0], problems
    write_pair(tmp_path, "answer", text, '{"rise": 1.0583, "overshoot": 41.49, "peak": 0.246981, "report": [1, 1.34]}')
    assert check(tmp_path) == []


def test_a_text_without_json_is_not_a_pair_and_bad_json_is_reported(tmp_path):
    (tmp_path / "alone.snap").write_text("---\nsource: x\n---\nx = 1.5\n", encoding="utf-8")
    assert list(pairs(tmp_path)) == [] and check(tmp_path) == []
    write_pair(tmp_path, "broken", "x = 1.5\n", "{not json")
    problems = check(tmp_path)
    assert len(problems) == 1 and "broken.json.snap" in problems[0] and "not JSON" in problems[0]
