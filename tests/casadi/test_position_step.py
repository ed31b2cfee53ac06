"""Position-step cross-check (report §3.3): the cascaded position loop re-flown with CasADi and
measured with python-control, against the pinned text tables snapshots/position_step.snap and
position_step_measured_rate.snap.

Taken from the Rust side: the inputs (examples/data/vehicle.toml, position_step.toml,
position_step_measured_rate.toml) and the pinned tables (parsed from their text; there is no
JSON for this exercise). Rebuilt here: every run of both files, step metrics, altitude extremes
and where a run stops.

Reused from test_control.py (by import): the hover Jacobians (fixture `hover`), the gains
layout, the measured-rate controller `make_controller` (it *is* the measured-rate file's
controller: attitude on the Euler-angle rates, position on ṗ, altitude on ż), c2d's ZOH plant,
the continuous and sampled Jacobians (`hover_jacobian`, `sampled_step`) and `kept_block`.
Written here, and why: `make_controller` has the derivative term wired to the measured rate and
keeps no previous error, so the derivative on the error (position_step.toml's attitude PIDs) is
a controller of its own (`errors` + `attitude_altitude`, checked to equal `make_controller`
where they overlap); `sampled_step` and `fly` fly a controller from hover at every instant, and
a 'dropped' run needs the rotors off for the first samples with the controller's state frozen,
so the sampled loop and the flight are written again with per-step flags.

What the Rust side does (src/control/{position_step,position,attitude,pid,flight}.rs) and is
rebuilt here:
- the controller, at every control instant t_k = k h (h = control period), from s_k:
  a_x, a_y = PID(p* − p; ṗ); a_b = R_z(ψ)ᵀ a; θ* = a_b,x / g; φ* = −a_b,y / g; the attitude
  PIDs on e = Θ* − Θ, altitude on z* − z with ż; T = m (g + a_z) / max(cos φ cos θ, 0.1);
  τ = diag(I) a; Ω = √max(M⁻¹[T, τ], 0); the integrals advance by e_k h after the update;
- derivative on the error (position_step.toml, attitude only): +K_d (e_k − e_{k−1}) / h, a
  backward difference at the control period, 0 on a PID's first call. With e = Θ* − Θ it is
  K_d (Θ̇* − Θ̇): the measured-rate term plus K_d times the tilt reference's rate. For ψ (ψ* = 0)
  it is the backward difference of −ψ instead of the Euler rate;
- a 'dropped' run: the rotors at Ω = 0 while t_k < free_fall, the inner controller not called
  at all (integrals 0, no previous error), so at the first instant at or after free_fall it
  starts as a new controller;
- the zero-order hold, and RK4 at the integrator step between instants. Here: c2d's exp(A h)
  for the hover-linear model, RK4 at h / 10 for the nonlinear Euler form;
- the bounds: before each update, a run whose |φ| or |θ| exceeds π/3 (TILT_BOUND) stops; its
  log (and so its metrics and z extremes) ends at the instant before, the time printed.

1. Derivative on the error: every run against the pinned table, to its printed decimals.
2. Derivative on the measured rate: the same, and the claims (no run settles, the oscillation
   grows, most runs leave 60° of tilt: where and with what angle, to the printed decimals).
3. Continuous time, on the hover-linear plant with both loops (CasADi Jacobians): on the
   measured rate the cascade has a pair with positive real part; on the error (modelled as the
   exact derivative ė = ∂e/∂s · ṡ, which needs no input: ṡ's rows that e depends on are free
   of the rotor speeds, asserted) it is stable. Why: per horizontal axis the inner loop takes
   θ* to θ through T(s) = N(s) / den(s), den = s³ + K_d s² + K_p s + K_i, with N = K_p s + K_i
   on the measured rate and N = K_d s² + K_p s + K_i on the error (the reference's rate
   passes). The outer loop is L(s) = T(s) (K_d,x s + K_p,x) / (s (s + D/m)): the double
   integrator's −180° and the PD's lead leave it no room for T's lag at its crossover, 100° on
   the measured rate (phase margin −17.5° at 1.05 rad/s), 58° on the error (+25.8° at
   1.33 rad/s; python-control's margin, asserted). The characteristic polynomial per axis,
   s (s + D/m) den + N (K_d,x s + K_p,x), is checked against the Jacobians' eigenvalues. Both
   continuous results are then compared with the sampled loops (log λ / h of the
   ZOH-discretized Jacobian; the backward difference's three extra eigenvalues sit near 0)
   and, for the stable loop, with the re-flown response.
"""

import math
import re

import casadi as ca
import control
import numpy as np
import pytest

from pinned import ROOT, exercise_data, snapshot_text
from test_control import (  # noqa: F401  (hover, vehicle: fixtures used by name)
    LOOPS,
    RK4_SUBSTEPS,
    gains_vector,
    hover,
    hover_jacobian,
    kept_block,
    make_controller,
    nearest_match,
    pid_triple,
    sampled_step,
    vehicle,
    zoh_plant,
)
from test_model import euler_model
from test_sim import mixing

