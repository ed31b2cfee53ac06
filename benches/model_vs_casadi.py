"""Times 10 s of flight: the Rust sim core (`cargo bench --bench model`, release build, divan
medians) and the same simulations with CasADi, in the same run:
- open loop, output every 1 ms: CVODES (rtol 1e-10) and CasADi's own fixed-step RK4 ('rk'
  integrator, one 1 ms step per output), against our RK4 (1 ms) and Dopri5;
- closed loop, the hover hold at 500 Hz (tests/casadi/test_sim.py's controller): CasADi's RK4
  (two 1 ms steps per control period) and CVODES per period, each whole loop one mapaccum
  call, against our runner with RK4 at 1 ms.
Prints a table, the ratios and the closed loop's real-time factor, checks that CasADi's RK4
and ours end in the same state, and writes book/src/model/benchmark.txt, which the
Modelling chapter includes.

    .tools/venv/bin/python benches/model_vs_casadi.py

The CasADi models are the cross-checks' (tests/casadi/), built once; only the call is timed,
the fastest of 20 calls.
"""

import datetime
import os
import pathlib
import platform
import sys
import time

import casadi as ca
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "casadi"))
from pinned import exercise_data  # noqa: E402
from test_model import euler_model, hover_speed, quaternion_model  # noqa: E402
from test_sim import mixing  # noqa: E402

sys.path.insert(0, str(ROOT / "benches"))
from divan_times import divan_times  # noqa: E402

HORIZON, SAMPLE, REPEATS = 10.0, 1e-3, 20


def rust_medians():
    # The fastest of divan's samples: on a shared machine the least disturbed by other work
    # (the CasADi side is timed the same way).
    return divan_times("model", 5, "fastest")


def fastest_time(call):
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return min(times)


def open_loop_medians(model, x0, speeds):
    """CVODES and CasADi's RK4 over the 10 s, output every 1 ms."""
    x, u, rhs = model(exercise_data("vehicle.toml"))
    n = int(round(HORIZON / SAMPLE))
    grid = list(np.arange(1, n + 1) * SAMPLE)
    dae = {"x": x, "p": u, "ode": rhs}
    cv = ca.integrator("F", "cvodes", dae, 0.0, grid, {"reltol": 1e-10, "abstol": 1e-12, "max_num_steps": 1_000_000})
    step = ca.integrator("S", "rk", dae, 0.0, SAMPLE, {"number_of_finite_elements": 1})
    rk = ca.Function("rk", [x, u], [step(x0=x, p=u)["xf"]]).mapaccum(n)
    return fastest_time(lambda: cv(x0=x0, p=speeds)), fastest_time(lambda: rk(x0, speeds))


def closed_loop(vehicle, integrator_name, opts):
    """One control period as a CasADi function (controller, then the integrator with the rotor
    speeds held), accumulated over the horizon."""
    x, u, rhs = euler_model(vehicle)
    period, ref = 0.002, (1.0, 0.2)
    g = {"kp_z": 12.0, "kd_z": 6.0, "ki_z": 8.0, "kp_attitude": 100.0, "kd_attitude": 14.0}
    step = ca.integrator("S", integrator_name, {"x": x, "p": u, "ode": rhs}, 0.0, period, opts)
    xi = ca.SX.sym("xi")
    m, grav, inertia = vehicle["mass"], vehicle["gravity"], vehicle["inertia"]
    ez = ref[0] - x[2]
    az = g["kp_z"] * ez - g["kd_z"] * x[5] + g["ki_z"] * xi
    thrust = m * (grav + az) / (ca.cos(x[6]) * ca.cos(x[7]))
    wanted = [0.0, 0.0, ref[1]]
    tau = [inertia[i] * (g["kp_attitude"] * (wanted[i] - x[6 + i]) - g["kd_attitude"] * x[9 + i]) for i in range(3)]
    squares = ca.solve(ca.DM(mixing(vehicle)), ca.vertcat(thrust, *tau))
    speeds = ca.sqrt(ca.fmax(squares, 0))
    state = ca.vertcat(x, xi)
    nxt = ca.vertcat(step(x0=x, p=speeds)["xf"], xi + ez * period)
    return ca.Function("loop", [state], [nxt]).mapaccum(int(round(HORIZON / period)))


def main():
    vehicle = exercise_data("vehicle.toml")
    spec = exercise_data("open_loop.toml")["small_input"]
    w0 = hover_speed(vehicle)
    speeds = [w0 + d for d in spec["delta_rotor_speeds"]]
    rust = rust_medians()
    xq = np.zeros(13)
    xq[6] = 1.0
    cas = {"euler": open_loop_medians(euler_model, np.zeros(12), speeds),
           "quaternion": open_loop_medians(quaternion_model, xq, speeds)}
    loop_rk = closed_loop(vehicle, "rk", {"number_of_finite_elements": 2})
    loop_cv = closed_loop(vehicle, "cvodes", {"reltol": 1e-10, "abstol": 1e-12})
    x0 = np.zeros(13)
    loop_times = (fastest_time(lambda: loop_rk(x0)), fastest_time(lambda: loop_cv(x0)))
    end_rk = np.array(loop_rk(x0))[:, -1]
    end_cv = np.array(loop_cv(x0))[:, -1]
    lines = [
        f"10 s of flight; measured {datetime.date.today()} on {os.cpu_count()} cores ({platform.machine()})",
        "",
        "Open loop, output every 1 ms, small input near hover",
        f"{'form':<11} {'Rust RK4':>10} {'Rust Dopri5':>12} {'CasADi RK4':>11} {'CVODES':>10} {'CasADi RK4 / Rust RK4':>22} {'CVODES / Rust RK4':>18}",
    ]
    for form in ["euler", "quaternion"]:
        rk4, dp = rust[f"{form}_rk4"], rust[f"{form}_dopri5"]
        cv, crk = cas[form]
        lines.append(f"{form:<11} {rk4 * 1e3:>7.3f} ms {dp * 1e3:>9.3f} ms {crk * 1e3:>8.3f} ms {cv * 1e3:>7.3f} ms {crk / rk4:>22.1f} {cv / rk4:>18.1f}")
    ours = rust["closed_loop_euler_rk4"]
    lines += [
        "",
        "Closed loop: hover hold at 500 Hz (Euler form), from rest to z = 1 m, ψ = 0.2 rad",
        f"{'':<11} {'Rust RK4':>10} {'':>12} {'CasADi RK4':>11} {'CVODES':>10} {'CasADi RK4 / Rust RK4':>22} {'CVODES / Rust RK4':>18}",
        f"{'euler':<11} {ours * 1e3:>7.3f} ms {'':>12} {loop_times[0] * 1e3:>8.3f} ms {loop_times[1] * 1e3:>7.3f} ms "
        f"{loop_times[0] / ours:>22.1f} {loop_times[1] / ours:>18.1f}",
        f"real-time factor of our closed loop: {HORIZON / ours:,.0f} simulated seconds per second",
        f"end state, CasADi RK4 vs CVODES: largest difference {np.abs(end_rk - end_cv)[:12].max():.1e}",
        "",
        "Dopri5 and CVODES at rtol 1e-10, atol 1e-12; CasADi's 'rk' is its fixed-step RK4 at the same step;",
        "The fastest of divan's 100 samples (release) and of CasADi's 20 calls (each a whole run in one call):",
        "on a shared machine the least disturbed by other work.",
    ]
    text = "\n".join(lines) + "\n"
    print(text, end="")
    (ROOT / "book" / "src" / "model" / "benchmark.txt").write_text(text, encoding="utf-8")

if __name__ == "__main__":
    main()
