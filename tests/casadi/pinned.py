"""Reading what the Rust side pinned and the data it started from.

The cross-checks take only two things from the Rust side: the exercise input (the same TOML file
under examples/data/ that the example reads) and the pinned answer (the JSON snapshot body).
Everything they compare against is rebuilt here with CasADi.
"""

import json
import pathlib
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def snapshot_json(name: str):
    """The body of snapshots/NAME.json.snap: everything after the second `---` line."""
    path = ROOT / "snapshots" / f"{name}.json.snap"
    text = path.read_text(encoding="utf-8")
    header_end = text.index("\n---\n", 4) + len("\n---\n")
    return json.loads(text[header_end:])


def exercise_data(file_name: str):
    """An exercise input from examples/data/."""
    with open(ROOT / "examples" / "data" / file_name, "rb") as f:
        return tomllib.load(f)