FILES = {"error": "position_step", "measured": "position_step_measured_rate"}
STARTS = ("hover", "dropped")
MODELS = ("linear", "nonlinear")
TILT_BOUND = math.pi / 3          # src/control/flight.rs
MIN_TILT_COSINE = 0.1             # src/control/attitude.rs
# The sampled loop's state: [p, ṗ, Θ, ω] (12), ∫e of (φ, θ, ψ, z, x, y) (6), the attitude
# PIDs' previous errors (3, used with the derivative on the error).
NS = 21
POSITION_INTEGRALS = (16, 17)

# Tolerances. Our re-flight against RK4 at the control period (what our side integrates with:
# RK4 at h with the input held, built here with the same controller) differs by at most 6e-9
# (m or rad) over every run of both files, to the last logged sample (measured: 1.7e-10 on the
# stable runs, 5.9e-9 on the growing ones). The pinned values are rounded to their printed
# decimals: each is compared within half a unit of its last decimal plus STATE_TOL. Measured
# when set: every value of both tables (metrics, z, stop angles) rounds to its printed string,
# the closest to a rounding edge at 0.997 of half a unit (a peak); every time the same sample.
STATE_TOL = 1e-7
# Times are sample times (0.01 s apart) printed to 0.01 s: the same sample, exactly.
TIME_TOL = 1e-9


# ---------------------------------------------------------------------------------------------
# The pinned tables


NUMBER = r"-?\d+(?:\.\d+)?"


def value(text):
    return None if text == "never" else float(text)


def pinned_table(name):
    """snapshots/NAME.snap's body as {'metrics': {(label, model, channel): {column: value}},
    'altitude': {(label, model): (lowest, highest, end)}, 'stops': {(label, model): (t, channel,
    value, min, max)}, 'header': lines}. Rows are matched by their fields, not by columns."""
    text = snapshot_text(f"{name}.snap")
    body = text[text.index("\n---\n", 4) + len("\n---\n"):]
    label = r"(?P<label>.+?\((?:hover|dropped|running)\))"
    model = r"(?P<model>linear|nonlinear)"
    metrics_row = re.compile(
        rf"^{label}\s+{model}\s+(?P<channel>[xy]) \[m\]\s+(?P<rise>{NUMBER}|never)\s+(?P<overshoot>{NUMBER})"
        rf"\s+(?P<peak>{NUMBER})\s+(?P<peak_time>{NUMBER})\s+(?P<settling>{NUMBER}|never)\s+(?P<ss_error>{NUMBER})\s*$")
    altitude_row = re.compile(rf"^{label}\s+{model}\s+(?P<lo>{NUMBER})\s+(?P<hi>{NUMBER})\s+(?P<end>{NUMBER})\s*$")
    stop_row = re.compile(
        rf"^\s+{label} \({model}\): stopped at t = (?P<t>{NUMBER}) s: (?P<channel>\S+) = (?P<value>{NUMBER}) "
        rf"left its bounds \[(?P<min>{NUMBER}), (?P<max>{NUMBER})\]\s*$")
    table = {"metrics": {}, "altitude": {}, "stops": {}, "header": []}
    section = "header"
    for line in body.splitlines():
        if line.startswith("step ") and "channel" in line:
            section = "metrics"
            continue
        if line.startswith("Altitude during each run"):
            section = "altitude"
            continue
        if (m := stop_row.match(line)):
            key = (m["label"], m["model"])
            table["stops"][key] = (float(m["t"]), m["channel"], float(m["value"]), float(m["min"]), float(m["max"]))
        elif section == "metrics" and (m := metrics_row.match(line)):
            row = {k: value(m[k]) for k in ("rise", "overshoot", "peak", "peak_time", "settling", "ss_error")}
            table["metrics"][(m["label"], m["model"], m["channel"])] = row
        elif section == "altitude" and (m := altitude_row.match(line)):
            table["altitude"][(m["label"], m["model"])] = (float(m["lo"]), float(m["hi"]), float(m["end"]))
        elif section == "header":
            table["header"].append(line)
    return table


def printed_close(ours, pinned, decimals, tol=STATE_TOL):
    """Whether `ours` (unrounded) is what our side printed as `pinned` at `decimals`."""
    return abs(ours - pinned) <= 0.5 * 10.0 ** -decimals + tol


# ---------------------------------------------------------------------------------------------
# The controller with the derivative on the error, and the sampled loop


def _pid_terms(g, integral, loop, error):
    i = LOOPS.index(loop)
    return g[3 * i] * error + g[3 * i + 1] * integral[i], g[3 * i + 2]


