"""Times the minimum-snap QPs: ours (`cargo bench --bench trajectory`, release build, divan
medians: building the QP, clarabel's set-up and solve) and CasADi's qpOASES on the same QPs in the
same run. Prints a table and writes it to book/src/trajectory/benchmark.txt, which the
minimum-snap page includes.

    .tools/venv/bin/python benches/min_snap_vs_casadi.py

The CasADi QP is the cross-check's (tests/casadi/test_min_snap.py), its matrices H, A evaluated
once. "qpOASES with set-up" times creating the conic solver from H and A and one solve; "solve
only" a call of an already created solver. Medians of 3 calls.
"""

import datetime
import os
import pathlib
import platform
import statistics
import sys
import time
import tomllib

import casadi as ca
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "casadi"))
from test_min_snap import build_qp, problem_from_file  # noqa: E402

sys.path.insert(0, str(ROOT / "benches"))
from divan_times import divan_times  # noqa: E402

REPEATS = 3  # qpOASES takes seconds on the 10-segment QP; a few calls give a stable median


def rust_medians():
    return divan_times("trajectory", 2, "median")


def qpoases_medians(p):
    x, cost, g, lbg, ubg = build_qp(p)
    zero = np.zeros(x.shape[0])
    h = ca.Function("H", [x], [ca.hessian(cost, x)[0]])(zero)
    a = ca.Function("A", [x], [ca.jacobian(g, x)])(zero)
    g0 = np.array(ca.Function("g0", [x], [g])(zero)).ravel()
    lba, uba = np.array(lbg) - g0, np.array(ubg) - g0
    opts = {"printLevel": "none", "error_on_fail": True}
    def setup_and_solve():
        s = ca.conic("S", "qpoases", {"h": h.sparsity(), "a": a.sparsity()}, opts)
        return s(h=h, a=a, lba=lba, uba=uba)
    solver = ca.conic("S", "qpoases", {"h": h.sparsity(), "a": a.sparsity()}, opts)
    def solve():
        return solver(h=h, a=a, lba=lba, uba=uba)
    out = {}
    for name, f in [("with set-up", setup_and_solve), ("solve only", solve)]:
        times = []
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            f()
            times.append(time.perf_counter() - t0)
        out[name] = statistics.median(times)
    return out, x.shape[0], a.shape[0]


def main():
    rust = rust_medians()
    with open(ROOT / "benches" / "min_snap_ten.toml", "rb") as f:
        ten = tomllib.load(f)
    problems = [
        ("maze_3_segments", "§6.4 maze, 3 segments", problem_from_file("min_snap.toml")),
        ("zigzag_10_segments", "zigzag, 10 segments", problem_from_file(None, ten)),
    ]
    lines = [
        f"Minimum-snap QPs, degree 7, 3 axes; measured {datetime.date.today()} on {os.cpu_count()} cores ({platform.machine()})",
        "",
        f"{'problem':<23} {'unknowns':>8} {'rows':>5} {'ours (clarabel)':>16} {'qpOASES with set-up':>20} {'qpOASES solve only':>19} {'ratio':>6}",
    ]
    for key, label, p in problems:
        q, n, rows = qpoases_medians(p)
        ours = rust[key]
        lines.append(
            f"{label:<23} {n:>8} {rows:>5} {ours * 1e3:>13.3f} ms {q['with set-up'] * 1e3:>17.3f} ms {q['solve only'] * 1e3:>16.3f} ms {q['with set-up'] / ours:>6.2f}"
        )
    lines += [
        "",
        "ours: building the QP, clarabel's set-up and solve (divan median, release build).",
        "ratio: qpOASES with set-up / ours (above 1: ours is faster). Medians of 3 calls for qpOASES.",
        "solve only: a repeated call of one created solver, which qpOASES hot-starts from its last working set.",
    ]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    (ROOT / "book" / "src" / "trajectory" / "benchmark.txt").write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
