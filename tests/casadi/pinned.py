"""Reading what the Rust side pinned and the data it started from.

The cross-checks take only two things from the Rust side: the exercise input (the same TOML file
under examples/data/ that the example reads) and the pinned answer (the JSON snapshot body).
Everything they compare against is rebuilt here with CasADi.
"""

import json
import pathlib
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def snapshot_text(file_name: str) -> str:
    """The text of snapshots/FILE_NAME. In a class edition (class/edition.toml) a graded answer's
    snapshot holds digests, not numbers: the cross-check that reads it is the instructor's, and
    is skipped there with that reason; anywhere else a digested snapshot is an error."""
    text = (ROOT / "snapshots" / file_name).read_text(encoding="utf-8")
    sys.path.insert(0, str(ROOT / "scripts"))
    import class_edition  # the one reader of the digest format

    if class_edition.read_digests(text) is not None:
        if not (ROOT / "class" / "edition.toml").exists():
            raise AssertionError(f"snapshots/{file_name} holds a class edition's digests, but this is not "
                                 "a class edition (no class/edition.toml): restore the answer key")
        import pytest
        pytest.skip(f"graded in this class edition: snapshots/{file_name} holds digests; the "
                    "instructor's tree cross-checks it")
    return text


def snapshot_json(name: str):
    """The body of snapshots/NAME.json.snap: everything after the second `---` line."""
    text = snapshot_text(f"{name}.json.snap")
    header_end = text.index("\n---\n", 4) + len("\n---\n")
    return json.loads(text[header_end:])


def exercise_data(file_name: str):
    """An exercise input from examples/data/."""
    with open(ROOT / "examples" / "data" / file_name, "rb") as f:
        return tomllib.load(f)