def errors(v):
    """e(x, ∫e, r, gains) = (φ* − φ, θ* − θ, ψ* − ψ, z* − z, x* − x, y* − y), the tilts from the
    position PIDs (derivative on ṗ): a = PID, a_b = R_z(ψ)ᵀ a, θ* = a_b,x / g, φ* = −a_b,y / g."""
    p, integral, ref, g = ca.SX.sym("x", 12), ca.SX.sym("integral", 6), ca.SX.sym("r", 6), ca.SX.sym("gains", 18)
    ex, ey = ref[0] - p[0], ref[1] - p[1]
    (px, kdx), (py, kdy) = _pid_terms(g, integral, "x", ex), _pid_terms(g, integral, "y", ey)
    ux, uy = px - kdx * p[3], py - kdy * p[4]
    c, s = ca.cos(p[8]), ca.sin(p[8])
    theta_ref, phi_ref = (c * ux + s * uy) / v["gravity"], -((-s * ux + c * uy) / v["gravity"])
    e = ca.vertcat(phi_ref - p[6], theta_ref - p[7], ref[5] - p[8], ref[2] - p[2], ex, ey)
    return ca.Function("errors", [p, integral, ref, g], [e])


def attitude_altitude(v):
    """Ω(x, ∫e, e, gains, rate): the attitude + altitude controller given the errors and the
    rate each attitude PID's derivative opposes (u = K_p e + K_i ∫e − K_d rate, as pid.rs:
    rate = −ė on the error, the Euler rate on the measurement); altitude on ż."""
    p, integral, e = ca.SX.sym("x", 12), ca.SX.sym("integral", 6), ca.SX.sym("e", 6)
    g, rate = ca.SX.sym("gains", 18), ca.SX.sym("rate", 3)
    accel = []
    for i in range(3):
        pi_terms, kd = _pid_terms(g, integral, LOOPS[i], e[i])
        accel.append(pi_terms - kd * rate[i])
    pz, kdz = _pid_terms(g, integral, "altitude", e[3])
    a_z = pz - kdz * p[5]
    thrust = v["mass"] * (v["gravity"] + a_z) / ca.fmax(ca.cos(p[6]) * ca.cos(p[7]), MIN_TILT_COSINE)
    torque = [v["inertia"][i] * accel[i] for i in range(3)]
    squares = ca.DM(np.linalg.inv(mixing(v))) @ ca.vertcat(thrust, *torque)
    return ca.Function("attitude_altitude", [p, integral, e, g, rate], [ca.sqrt(ca.fmax(squares, 0))])


def plant_over_period(v, hover, model, period):
    """x_{k+1} = P(x_k, Ω) with Ω held: c2d's exp(A h) (linear), RK4 at h / 10 (nonlinear)."""
    w0 = hover[0]
    x, w = ca.SX.sym("x", 12), ca.SX.sym("w", 4)
    if model == "linear":
        ad, bd = zoh_plant(hover, period)
        return ca.Function("plant", [x, w], [ca.DM(ad) @ x + ca.DM(bd) @ (w - w0)])
    xs, us, rhs = euler_model(v)
    f = ca.Function("euler", [xs, us], [rhs])
    h, nxt = period / RK4_SUBSTEPS, x
    for _ in range(RK4_SUBSTEPS):
        k1 = f(nxt, w)
        k2 = f(nxt + h / 2 * k1, w)
        k3 = f(nxt + h / 2 * k2, w)
        k4 = f(nxt + h * k3, w)
        nxt = nxt + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("plant", [x, w], [nxt])


def sampled_loop(v, hover, model, derivative_of, period):
    """s_{k+1} = F(s_k, r, gains, (active, started)). active = 0: the rotors stopped and the
    controller's state untouched (the drop); started = 0: a PID's first call (no previous error:
    no derivative term on the error)."""
    s, r, g, flags = ca.SX.sym("s", NS), ca.SX.sym("r", 6), ca.SX.sym("gains", 18), ca.SX.sym("flags", 2)
    active, started = flags[0], flags[1]
    if derivative_of == "error":
        e = errors(v)(s[:12], s[12:18], r, g)
        rate = ca.if_else(started, -((e[:3] - s[18:21]) / period), 0)
        speeds = attitude_altitude(v)(s[:12], s[12:18], e, g, rate)
    else:
        speeds, e = make_controller(v, True)(s[:12], s[12:18], r, g)
    nxt = ca.vertcat(
        plant_over_period(v, hover, model, period)(s[:12], active * speeds),
        s[12:18] + active * period * e,
        ca.if_else(active, e[:3], s[18:21]),
    )
    return ca.Function("F", [s, r, g, flags], [nxt])


