"""Reading divan's table: `cargo bench --bench NAME` run from Python, each benchmark's time in
seconds from the column asked for. Shared by the scripts that compare our benchmarks with
CasADi in the same run."""

import pathlib
import re
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]
UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
# divan's columns: fastest │ slowest │ median │ mean │ samples │ iters
COLUMNS = {"fastest": 0, "slowest": 1, "median": 2, "mean": 3}


def divan_times(bench: str, expected: int, column: str) -> dict:
    """{benchmark name: seconds} for the `expected` benchmarks of `cargo bench --bench bench`."""
    out = subprocess.run(["cargo", "bench", "--quiet", "--bench", bench], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    times = {}
    for line in out.splitlines():
        m = re.match(r"^\W*(\w+)\s+(.*)$", line)
        if not m or "│" not in m.group(2):
            continue
        cells = [c.strip() for c in m.group(2).split("│")]
        value = re.match(r"([\d.]+)\s*(\S+)", cells[COLUMNS[column]])
        if value and value.group(2) in UNITS:
            times[m.group(1)] = float(value.group(1)) * UNITS[value.group(2)]
    if len(times) != expected:
        raise SystemExit(f"could not read {expected} benchmarks from the divan table:\n{out}")
    return times
