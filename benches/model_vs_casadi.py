"""Times 10 s of flight at a 1 kHz output rate: the Rust model (`cargo bench --bench model`,
release build, divan medians) and the same simulation with CasADi's CVODES, in the same run.
Prints a table and the ratios, and writes them to book/src/modelling/benchmark.txt, which the
Modelling chapter includes.

    .tools/venv/bin/python benches/model_vs_casadi.py

The CasADi model is the cross-check's (tests/casadi/test_model.py), built once; only the
integrator call is timed, the median of 20 calls.
"""

import datetime
import os
import pathlib
import platform
import re
import statistics
import subprocess
import sys
import time

import casadi as ca
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "casadi"))
from pinned import exercise_data  # noqa: E402
from test_model import euler_model, hover_speed, quaternion_model  # noqa: E402

HORIZON, SAMPLE, REPEATS = 10.0, 1e-3, 20
UNITS = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def rust_medians():
    out = subprocess.run(["cargo", "bench", "--quiet", "--bench", "model"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    medians = {}
    for line in out.splitlines():
        m = re.match(r"^\W*(\w+)\s+[\d.]+\s*\S+\s*│\s*[\d.]+\s*\S+\s*│\s*([\d.]+)\s*(\S+)", line)
        if m:
            medians[m.group(1)] = float(m.group(2)) * UNITS[m.group(3)]
    if len(medians) != 4:
        raise SystemExit(f"could not read the divan table:\n{out}")
    return medians


def cvodes_median(model, x0, speeds):
    x, u, rhs = model(exercise_data("vehicle.toml"))
    grid = list(np.arange(1, int(round(HORIZON / SAMPLE)) + 1) * SAMPLE)
    opts = {"reltol": 1e-10, "abstol": 1e-12, "max_num_steps": 1_000_000}
    f = ca.integrator("F", "cvodes", {"x": x, "p": u, "ode": rhs}, 0.0, grid, opts)
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        f(x0=x0, p=speeds)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    vehicle = exercise_data("vehicle.toml")
    spec = exercise_data("open_loop.toml")["small_input"]
    w0 = hover_speed(vehicle)
    speeds = [w0 + d for d in spec["delta_rotor_speeds"]]
    rust = rust_medians()
    xq = np.zeros(13)
    xq[6] = 1.0
    cv = {"euler": cvodes_median(euler_model, np.zeros(12), speeds), "quaternion": cvodes_median(quaternion_model, xq, speeds)}
    lines = [
        f"10 s of flight, output every 1 ms, small input near hover; measured {datetime.date.today()} on {os.cpu_count()} cores ({platform.machine()})",
        "",
        f"{'form':<11} {'Rust RK4 1 ms':>14} {'Rust Dopri5':>12} {'CVODES':>10} {'CVODES / Dopri5':>16} {'CVODES / RK4':>13}",
    ]
    for form in ["euler", "quaternion"]:
        rk4, dp, c = rust[f"{form}_rk4"], rust[f"{form}_dopri5"], cv[form]
        lines.append(f"{form:<11} {rk4 * 1e3:>11.3f} ms {dp * 1e3:>9.3f} ms {c * 1e3:>7.3f} ms {c / dp:>16.1f} {c / rk4:>13.1f}")
    lines += ["", "Dopri5 and CVODES at rtol 1e-10, atol 1e-12; Rust medians from divan (release), CVODES the median of 20 calls."]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    (ROOT / "book" / "src" / "modelling" / "benchmark.txt").write_text(text, encoding="utf-8")


if __name__ == "__main__":
    main()