def fly(step, n, reference, gains, takeover, running=False):
    """s_0 … s_n (columns) from hover, the controller off before instant `takeover`. `running`:
    the PIDs already running at rest before instant 0 (the other start rule): a previous error
    of 0 (the state's initial zeros) at the first update, so the derivative on the error sees
    the step there."""
    flags = np.zeros((2, n))
    flags[0, takeover:] = 1.0
    flags[1, takeover if running else takeover + 1:] = 1.0
    chunk = math.gcd(n, 100)
    s, r, g, f = ca.MX.sym("s", NS), ca.MX.sym("r", 6), ca.MX.sym("g", 18), ca.MX.sym("f", 2, chunk)
    inner = step.mapaccum(chunk)(s, r, g, f)
    outer = ca.Function("chunk", [s, r, g, f], [inner[:, -1], inner]).mapaccum("run", n // chunk, 1)
    _, states = outer(np.zeros(NS), reference, gains, flags)
    return np.hstack([np.zeros((NS, 1)), np.array(states)])


def file_gains(problem):
    return gains_vector(problem["attitude"], problem["altitude"], pid_triple(problem["position"]))


def flights(v, hover, kind):
    """Every run of the file: {(label, model): {'times', 'states' (the logged samples),
    'stop': None or (t, channel, value at the instant it left), 'min_tilt_cosine'}}."""
    problem = exercise_data(FILES[kind] + ".toml")
    derivative_of = problem["attitude"].get("derivative_of", "measurement")
    assert derivative_of == kind or (kind == "measured" and derivative_of == "measurement")
    for table in ("position", "altitude"):
        assert problem[table].get("derivative_of", "measurement") == "measurement", table
    loop = problem["loop"]
    period = loop["control_period"]
    # Our side logs (and measures) every control instant here.
    assert loop["log_step"] == period
    n = int(round(loop["horizon"] / period))
    assert abs(n * period - loop["horizon"]) < 1e-9
    # The first control instant not before free_fall (t_k = k h as our runner computes it).
    takeover = next(k for k in range(n) if k * period >= problem["dropped"]["free_fall"])
    gains = file_gains(problem)
    # As our side: the hover runs again with the PIDs already running, when a PID of the file
    # differentiates the error (otherwise the start rule changes nothing).
    starts = STARTS + (("running",) if derivative_of == "error" else ())
    runs = {}
    for model in MODELS:
        step = sampled_loop(v, hover, model, derivative_of, period)
        for spec in problem["step"]:
            reference = np.array([spec.get("x", 0.0), spec.get("y", 0.0), 0, 0, 0, 0], dtype=float)
            for start in starts:
                states = fly(step, n, reference, gains, takeover if start == "dropped" else 0, running=start == "running")
                times = np.arange(n + 1) * period
                tilt = np.abs(states[6:8]) > TILT_BOUND
                left = np.nonzero(tilt.any(axis=0) | ~np.isfinite(states[:12]).all(axis=0))[0]
                stop = None
                end = n + 1
                if len(left):
                    k = int(left[0])
                    assert k > 0
                    channel = "φ" if tilt[0, k] else "θ"
                    stop = (times[k - 1], channel, states[6 if channel == "φ" else 7, k])
                    end = k
                logged = states[:, :end]
                runs[(f"{spec['name']} ({start})", model)] = {
                    "spec": spec,
                    "times": times[:end],
                    "states": logged,
                    "stop": stop,
                    # The controller was called on these states only (every logged one).
                    "min_tilt_cosine": float(np.min(np.cos(logged[6]) * np.cos(logged[7]))),
                }
    return problem, runs


@pytest.fixture(scope="module")
def error_runs(vehicle, hover):
    return flights(vehicle, hover, "error")


@pytest.fixture(scope="module")
def measured_runs(vehicle, hover):
    return flights(vehicle, hover, "measured")


# ---------------------------------------------------------------------------------------------
# Metrics, and the comparison with a pinned table


def our_metrics(times, y, reference):
    """python-control's step_info with yfinal = r, 2 % band, 10–90 % rise (its levels are
    fractions of r: our runs start at y = 0, asserted, so they are ours). step_info's peak is
    max |y|; ours is the sample furthest in the step's direction: the same when that sample has
    the step's sign, else ours is max(r·y)/r. step_info has no steady-state error: r − y_end."""
    assert y[0] == 0.0 and reference != 0.0
    info = control.step_info(y, times, yfinal=reference, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
    peak_index = int(np.argmax(np.abs(y)))
    if np.sign(y[peak_index]) == np.sign(reference):
        assert info["Peak"] == abs(y[peak_index]) and info["PeakTime"] == times[peak_index]
        peak, peak_time = y[peak_index], info["PeakTime"]
    else:
        i = int(np.argmax(np.sign(reference) * y))
        peak, peak_time = y[i], times[i]
    settling = None if math.isnan(info["SettlingTime"]) else info["SettlingTime"]
    return {
        "rise": info["RiseTime"],
        "overshoot": info["Overshoot"],
        "peak": peak,
        "peak_time": peak_time,
        "settling": settling,
        "ss_error": reference - y[-1],
    }


# (decimals printed, tolerance on our unrounded value beyond half a unit)
COLUMNS = {
    "rise": (2, TIME_TOL),
    "overshoot": (1, 100 * STATE_TOL / 2.0),   # % of the 2 m step
    "peak": (3, STATE_TOL),
    "peak_time": (2, TIME_TOL),
    "settling": (2, TIME_TOL),
    "ss_error": (4, STATE_TOL),
}


def compare_with_table(problem, runs, table):
    """Every pinned row against our runs; returns the largest |ours − pinned| per column and the
    rows that the rounding of ours would not print the same way (for the failure message)."""
    expected_rows = {
        (label, model, ch)
        for (label, model), run in runs.items()
        for ch in ("x", "y") if run["spec"].get(ch, 0.0) != 0.0
    }
    assert set(table["metrics"]) == expected_rows
    # The altitude table lists the runs from hover and dropped, not the running start's.
    assert set(table["altitude"]) == {key for key in runs if not key[0].endswith("(running)")}
    for (label, model, ch), pinned in table["metrics"].items():
        run = runs[(label, model)]
        y = run["states"][{"x": 0, "y": 1}[ch]]
        ours = our_metrics(run["times"], y, run["spec"][ch])
        for column, (decimals, tol) in COLUMNS.items():
            if pinned[column] is None or ours[column] is None:
                assert pinned[column] is ours[column] is None, (label, model, ch, column, ours[column], pinned[column])
                continue
            assert printed_close(ours[column], pinned[column], decimals, tol), (
                f"{label} ({model}) {ch} {column}: ours {ours[column]!r}, pinned {pinned[column]}")
    for (label, model), (lo, hi, end) in table["altitude"].items():
        z = runs[(label, model)]["states"][2]
        for name, ours, pinned in (("lowest", z.min(), lo), ("highest", z.max(), hi), ("end", z[-1], end)):
            assert printed_close(ours, pinned, 4), f"{label} ({model}) {name} z: ours {ours!r}, pinned {pinned}"
    stopped = {key for key, run in runs.items() if run["stop"] is not None}
    assert stopped == set(table["stops"]), (sorted(stopped), sorted(table["stops"]))
    for key, (t, channel, val, lo, hi) in table["stops"].items():
        ours_t, ours_channel, ours_value = runs[key]["stop"]
        assert abs(ours_t - t) <= 0.005 + TIME_TOL and ours_channel == channel, (key, ours_t, ours_channel)
        assert printed_close(ours_value, val, 6), f"{key}: {channel} = {ours_value!r} at the stop, pinned {val}"
        assert printed_close(-TILT_BOUND, lo, 6) and printed_close(TILT_BOUND, hi, 6)


def test_pinned_tables_are_for_the_data_files():
    for kind, name in FILES.items():
        problem = exercise_data(name + ".toml")
        header = "\n".join(pinned_table(name)["header"])
        for table, label in (("position", "x, y PIDs"), ("attitude", "roll, pitch, yaw PIDs"), ("altitude", "altitude PID")):
            p = problem[table]
            line = next(ln for ln in header.splitlines() if ln.startswith(label))
            assert f"K_p = {p['kp']:.3f}, K_i = {p['ki']:.3f}, K_d = {p['kd']:.3f}" in line, (kind, line)
        assert f"controller every {problem['loop']['control_period']:.3f} s" in header
        assert f"{problem['loop']['horizon']:.1f} s per run" in header
        assert f"first {problem['dropped']['free_fall']:.2f} s" in header


# ---------------------------------------------------------------------------------------------
# 1. Derivative on the error


def test_error_derivative_runs_match_pinned(error_runs):
    problem, runs = error_runs
    table = pinned_table(FILES["error"])
    assert len(runs) == len(problem["step"]) * (len(STARTS) + 1) * len(MODELS)
    compare_with_table(problem, runs, table)
    # The start rule: with the PIDs running before the step, x has no overshoot and rises and
    # settles later than with PIDs new at the step (measured: 12.02 s and 22.13 s against 10.09 s
    # and 16.91 s; overshoot 0 against 1.1 %).
    for (label, model), run in runs.items():
        if not label.endswith("(running)"):
            continue
        new = table["metrics"][(label.replace("(running)", "(hover)"), model, "x" if run["spec"].get("x") else "y")]
        ours = table["metrics"][(label, model, "x" if run["spec"].get("x") else "y")]
        assert ours["overshoot"] == 0.0 < new["overshoot"]
        assert ours["rise"] > new["rise"] + 1.0 and ours["settling"] > new["settling"] + 3.0, (label, model)
    # Every run completes and settles; the tilt stays small (measured: 1.0°), so the tilt clamp
    # never acts.
    for key, run in runs.items():
        assert run["stop"] is None, key
        assert run["min_tilt_cosine"] > math.cos(math.radians(5)), key


# ---------------------------------------------------------------------------------------------
# 2. Derivative on the measured rate: unstable


def test_measured_rate_runs_match_pinned_and_the_oscillation_grows(measured_runs):
    problem, runs = measured_runs
    table = pinned_table(FILES["measured"])
    compare_with_table(problem, runs, table)
    stopped = [key for key, run in runs.items() if run["stop"] is not None]
    # Most runs leave 60° of tilt before the horizon (10 of 12 here).
    assert 2 * len(stopped) > len(runs), stopped
    for key, run in runs.items():
        # make_controller leaves out the tilt clamp: it never acts on a state the controller saw.
        assert run["min_tilt_cosine"] > MIN_TILT_COSINE, key
        t = run["times"]
        for ch in ("x", "y"):
            r = run["spec"].get(ch, 0.0)
            if r == 0.0:
                continue
            e = r - run["states"][{"x": 0, "y": 1}[ch]]
            assert our_metrics(t, r - e, r)["settling"] is None, (key, ch)   # never settles
            # The error's envelope over 5–15 s, 15–25 s, 25–35 s grows by more than 1.5 each
            # time (measured 2.2–2.9; the continuous pair's e^(10 Re λ) is 2.64).
            windows = [np.max(np.abs(e[(t >= a) & (t < a + 10)])) for a in (5.0, 15.0, 25.0)]
            assert windows[1] > 1.5 * windows[0] and windows[2] > 1.5 * windows[1], (key, ch, windows)


# ---------------------------------------------------------------------------------------------
# 3. Continuous time (hover-linear plant, both loops)


def axis_roots(problem, vehicle, derivative_of):
    """The cascade's eigenvalues by hand: per horizontal axis s (s + D/m) den + N (K_d,x s +
    K_p,x) with den = s³ + K_d s² + K_p s + K_i and N as in the module docstring (position K_i = 0
    here: its integral feeds nothing back and is left out); yaw den (ψ* = 0: ė = −ψ̇ either way);
    altitude s³ + (K_d,z + D_z/m) s² + K_p,z s + K_i,z."""
    att, alt, pos = problem["attitude"], problem["altitude"], problem["position"]
    assert pos["ki"] == 0.0
    den = np.array([1.0, att["kd"], att["kp"], att["ki"]])
    num = np.array([att["kd"], att["kp"], att["ki"]]) if derivative_of == "error" else np.array([att["kp"], att["ki"]])
    roots = []
    for axis in (0, 1):
        drag = vehicle["linear_drag"][axis] / vehicle["mass"]
        poly = np.polyadd(np.polymul([1.0, drag, 0.0], den), np.polymul(num, [pos["kd"], pos["kp"]]))
        roots.extend(np.roots(poly))
    roots.extend(np.roots(den))
    roots.extend(np.roots([1.0, alt["kd"] + vehicle["linear_drag"][2] / vehicle["mass"], alt["kp"], alt["ki"]]))
    return np.array(roots)


def outer_loop_margin(problem, vehicle, derivative_of):
    """(phase margin [°], crossover [rad/s]) of one horizontal axis' outer loop L(s) (x axis;
    y is the same with the signs of φ* = −a_y/g and ÿ = −g φ cancelling)."""
    att, pos = problem["attitude"], problem["position"]
    s = control.tf("s")
    den = s ** 3 + att["kd"] * s ** 2 + att["kp"] * s + att["ki"]
    num = att["kd"] * s ** 2 + att["kp"] * s + att["ki"] if derivative_of == "error" else att["kp"] * s + att["ki"]
    loop = num / den * (pos["kd"] * s + pos["kp"]) / (s * (s + vehicle["linear_drag"][0] / vehicle["mass"]))
    _, pm, _, crossover = control.margin(loop)
    return pm, crossover


def continuous_error_derivative(v, hover, gains):
    """(A_cl, B_cl) at hover of the cascade on the linear plant with the attitude derivative on
    the error as the exact derivative: rate = −ė, ė = ∂e/∂s · ṡ."""
    w0, a, b = hover
    s, r, g = ca.SX.sym("s", 18), ca.SX.sym("r", 6), ca.SX.sym("gains", 18)
    e = errors(v)(s[:12], s[12:], r, g)
    de = ca.jacobian(e[:3], s)
    at_hover = (np.zeros(18), np.zeros(6), gains)
    # The rows of ṡ the attitude errors depend on (p, ṗ, Θ, ∫e_x,y) do not depend on Ω: ė is a
    # function of the state alone (no algebraic loop).
    assert np.max(np.abs(np.array(ca.Function("de", [s, r, g], [de])(*at_hover))[:, :12] @ b)) == 0.0
    e_dot = de @ ca.vertcat(ca.DM(a) @ s[:12], e)
    speeds = attitude_altitude(v)(s[:12], s[12:], e, g, -e_dot)
    f = ca.vertcat(ca.DM(a) @ s[:12] + ca.DM(b) @ (speeds - w0), e)
    jac = ca.Function("J", [s, r, g], [ca.jacobian(f, s), ca.jacobian(f, r)])
    a_cl, b_cl = jac(*at_hover)
    return np.array(a_cl), np.array(b_cl)


# Tolerances, measured when set:
ROOTS_TOL = 1e-9            # CasADi's eigenvalues against the polynomials' roots
# The sampled loops' log(λ)/h against the continuous eigenvalues: the hold (h/2 of delay) and,
# on the error, the backward difference (another h/2) shift them by ~|λ| ω h: measured 1.0e-2
# 1/s on the error (the 1.4 rad/s pair), 4.9e-3 on the measured rate (its real −1.19); the
# unstable pair moves by 1.3e-3 (0.0971 ± 0.9785j continuous, 0.0981 ± 0.9793j sampled).
SAMPLED_POLES_TOL = {"error": 0.015, "measured": 0.0075}
UNSTABLE_PAIR_TOL = 0.002
# The continuous LTI step of x (error derivative) against our re-flight on the linear model
# from hover: 2.7e-3 m over 40 s (the hold and backward difference, and the √ allocation and
# 1/cos tilt term the LTI loop linearizes); rise equal, settling 16.93 vs 16.91 s.
LTI_STEP_TOL = 5e-3         # m
LTI_SETTLING_TOL = 0.05     # s


def sampled_poles(jd, drop, period):
    keep = [i for i in range(jd.shape[0]) if i not in drop]
    assert np.max(np.abs(jd[np.ix_(keep, list(drop))])) == 0.0
    return np.linalg.eigvals(jd[np.ix_(keep, keep)])


def test_continuous_cascade_on_the_measured_rate_is_unstable(vehicle, hover):
    problem = exercise_data(FILES["measured"] + ".toml")
    gains, period = file_gains(problem), problem["loop"]["control_period"]
    poles = np.linalg.eigvals(kept_block(hover_jacobian(vehicle, hover, "linear", True)(gains), POSITION_INTEGRALS))
    assert nearest_match(poles, axis_roots(problem, vehicle, "measurement")) < ROOTS_TOL
    worst = poles[np.argmax(poles.real)]
    assert worst.real > 0.05 and abs(worst.imag) > 0.5, worst       # 0.0971 ± 0.9785j
    pm, crossover = outer_loop_margin(problem, vehicle, "measurement")
    assert pm < -10.0 and 0.9 < crossover < 1.2, (pm, crossover)    # −17.5° at 1.05 rad/s
    # The sampled loop (ZOH) is unstable too, with the pair where the continuous one is.
    step = sampled_step(vehicle, hover, "linear", True, period)
    s, r, g = ca.SX.sym("s", 18), ca.SX.sym("r", 6), ca.SX.sym("g", 18)
    jd = np.array(ca.Function("Jd", [s, r, g], [ca.jacobian(step(s, r, g), s)])(np.zeros(18), np.zeros(6), gains))
    z = sampled_poles(jd, POSITION_INTEGRALS, period)
    assert np.abs(z).max() > 1.0
    mapped = np.log(z.astype(complex)) / period
    assert nearest_match(mapped, poles) < SAMPLED_POLES_TOL["measured"]
    leaving = mapped[np.argmax(mapped.real)]
    assert abs(leaving - (worst if worst.imag * leaving.imag > 0 else worst.conjugate())) < UNSTABLE_PAIR_TOL


def test_continuous_cascade_on_the_error_is_stable_and_close_to_the_sampled_one(vehicle, hover, error_runs):
    problem, runs = error_runs
    gains, period = file_gains(problem), problem["loop"]["control_period"]
    a_cl, b_cl = continuous_error_derivative(vehicle, hover, gains)
    poles = np.linalg.eigvals(kept_block(a_cl, POSITION_INTEGRALS))
    assert nearest_match(poles, axis_roots(problem, vehicle, "error")) < ROOTS_TOL
    assert poles.real.max() < -0.1, poles                             # slowest −0.115
    pm, crossover = outer_loop_margin(problem, vehicle, "error")
    assert pm > 20.0 and 1.2 < crossover < 1.5, (pm, crossover)     # +25.8° at 1.33 rad/s
    # The sampled loop with the backward difference: 16 eigenvalues near the continuous ones,
    # and 3 more (the previous errors) near 0: |λ| = 0.0063, log λ / h ≈ −506 1/s.
    step = sampled_loop(vehicle, hover, "linear", "error", period)
    s, r, g, f = ca.SX.sym("s", NS), ca.SX.sym("r", 6), ca.SX.sym("g", 18), ca.SX.sym("f", 2)
    jd = np.array(ca.Function("Jd", [s, r, g, f], [ca.jacobian(step(s, r, g, f), s)])(np.zeros(NS), np.zeros(6), gains, [1.0, 1.0]))
    z = sampled_poles(jd, POSITION_INTEGRALS, period)
    assert np.abs(z).max() < 1.0
    slow = z[np.abs(z) > 0.5]
    assert len(slow) == len(poles) and np.all(np.abs(z[np.abs(z) <= 0.5]) < 0.01)
    assert nearest_match(np.log(slow.astype(complex)) / period, poles) < SAMPLED_POLES_TOL["error"]
    # The continuous step response of x against our sampled re-flight (linear model, hover).
    label = next(name for name, run in runs.items() if name[1] == "linear" and name[0].endswith("(hover)")
                 and run["spec"].get("x", 0.0) != 0.0 and run["spec"].get("y", 0.0) == 0.0)
    run = runs[label]
    size = run["spec"]["x"]
    lti = control.ss(a_cl, b_cl[:, [0]], np.eye(18)[[0]], np.zeros((1, 1)))
    x_lti = control.forced_response(lti, T=run["times"], U=np.full((1, len(run["times"])), size)).outputs
    assert np.max(np.abs(x_lti - run["states"][0])) < LTI_STEP_TOL
    ours, continuous = our_metrics(run["times"], run["states"][0], size), our_metrics(run["times"], x_lti, size)
    assert abs(ours["rise"] - continuous["rise"]) <= TIME_TOL
    assert abs(ours["settling"] - continuous["settling"]) <= LTI_SETTLING_TOL


# ---------------------------------------------------------------------------------------------
# The controller written here against test_control's, where both apply


def test_errors_and_attitude_altitude_are_make_controller_on_the_measured_rate(vehicle):
    """With rate = the Euler-angle rates W⁻¹(Θ) ω the controller here is make_controller's
    (the position loop on): at random states within 40° of tilt, to rounding."""
    rng = np.random.default_rng(7)
    problem = exercise_data(FILES["measured"] + ".toml")
    reference = np.array([2.0, -1.0, 0.5, 0.0, 0.0, 0.3])
    ours_e, ours_inner, theirs = errors(vehicle), attitude_altitude(vehicle), make_controller(vehicle, True)
    x = ca.SX.sym("x", 12)
    phi, theta = x[6], x[7]
    w = ca.vertcat(ca.horzcat(1, 0, -ca.sin(theta)), ca.horzcat(0, ca.cos(phi), ca.cos(theta) * ca.sin(phi)),
                   ca.horzcat(0, -ca.sin(phi), ca.cos(theta) * ca.cos(phi)))
    euler_rates = ca.Function("rates", [x], [ca.solve(w, x[9:12])])
    for _ in range(20):
        state = rng.uniform(-1, 1, 12) * np.array([3, 3, 1, 1, 1, 1, 0.7, 0.7, 2, 1, 1, 1])
        integral = rng.uniform(-1, 1, 6)
        gains = file_gains(problem) * rng.uniform(0.5, 2.0, 18)
        e = ours_e(state, integral, reference, gains)
        speeds = ours_inner(state, integral, e, gains, euler_rates(state))
        their_speeds, their_e = theirs(state, integral, reference, gains)
        np.testing.assert_allclose(np.array(e), np.array(their_e), rtol=0, atol=1e-14)
        np.testing.assert_allclose(np.array(speeds), np.array(their_speeds), rtol=1e-12, atol=0)


# ---------------------------------------------------------------------------------------------
# 4. The inner loop on paper, both derivative variants (src/control/inner_loop.rs)


def pinned_inner_loops(name):
    """{variant: (flown, zeros, poles, bandwidth)} from the table under 'The attitude loop as the
    position loop sees it' (columns two or more spaces apart; a + bi written out)."""
    text = snapshot_text(f"{name}.snap")
    lines = text[text.index("\n---\n", 4) + len("\n---\n"):].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("The attitude loop as the position loop sees it"))

    def numbers(cell):
        out = []
        for item in cell.split(", "):
            m = re.fullmatch(rf"({NUMBER})(?: ([+-]) ({NUMBER})i)?", item)
            out.append(complex(float(m[1]), 0.0 if m[2] is None else float(m[3]) * (1 if m[2] == "+" else -1)))
        return out

    table = {}
    for line in lines[start + 3:]:
        if not line.strip():
            break
        variant, zeros, poles, bandwidth = re.split(r"\s{2,}", line.strip())
        key = "measurement" if variant.startswith("measured rate") else "error"
        table[key] = (variant.endswith("(flown)"), numbers(zeros), numbers(poles), float(bandwidth))
    return table


# Printed to 4 decimals: half a unit, plus python-control's bandwidth search (it brackets the
# crossing on a frequency grid and refines it with scipy's root finder: measured 1e-12 rad/s).
INNER_TOL = 0.5e-4 + 1e-9


def test_inner_loop_both_variants_by_python_control(vehicle):
    s = control.tf("s")
    half_power_db = 20 * math.log10(1 / math.sqrt(2))
    for name in FILES.values():
        problem = exercise_data(name + ".toml")
        att = problem["attitude"]
        den = s ** 3 + att["kd"] * s ** 2 + att["kp"] * s + att["ki"]
        numerators = {"measurement": att["kp"] * s + att["ki"], "error": att["kd"] * s ** 2 + att["kp"] * s + att["ki"]}
        pinned = pinned_inner_loops(name)
        assert set(pinned) == set(numerators)
        for variant, num in numerators.items():
            flown, zeros, poles, bandwidth = pinned[variant]
            assert flown == (att.get("derivative_of", "measurement") == variant), (name, variant)
            loop = num / den
            assert nearest_match(loop.poles(), poles) < INNER_TOL and len(poles) == 3, (name, variant, loop.poles())
            assert nearest_match(loop.zeros(), zeros) < INNER_TOL and len(zeros) == len(loop.zeros()), (name, variant)
            assert abs(control.bandwidth(loop, dbdrop=half_power_db) - bandwidth) < INNER_TOL, (name, variant)
    # The trade-off: the same poles, and on the error a wider bandwidth (1.94 against 1.17 rad/s).
    table = pinned_inner_loops(FILES["error"])
    assert table["error"][3] > 1.5 * table["measurement"][3]
