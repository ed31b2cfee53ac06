"""The text answer and the JSON answer of an exercise agree.

An exercise pins what the book shows as `snapshots/NAME.snap` and, for the CasADi cross-checks,
a JSON view as `snapshots/NAME.json.snap`. The two are pinned separately, so a bug in a Display
impl could change what the book shows while the cross-checked JSON stays right. This check closes
that gap: for every pair, every decimal number the text prints (12.5, -0.0453, 1.6e-3) must be a
number of the JSON at the text's precision: the text's 1.06 is the JSON's 1.0583, its 14.151° is
the JSON's 0.246981 rad (a JSON value matches in degrees too, as the tables show angles). Whole
numbers (counts, indices) are not checked, nor section references ("§3.1", "report §7.2").

So the JSON view holds every number the text shows: the results, and the inputs the text echoes
(gains, geometry, settings, the report's constants the data file carries), from the same result
value the text is printed from. There is no list of exceptions.

Usage: python check_snapshot_agreement.py SNAPSHOT_DIR [NAME ...] ; exits 1 and lists, for each
text number the JSON lacks, the snapshot, the line, and the number.
"""

import json
import math
import pathlib
import sys

import re

# A decimal token; not part of a word, a version or a longer number. U+2212 is a minus too.
NUMBER = re.compile(r"(?<![\w.§])([-\u2212]?\d+\.\d+(?:[eE][-+]?\d+)?)(?![\w.])")
# A number right after "§", "report " or "Report " (and a list of them: "§3.1, §3.3") is a reference.
SECTION = re.compile(r"(§|report |Report )[\d.–\-, §]*$")
DEGREES = 180.0 / math.pi


def body(path: pathlib.Path) -> str:
    """A snapshot's body: everything after its `---` header."""
    text = path.read_text(encoding="utf-8")
    parts = text.split("---\n", 2)
    return parts[2] if len(parts) == 3 else text


def json_numbers(value) -> list[float]:
    """Every number of a JSON tree (booleans are not numbers)."""
    if isinstance(value, dict):
        return [x for v in value.values() for x in json_numbers(v)]
    if isinstance(value, list):
        return [x for v in value for x in json_numbers(v)]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)]
    return []


def text_numbers(text: str):
    """(line number, line, token) for every decimal the text prints, references left out."""
    for number, line in enumerate(text.splitlines(), start=1):
        for m in NUMBER.finditer(line):
            if SECTION.search(line[: m.start()]):
                continue
            yield number, line, m.group(1)


def matches(token: str, values: list[float]) -> bool:
    """`token` is one of `values` as the text shows it: equal at its decimals (or, for 1.6e-3, at
    its mantissa's significant digits), plain or converted from radians to degrees."""
    token = token.replace("\u2212", "-")
    x = float(token)
    mantissa = re.split("[eE]", token)[0]
    decimals = len(mantissa.split(".")[1])
    exponent = int(re.split("[eE]", token)[1]) if re.search("[eE]", token) else 0
    # Half a unit of the last digit shown; the 1e-4 slack covers the JSON's own rounding to
    # 9 decimals and a text that rounded a tie the other way.
    tolerance = 0.5 * 10.0 ** (exponent - decimals) * 1.0001
    return any(abs(v - x) <= tolerance or abs(v * DEGREES - x) <= tolerance for v in values)


def check_pair(text_path: pathlib.Path, json_path: pathlib.Path) -> list[str]:
    """The problems of one pair: each text number the JSON lacks, with its line."""
    try:
        values = json_numbers(json.loads(body(json_path)))
    except json.JSONDecodeError as e:
        return [f"{json_path}: not JSON: {e}"]
    problems = []
    for number, line, token in text_numbers(body(text_path)):
        if not matches(token, values):
            problems.append(
                f"{text_path.name} line {number} (of the body): {token} is not in {json_path.name} "
                f"(at its {len(re.split('[eE]', token)[0].split('.')[1])} decimals, nor in degrees)\n"
                f"    {line.strip()}"
            )
    return problems


def pairs(snapshot_dir: pathlib.Path, names=()):
    """(text, json) for every NAME.snap that has a NAME.json.snap, or just those named."""
    for json_path in sorted(snapshot_dir.glob("*.json.snap")):
        name = json_path.name[: -len(".json.snap")]
        text_path = snapshot_dir / f"{name}.snap"
        if text_path.exists() and (not names or name in names):
            if any(digested(p) for p in (text_path, json_path)):
                # A class edition's graded answer (scripts/class_edition.py): no numbers to compare;
                # the instructor's tree compares them.
                continue
            yield text_path, json_path


def digested(path: pathlib.Path) -> bool:
    """A class edition's graded answer: salted digests of its lines, not its lines."""
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
    import class_edition  # the one reader of the digest format

    return class_edition.read_digests(path.read_text(encoding="utf-8")) is not None


def check(snapshot_dir: pathlib.Path, names=()) -> list[str]:
    return [p for text_path, json_path in pairs(snapshot_dir, names) for p in check_pair(text_path, json_path)]


def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[-3], file=sys.stderr)
        return 2
    snapshot_dir = pathlib.Path(argv[1])
    problems = check(snapshot_dir, set(argv[2:]))
    checked = len(list(pairs(snapshot_dir, set(argv[2:]))))
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} number(s) of a text snapshot not in its JSON snapshot ({checked} pairs checked)")
        return 1
    print(f"text and JSON snapshots agree ({checked} pairs)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
