"""Control chapter cross-check (report §3.1–§3.3): the attitude + altitude controller, the
position loop and the Ziegler–Nichols searches, rebuilt with python-control and CasADi.

Taken from the Rust side: the exercise inputs (examples/data/vehicle.toml, attitude_step.toml,
ziegler_nichols.toml), the pinned answers (snapshots/attitude_step.json.snap,
ziegler_nichols.json.snap, and the text snapshot attitude_step.snap), and the sampled step
responses `cargo run --example attitude_step -- --responses FILE` writes (the run whose printout
is the pinned text). Everything compared against is rebuilt here:

- the plant: test_model.euler_model (Newton–Euler, Euler form, from vehicle.toml), its hover
  Jacobians A, B by CasADi, and test_sim.mixing (the plus layout's thrust/torque equations);
- the controller, written out from its formulas (src/control/*.rs documents them):
  a_i = K_p e_i + K_i ∫e_i − K_d (measured rate), e = r − y; the angles' measured rates are the
  Euler-angle rates W⁻¹(Θ) ω, altitude's is ż; T = m (g + a_z) / (cos φ cos θ); τ = diag(I) a;
  Ω² = M⁻¹ [T, τ] clamped at 0, Ω = √Ω²; the position loop a = PID(p* − p; ṗ) (horizontal
  accelerations), a_b = R_z(ψ)ᵀ a, θ* = a_b,x / g, φ* = −a_b,y / g. The Rust controller's tilt clamp
  (cos φ cos θ ≥ 0.1) is left out: no run here tilts past 21°.

1. python-control's step_info on our sampled responses, against our metrics.
2. The linear model's closed loop as an LTI state-space system in python-control (allocation and
   tilt compensation linearized at hover by hand), continuous and ZOH-discretized (c2d), against
   our linear-model responses; and the sampled loop with the full controller, exactly.
3. CasADi: the continuous closed loop's Jacobian at hover against our pinned poles; the
   Ziegler–Nichols results against where eigenvalues cross the imaginary axis (continuous) or the
   unit circle (ZOH-discretized), and the search's last decisions re-flown.
4. The attitude steps' slow tail: each loop cut out of CasADi's Jacobian, its slow pole, zero and
   step residue against the pinned ones, and the r − y they predict against the flown runs'.

Every tolerance is stated where it is used, with the difference measured when it was set.
"""

import json
import math
import subprocess

import casadi as ca
import control
import numpy as np
import pytest

from pinned import ROOT, exercise_data, snapshot_json, snapshot_text
from test_model import euler_model, hover_speed
from test_sim import mixing

# State of every closed loop here, as on the Rust side (src/control/poles.rs):
# [p (3), ṗ (3), Θ (3), ω (3), ∫e_φ, ∫e_θ, ∫e_ψ, ∫e_z, ∫e_x, ∫e_y].
STATES = 18
INTEGRALS = {"φ": 12, "θ": 13, "ψ": 14, "z": 15, "x": 16, "y": 17}
# A logged channel's state index, and its slot in the controller's reference
# (x*, y*, z*, φ*, θ*, ψ*).
CHANNEL_STATE = {"x": 0, "z": 2, "φ": 6, "θ": 7, "ψ": 8}
CHANNEL_REFERENCE = {"x": 0, "z": 2, "φ": 3, "θ": 4, "ψ": 5}
# Without the position loop x, y, ẋ, ẏ and their integrals feed nothing back (checked below).
HORIZONTAL = (0, 1, 3, 4, 16, 17)
LOOPS = ("roll", "pitch", "yaw", "altitude", "x", "y")


# ---------------------------------------------------------------------------------------------
# Inputs


@pytest.fixture(scope="module")
def vehicle():
    return exercise_data("vehicle.toml")


@pytest.fixture(scope="module")
def steps():
    return exercise_data("attitude_step.toml")


@pytest.fixture(scope="module")
def tuning():
    return exercise_data("ziegler_nichols.toml")


@pytest.fixture(scope="module")
def hover(vehicle):
    """Ω0 and the hover Jacobians A (12×12), B (12×4) of the Euler form, by CasADi."""
    x, u, rhs = euler_model(vehicle)
    w0 = hover_speed(vehicle)
    jac = ca.Function("J", [x, u], [ca.jacobian(rhs, x), ca.jacobian(rhs, u)])
    a, b = jac(np.zeros(12), np.full(4, w0))
    return w0, np.array(a), np.array(b)


def pid_triple(spec):
    return [spec["kp"], spec["ki"], spec["kd"]]


def gains_vector(attitude, altitude, horizontal=(0.0, 0.0, 0.0)):
    """The 18 gains (K_p, K_i, K_d of roll, pitch, yaw, altitude, x, y) the controller takes."""
    a = pid_triple(attitude)
    return np.array(a + a + a + pid_triple(altitude) + list(horizontal) * 2, dtype=float)


def with_p_only(gains, loop, kp):
    """`gains` with the loop under test P only (K_i = K_d = 0), as Ziegler–Nichols starts."""
    g = np.array(gains, dtype=float)
    loops = ("x", "y") if loop == "x" else (loop,)
    for name in loops:
        i = 3 * LOOPS.index(name)
        g[i:i + 3] = (kp, 0.0, 0.0)
    return g


# ---------------------------------------------------------------------------------------------
# The controller and the closed loops, in CasADi


def make_controller(v, position_loop):
    """Ω(x, ∫e, r, gains) and e(x, r): the §3.1 controller, with the §3.3 position loop around it
    when `position_loop` (then r's φ*, θ* are ignored: the outer PIDs set them)."""
    p, integral = ca.SX.sym("x", 12), ca.SX.sym("integral", 6)
    ref, g = ca.SX.sym("r", 6), ca.SX.sym("gains", 18)

    def pid(loop, error, rate):
        i = LOOPS.index(loop)
        return g[3 * i] * error + g[3 * i + 1] * integral[i] - g[3 * i + 2] * rate

    phi, theta, psi = p[6], p[7], p[8]
    if position_loop:
        ex, ey = ref[0] - p[0], ref[1] - p[1]
        ux, uy = pid("x", ex, p[3]), pid("y", ey, p[4])
        c, s = ca.cos(psi), ca.sin(psi)
        theta_ref, phi_ref = (c * ux + s * uy) / v["gravity"], -(-s * ux + c * uy) / v["gravity"]
    else:
        ex = ey = ca.SX(0)
        phi_ref, theta_ref = ref[3], ref[4]
    w = ca.vertcat(
        ca.horzcat(1, 0, -ca.sin(theta)),
        ca.horzcat(0, ca.cos(phi), ca.cos(theta) * ca.sin(phi)),
        ca.horzcat(0, -ca.sin(phi), ca.cos(theta) * ca.cos(phi)),
    )
    euler_rates = ca.solve(w, p[9:12])
    e = [phi_ref - phi, theta_ref - theta, ref[5] - psi, ref[2] - p[2], ex, ey]
    accel = [pid(LOOPS[i], e[i], euler_rates[i]) for i in range(3)]
    a_z = pid("altitude", e[3], p[5])
    thrust = v["mass"] * (v["gravity"] + a_z) / (ca.cos(phi) * ca.cos(theta))
    torque = [v["inertia"][i] * accel[i] for i in range(3)]
    # Ω² = M⁻¹ [T, τ] as a product with the inverse, as the formula (and our side) has it: the
    # roll and pitch torques are differences of Ω² ≈ 123 rad²/s² of about 1e-5, so rounding
    # here shows in the runs (a solve instead moves φ by 8e-10 rad over 30 s).
    squares = ca.DM(np.linalg.inv(mixing(v))) @ ca.vertcat(thrust, *torque)
    speeds = ca.sqrt(ca.fmax(squares, 0))
    return ca.Function("controller", [p, integral, ref, g], [speeds, ca.vertcat(*e)])


def continuous_loop(v, hover, model, position_loop):
    """ṡ = f(s, r, gains) of the closed loop in continuous time: plant + the PIDs' integrals."""
    w0, a, b = hover
    ctrl = make_controller(v, position_loop)
    s, r, g = ca.SX.sym("s", STATES), ca.SX.sym("r", 6), ca.SX.sym("gains", 18)
    speeds, e = ctrl(s[:12], s[12:], r, g)
    if model == "linear":
        plant = ca.DM(a) @ s[:12] + ca.DM(b) @ (speeds - w0)
    else:
        x, u, rhs = euler_model(v)
        plant = ca.Function("euler", [x, u], [rhs])(s[:12], speeds)
    return s, r, g, ca.vertcat(plant, e)


def hover_jacobian(v, hover, model, position_loop):
    """gains → ∂f/∂s at hover (s = 0, r = 0), from CasADi's symbolic Jacobian."""
    s, r, g, f = continuous_loop(v, hover, model, position_loop)
    jac = ca.Function("Jf", [s, r, g], [ca.jacobian(f, s)])
    return lambda gains: np.array(jac(np.zeros(STATES), np.zeros(6), gains))


RK4_SUBSTEPS = 10   # the nonlinear plant over one control period: RK4 at period / 10


def zoh_plant(hover, period):
    """A_d, B_d of the hover linearization under a zero-order hold: python-control's c2d."""
    _, a, b = hover
    plant = control.c2d(control.ss(a, b, np.eye(12), np.zeros((12, 4))), period, method="zoh")
    return np.array(plant.A), np.array(plant.B)


def sampled_step(v, hover, model, position_loop, period):
    """s_{k+1} = F(s_k, r, gains): the controller reads s_k, its output is held for one period
    (zero-order hold), and each integral then advances by e_k · period (as src/control/pid.rs)."""
    w0, _, _ = hover
    ctrl = make_controller(v, position_loop)
    s, r, g = ca.SX.sym("s", STATES), ca.SX.sym("r", 6), ca.SX.sym("gains", 18)
    speeds, e = ctrl(s[:12], s[12:], r, g)
    if model == "linear":
        ad, bd = zoh_plant(hover, period)
        plant = ca.DM(ad) @ s[:12] + ca.DM(bd) @ (speeds - w0)
    else:
        x, u, rhs = euler_model(v)
        f = ca.Function("euler", [x, u], [rhs])
        h = period / RK4_SUBSTEPS
        plant = s[:12]
        for _ in range(RK4_SUBSTEPS):
            k1 = f(plant, speeds)
            k2 = f(plant + h / 2 * k1, speeds)
            k3 = f(plant + h / 2 * k2, speeds)
            k4 = f(plant + h * k3, speeds)
            plant = plant + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return ca.Function("F", [s, r, g], [ca.vertcat(plant, s[12:] + period * e)])


def fly(step, steps_count, reference, gains):
    """The states at every control period from hover, s_0 … s_n (columns). Two nested
    mapaccums (building one of 20 000 calls takes seconds)."""
    chunk = math.gcd(steps_count, 100)
    s, r, g = ca.MX.sym("s", STATES), ca.MX.sym("r", 6), ca.MX.sym("g", 18)
    inner = step.mapaccum(chunk)(s, r, g)
    outer = ca.Function("chunk", [s, r, g], [inner[:, -1], inner]).mapaccum("run", steps_count // chunk, 1)
    _, states = outer(np.zeros(STATES), reference, gains)
    return np.hstack([np.zeros((STATES, 1)), np.array(states)])


def reference_vector(channel, size):
    r = np.zeros(6)
    r[CHANNEL_REFERENCE[channel]] = size
    return r


def kept_block(jacobian, drop):
    """The block of the states that are not in `drop`, after checking the dropped ones feed
    nothing back into it (the matrix is block triangular: the spectrum splits)."""
    keep = [i for i in range(STATES) if i not in drop]
    assert np.max(np.abs(jacobian[np.ix_(keep, list(drop))])) == 0.0
    return jacobian[np.ix_(keep, keep)]


def nearest_match(ours, pinned):
    """The largest distance from a pinned eigenvalue to its own one of ours (greedy, each of
    ours used once)."""
    left = list(ours)
    worst = 0.0
    for p in pinned:
        j = int(np.argmin([abs(z - p) for z in left]))
        worst = max(worst, abs(left.pop(j) - p))
    return worst


# ---------------------------------------------------------------------------------------------
# Our sampled responses


@pytest.fixture(scope="module")
def responses(tmp_path_factory):
    """`cargo run --example attitude_step -- --responses …` on the bundled data: every run's
    stepped channel, sampled, with our metrics. Its printout must be the pinned text, so these
    are the pinned runs."""
    text = snapshot_text("attitude_step.snap")  # (first: in a class edition it may be graded)
    out = tmp_path_factory.mktemp("attitude_step")
    path = out / "responses.json"
    run = subprocess.run(
        ["nice", "-n", "10", "cargo", "run", "--quiet", "--example", "attitude_step", "--",
         "--responses", str(path), "--figures", str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    assert run.returncode == 0, run.stderr
    pinned_text = text[text.index("\n---\n", 4) + len("\n---\n"):]
    assert run.stdout == pinned_text, "the example's printout is not the pinned text snapshot"
    return json.loads(path.read_text(encoding="utf-8"))


# ---------------------------------------------------------------------------------------------
# 1. python-control's step_info on our sampled responses

# python-control 0.10.2, control/timeresp.py, step_info on time-series data with yfinal = r:
# - rise time: T[first sample with y ≥ 0.9 r] − T[first with y ≥ 0.1 r], no interpolation;
# - settling time: T[one after the last sample with |y/r − 1| ≥ 0.02]; NaN if that is past the
#   last sample; overshoot 100 (max y − r)/r (0 if below); peak max |y| and its first time;
# - it measures from y = 0: the levels are fractions of yfinal, not of r − y(0).
# Ours (src/control/metrics.rs) takes the levels as fractions of Δ = r − y(0), counts a sample
# outside the band when |y − r| > 2 % |Δ| (strictly), and takes the peak furthest in the step's
# direction. On these runs the definitions coincide sample for sample: every run starts at
# hover (y(0) = 0, asserted), every step is positive (so max |y| is the peak in the step's
# direction), and the ≥ / > at the band edge differs only for a sample exactly on it. So the
# times must agree to the sample, tighter than the one sample interval a differently
# interpolating tool would need; overshoot and peak are the same arithmetic in another order.
STEP_INFO_TIME_TOL = 1e-9      # s: the same sample (measured: 0 on all 8 runs; a sample is 0.01 s)
STEP_INFO_OVERSHOOT_TOL = 1e-9  # %: measured 7e-15
STEP_INFO_PEAK_TOL = 1e-12      # rad or m: measured 0


def test_step_info_agrees_with_our_metrics(responses, steps):
    assert len(responses) == 2 * len(steps["step"])
    for run in responses:
        label = f"{run['step']} ({run['model']})"
        t, y, r = np.array(run["times"]), np.array(run["values"]), run["reference"]
        assert y[0] == 0.0 and r > 0.0, label
        assert np.allclose(np.diff(t), steps["loop"]["log_step"], rtol=0, atol=1e-12), label
        ours = run["metrics"]
        info = control.step_info(y, t, yfinal=r, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9))
        for key, mine in (("RiseTime", "rise_time"), ("SettlingTime", "settling_time"), ("PeakTime", "peak_time")):
            assert ours[mine] is not None, f"{label}: {mine}"
            assert abs(info[key] - ours[mine]) <= STEP_INFO_TIME_TOL, f"{label}: {key} {info[key]} vs {ours[mine]}"
        assert abs(info["Overshoot"] - ours["overshoot"]) <= STEP_INFO_OVERSHOOT_TOL, label
        assert abs(info["Peak"] - ours["peak"]) <= STEP_INFO_PEAK_TOL, label
        assert info["SteadyStateValue"] == r
        # step_info has no steady-state error: ours is r − y at the last sample.
        assert ours["steady_state_error"] == r - y[-1], label


# ---------------------------------------------------------------------------------------------
# 2. The linear model's closed loop as an LTI system in python-control


def lti_closed_loop(v, hover, gains_spec):
    """The §3.1 loop on the hover linearization, linearized by hand: at hover W⁻¹(Θ)ω = ω,
    T = m (g + a_z) / (cos φ cos θ) → δT = m a_z (the tilt term is second order),
    Ω = √(Ω²) → δΩ = δ(Ω²) / 2Ω0, and δ(Ω²) = M⁻¹ [m a_z, I_x a_φ, I_y a_θ, I_z a_ψ].
    States [δx (12), ∫e_φ, ∫e_θ, ∫e_ψ, ∫e_z], inputs and outputs (φ, θ, ψ, z)."""
    w0, a, b = hover
    m, inertia = v["mass"], v["inertia"]
    # a = (a_φ, a_θ, a_ψ, a_z) → δΩ
    to_squares = np.array([[0, 0, 0, m], [inertia[0], 0, 0, 0], [0, inertia[1], 0, 0], [0, 0, inertia[2], 0]])
    g = np.linalg.solve(mixing(v), to_squares) / (2 * w0)
    c, c_rate = np.zeros((4, 12)), np.zeros((4, 12))
    for i, (y, rate) in enumerate([(6, 9), (7, 10), (8, 11), (2, 5)]):
        c[i, y], c_rate[i, rate] = 1.0, 1.0
    att, alt = gains_spec["attitude"], gains_spec["altitude"]
    kp, ki, kd = (np.diag([att[k]] * 3 + [alt[k]]) for k in ("kp", "ki", "kd"))
    # u = K_p (r − C x) + K_i ∫e − K_d C_rate x,   ∫e' = r − C x
    feedback = np.hstack([-kp @ c - kd @ c_rate, ki])
    return g, c, feedback, kp


def lti_systems(v, hover, gains_spec, period):
    """(continuous, ZOH-discretized) closed loops as python-control StateSpace systems."""
    _, a, b = hover
    g, c, feedback, kp = lti_closed_loop(v, hover, gains_spec)
    out = np.hstack([c, np.zeros((4, 4))])
    a_cl = np.vstack([np.hstack([a, np.zeros((12, 4))]) + b @ g @ feedback, np.hstack([-c, np.zeros((4, 4))])])
    b_cl = np.vstack([b @ g @ kp, np.eye(4)])
    continuous = control.ss(a_cl, b_cl, out, np.zeros((4, 4)))
    # Sampled: the controller reads x_k and ∫e_k, its output is held; ∫e_{k+1} = ∫e_k + h e_k.
    ad, bd = zoh_plant(hover, period)
    a_d = np.vstack([np.hstack([ad, np.zeros((12, 4))]) + bd @ g @ feedback,
                     np.hstack([-period * c, np.eye(4)])])
    b_d = np.vstack([bd @ g @ kp, period * np.eye(4)])
    discrete = control.ss(a_d, b_d, out, np.zeros((4, 4)), period)
    return continuous, discrete


# Our runs sample the controller at 100 Hz with a zero-order hold, and even on the linear model
# the controller is the full one (√ allocation, 1/(cos φ cos θ)). Differences relative to the
# step size, max over the 30 s run (measured when set):
# - continuous LTI: the hold's half-period delay, about ω h/2 ≈ 1.1 · 0.005 of phase, for every
#   channel (ψ 4.8e-3, which has no allocation effect), plus the allocation effect below
#   (φ, θ 5.3e-3, z 7.5e-3: for z the two partly cancel);
# - ZOH-discretized LTI (c2d): the allocation alone. ψ: none to first order (yaw's torque is
#   odd in the rotor speeds), 3.1e-12. φ, θ: at tilt φ the thrust 1/cos φ raises the rotors'
#   common speed, so the linear plant's torque 2LkΩ0 δΩ is τ√cos φ: 1.5e-3. z: a_z starts at
#   K_p · 1 m = 0.15 g, δΩ = Ω0 (√(1 + a_z/g) − 1) is 3.5 % below Ω0 a_z/2g there: 1.08e-2.
LTI_CONTINUOUS_TOL = {"φ": 6e-3, "θ": 6e-3, "ψ": 5.5e-3, "z": 8.5e-3}
LTI_DISCRETE_TOL = {"φ": 2e-3, "θ": 2e-3, "ψ": 1e-10, "z": 1.2e-2}
CHANNEL_OUTPUT = {"φ": 0, "θ": 1, "ψ": 2, "z": 3}


def test_lti_closed_loop_matches_our_linear_responses(vehicle, hover, steps, responses):
    period = steps["loop"]["control_period"]
    continuous, discrete = lti_systems(vehicle, hover, steps, period)
    linear = [r for r in responses if r["model"] == "Linear"]
    assert len(linear) == len(steps["step"])
    for run in linear:
        t, y, size = np.array(run["times"]), np.array(run["values"]), run["reference"]
        i = CHANNEL_OUTPUT[run["channel"]]
        u = np.zeros((4, len(t)))
        u[i, :] = size
        for name, system, tol in (("continuous", continuous, LTI_CONTINUOUS_TOL), ("ZOH", discrete, LTI_DISCRETE_TOL)):
            lti = control.forced_response(system, T=t, U=u).outputs[i]
            diff = np.max(np.abs(lti - y)) / abs(size)
            assert diff < tol[run["channel"]], f"{run['step']}: {name} LTI differs by {diff:.3e} of the step"


def test_lti_poles_are_the_pinned_linear_poles(vehicle, hover, steps):
    """python-control's poles of the hand-built loop: the pinned 12, plus x, y (0) and ẋ, ẏ
    (−D/m), which feed nothing back."""
    continuous, _ = lti_systems(vehicle, hover, steps, steps["loop"]["control_period"])
    poles = list(continuous.poles())
    drag = vehicle["linear_drag"][0] / vehicle["mass"]
    for extra in (0.0, 0.0, -drag, -drag):
        j = int(np.argmin([abs(p - extra) for p in poles]))
        assert abs(poles.pop(j) - extra) < 1e-9
    pinned = next(p for p in snapshot_json("attitude_step")["poles"] if p["model"] == "Linear")["poles"]
    assert nearest_match(poles, [complex(q["re"], q["im"]) for q in pinned]) < POLE_TOL


# The sampled loop exactly as our runs fly it: the full controller above, held for one period.
# Linear model: the plant over a period is c2d's exp(A h) (our side: RK4 at h = 0.01). Nonlinear
# model: RK4 at h/10 here against our RK4 at h. Each step here moves one axis only, along which
# the held-input plant is linear (φ̇ = ω_x, ω̇ = τ/I at θ = 0; z̈ = kΣΩ²/m − g − (D/m)ż), so RK4
# is exact to ~(h λ)^5 and what is left is rounding, which the allocation amplifies (see
# make_controller). Measured: 2.5e-11 rad, 4e-15 m (both models); 8.4e-10 rad with a solve in
# the allocation. (CVODES at reltol 1e-10, restarted every period, is worse: 9e-8 m.)
SAMPLED_TOL = 5e-9


def test_the_sampled_loop_reproduces_our_responses(vehicle, hover, steps, responses):
    period = steps["loop"]["control_period"]
    gains = gains_vector(steps["attitude"], steps["altitude"])
    n = int(round(steps["loop"]["horizon"] / period))
    for model in ("Linear", "Nonlinear"):
        step = sampled_step(vehicle, hover, model.lower(), False, period)
        for run in (r for r in responses if r["model"] == model):
            ch = run["channel"]
            states = fly(step, n, reference_vector(ch, run["reference"]), gains)
            assert len(run["times"]) == n + 1
            diff = np.max(np.abs(states[CHANNEL_STATE[ch]] - np.array(run["values"])))
            assert diff < SAMPLED_TOL, f"{run['step']} ({model}): {diff:.3e}"


def test_hand_linearization_is_the_casadi_jacobian(vehicle, hover, steps):
    """The LTI matrix built by hand above equals CasADi's Jacobian of the full controller on the
    linear plant (without the position loop's states)."""
    continuous, _ = lti_systems(vehicle, hover, steps, steps["loop"]["control_period"])
    jac = hover_jacobian(vehicle, hover, "linear", False)(gains_vector(steps["attitude"], steps["altitude"]))
    keep = list(range(16))
    np.testing.assert_allclose(np.array(continuous.A), jac[np.ix_(keep, keep)], rtol=1e-12, atol=1e-9)


# ---------------------------------------------------------------------------------------------
# 3. CasADi: the pinned poles and the Ziegler–Nichols results

# Our poles come from a central-difference Jacobian (h = 1e-6) of the closed loop, whose ω̇ rows
# are differences of per-rotor terms L k Ω²/I ≈ 9e4 rad/s²: rounding ε · 9e4 / 2h ≈ 1e-5 in
# those entries, and the eigenvalues (three identical angle loops: triple eigenvalues, not
# defective) move by as much. Measured against CasADi's exact Jacobian: 2.8e-6 (linear),
# 9.5e-6 (nonlinear).
POLE_TOL = 3e-5
CUBIC_TOL = 1e-9    # CasADi's eigenvalues against the roots of the characteristic cubics


def test_hover_poles_match_pinned(vehicle, hover, steps):
    gains = gains_vector(steps["attitude"], steps["altitude"])
    att, alt = steps["attitude"], steps["altitude"]
    drag_z = vehicle["linear_drag"][2] / vehicle["mass"]
    # Each angle loop: s³ + K_d s² + K_p s + K_i = 0 (a double integrator under a PID on the
    # angle, derivative on the rate); altitude has the drag in it: s² + (D/m) s.
    cubics = [np.roots([1, att["kd"], att["kp"], att["ki"]])] * 3 + [np.roots([1, alt["kd"] + drag_z, alt["kp"], alt["ki"]])]
    expected = np.concatenate(cubics)
    for entry in snapshot_json("attitude_step")["poles"]:
        model = entry["model"]
        assert not entry["with_position_loop"]
        pinned = [complex(q["re"], q["im"]) for q in entry["poles"]]
        assert [p.real for p in pinned] == sorted((p.real for p in pinned), reverse=True)
        jac = hover_jacobian(vehicle, hover, model.lower(), False)(gains)
        ours = np.linalg.eigvals(kept_block(jac, HORIZONTAL))
        assert len(ours) == len(pinned) == 12
        assert nearest_match(ours, expected) < CUBIC_TOL, model
        worst = nearest_match(ours, pinned)
        assert worst < POLE_TOL, f"{model}: pinned poles {worst:.3e} from CasADi's"


def ziegler_nichols_loop(v, hover, tuning, loop):
    """K ↦ (continuous Jacobian, ZOH-discretized Jacobian) at hover of the loop under test, P only,
    the others with the file's gains; restricted to the states that feed back. With K_i = 0 the
    tuned loop's own integral feeds nothing back (eigenvalue 0, or 1 sampled): left out too."""
    base = gains_vector(tuning["attitude"], tuning["altitude"])
    period = tuning["loop"]["control_period"]
    position_loop = loop == "x"
    drop = (INTEGRALS["x"], INTEGRALS["y"]) if position_loop else HORIZONTAL + (INTEGRALS[{"roll": "φ", "altitude": "z"}[loop]],)
    continuous = hover_jacobian(v, hover, "linear", position_loop)
    step = sampled_step(v, hover, "linear", position_loop, period)
    s, r, g = ca.SX.sym("s", STATES), ca.SX.sym("r", 6), ca.SX.sym("g", 18)
    sampled = ca.Function("Jd", [s, r, g], [ca.jacobian(step(s, r, g), s)])

    def matrices(k):
        gains = with_p_only(base, loop, k)
        jd = np.array(sampled(np.zeros(STATES), np.zeros(6), gains))
        return kept_block(continuous(gains), drop), kept_block(jd, drop)
    return matrices


def bisect_log(h, lo, hi, steps=60):
    """The K in [lo, hi] where h changes sign from negative to positive (bisection on log K)."""
    assert h(lo) < 0.0 < h(hi), (h(lo), h(hi))
    for _ in range(steps):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if h(mid) < 0.0 else (lo, mid)
    return math.sqrt(lo * hi)


def oscillation(error, times):
    """As src/control/ziegler_nichols.rs reads a response: the error's interior maxima above 0,
    (last / first)^(1/cycles), and the mean time between them."""
    e = error
    peaks = [i for i in range(1, len(e) - 1) if e[i] > e[i - 1] and e[i] >= e[i + 1] and e[i] > 0.0]
    if len(peaks) < 3:
        return None
    cycles = len(peaks) - 1
    return len(peaks), (e[peaks[-1]] / e[peaks[0]]) ** (1.0 / cycles), (times[peaks[-1]] - times[peaks[0]]) / cycles


def search_flight(v, hover, tuning, name, kp, linear_allocation=False):
    """One run of the search `name` at K_p = kp, flown on the sampled loop here: (peaks, ratio,
    period) of the error, and whether the run left the chapter's bounds (|p| ≤ 1e6 m, |φ|, |θ| ≤
    60°), which our search counts as growing."""
    spec = next(s for s in tuning["search"] if s["name"] == name)
    loop = spec["loop"]
    period = tuning["loop"]["control_period"]
    channel = {"roll": "φ", "altitude": "z", "x": "x"}[loop]
    size = math.radians(spec["step"]) if loop == "roll" else spec["step"]
    n = int(round(spec["horizon"] / period))
    if linear_allocation:
        step = linearized_sampled_step(v, hover, loop == "x", period)
    else:
        step = sampled_step(v, hover, "linear", loop == "x", period)
    gains = with_p_only(gains_vector(tuning["attitude"], tuning["altitude"]), loop, kp)
    states = fly(step, n, reference_vector(channel, size), gains)
    left = not np.all(np.isfinite(states)) or np.max(np.abs(states[0:3])) > 1e6 or np.max(np.abs(states[6:8])) > math.pi / 3
    return oscillation(size - states[CHANNEL_STATE[channel]], np.arange(n + 1) * period), left


def linearized_sampled_step(v, hover, position_loop, period):
    """The sampled loop with the controller replaced by its linearization at hover (the LTI loop
    of c2d): what the search would find without the √ allocation and 1/(cos φ cos θ)."""
    step = sampled_step(v, hover, "linear", position_loop, period)
    s, r, g = ca.SX.sym("s", STATES), ca.SX.sym("r", 6), ca.SX.sym("g", 18)
    nxt = step(s, r, g)
    point, at_hover = ca.vertcat(s, r), ca.DM.zeros(STATES + 6)
    lin = ca.substitute(ca.jacobian(nxt, s), point, at_hover) @ s + ca.substitute(ca.jacobian(nxt, r), point, at_hover) @ r
    return ca.Function("F_lin", [s, r, g], [lin])


@pytest.fixture(scope="module")
def found():
    return {s["spec"]["name"]: s["found"] for s in snapshot_json("ziegler_nichols")["searches"]}


# Position x, P only. The continuous loop's pair crosses at K_c; the ZOH-discretized loop's at a
# K only 7e-6 (relative) above it: at ω ≈ 0.21 rad/s the hold's delay is negligible. Our K_u is
# 9.5e-5 below K_c (just outside its own final bracket): the search reads the growth from six
# peaks of a 200 s step, in which the loop's slower modes have not died out. Tolerances: K_u
# 2e-4 relative; T_u one control period (measured 5.7e-4 s; our T_u is read from sample times).
X_GAIN_RTOL = 2e-4
X_SAMPLING_RTOL = 2e-5


def test_position_x_ultimate_gain_is_where_the_pair_crosses(vehicle, hover, tuning, found):
    spec = next(s for s in tuning["search"] if s["loop"] == "x")
    pinned = found[spec["name"]]["Found"]
    matrices = ziegler_nichols_loop(vehicle, hover, tuning, "x")
    lo, hi = spec["lowest_gain"], spec["highest_gain"]
    k_c = bisect_log(lambda k: np.linalg.eigvals(matrices(k)[0]).real.max(), lo, hi)
    ev = np.linalg.eigvals(matrices(k_c)[0])
    crossing = ev[np.argmax(ev.real)]
    assert abs(crossing.imag) > 0.1, "a pair crosses, not a real eigenvalue"
    assert abs(pinned["gain"] / k_c - 1) < X_GAIN_RTOL, f"K_u {pinned['gain']} vs crossing at {k_c}"
    assert abs(pinned["period"] - 2 * math.pi / abs(crossing.imag)) < tuning["loop"]["control_period"]
    k_d = bisect_log(lambda k: np.abs(np.linalg.eigvals(matrices(k)[1])).max() - 1, lo, hi)
    assert abs(k_d / k_c - 1) < X_SAMPLING_RTOL, f"sampled loop crosses at {k_d}, continuous at {k_c}"


# Altitude, P only: z̈ = K (z* − z) − (D/m) ż, so in continuous time the pair has real part
# −D/2m at every K. Sampled with the hold, |λ| reaches 1 at K_d ≈ 2(D/m)/h. Our K_u is 1.0 %
# below K_d (3.9605 vs 4.0001): the √ allocation at a 1 m step (a_z = K · 1 m ≈ 0.4 g at first)
# makes the loop's effective gain amplitude-dependent; the same sampled loop with the allocation
# linearized still decays at our K_u and past it (asserted below). Tolerances: K_u 1.5 %; T_u one
# control period (measured 5.0e-3 s against 2π h / arg λ).
ALTITUDE_GAIN_RTOL = 0.015


def test_altitude_ultimate_gain_is_the_sample_and_hold(vehicle, hover, tuning, found):
    spec = next(s for s in tuning["search"] if s["loop"] == "altitude")
    pinned = found[spec["name"]]["Found"]
    period = tuning["loop"]["control_period"]
    matrices = ziegler_nichols_loop(vehicle, hover, tuning, "altitude")
    lo, hi = spec["lowest_gain"], spec["highest_gain"]
    half_drag = vehicle["linear_drag"][2] / vehicle["mass"] / 2
    for k in np.geomspace(lo, hi, 40):
        assert abs(np.linalg.eigvals(matrices(k)[0]).real.max() + half_drag) < 1e-9, k
    k_d = bisect_log(lambda k: np.abs(np.linalg.eigvals(matrices(k)[1])).max() - 1, lo, hi)
    ev = np.linalg.eigvals(matrices(k_d)[1])
    leaving = ev[np.argmax(np.abs(ev))]
    assert abs(pinned["gain"] / k_d - 1) < ALTITUDE_GAIN_RTOL, f"K_u {pinned['gain']} vs |λ| = 1 at {k_d}"
    assert abs(pinned["period"] - 2 * math.pi * period / abs(np.angle(leaving))) < period
    # The 1 % is the allocation's: linearized, the sampled loop still decays at our bracket's
    # top and 0.5 % below K_d, and grows 0.5 % above K_d.
    for k, grows in ((pinned["bracket"][1], False), (0.995 * k_d, False), (1.005 * k_d, True)):
        (_, ratio, _), left = search_flight(vehicle, hover, tuning, spec["name"], k, linear_allocation=True)
        assert not left and (ratio >= 1.0) == grows, (k, ratio)


# Roll, P only: φ̈ = K (φ* − φ), no drag on the rotation: the pair is ±j√K at every K.
# Sampled with the hold, |λ|² = 1 + K h²/2 > 1 at every K: no K_u.
def test_roll_is_marginal_continuous_and_unstable_sampled(vehicle, hover, tuning, found):
    spec = next(s for s in tuning["search"] if s["loop"] == "roll")
    assert "GrowsAtEveryGain" in found[spec["name"]]
    assert found[spec["name"]]["GrowsAtEveryGain"]["lowest"] == spec["lowest_gain"]
    period = tuning["loop"]["control_period"]
    matrices = ziegler_nichols_loop(vehicle, hover, tuning, "roll")
    for k in np.geomspace(spec["lowest_gain"], spec["highest_gain"], 40):
        jc, jd = matrices(k)
        ev = np.linalg.eigvals(jc)
        pair = ev[np.argsort(-ev.real)[:2]]
        assert np.max(np.abs(pair.real)) < 1e-9 and np.allclose(np.abs(pair.imag), math.sqrt(k), rtol=1e-9), k
        assert ev.real.max() < 1e-9
        modulus = np.abs(np.linalg.eigvals(jd)).max()
        assert modulus > 1.0 and abs(modulus ** 2 - (1 + k * period ** 2 / 2)) < 1e-12, k
    # At the lowest gain the eigenvalue grows the oscillation by |λ|^(2π / arg λ) per cycle
    # (1.0049796); the sampled loop with the allocation linearized, read as our search reads it,
    # grows by that (measured 1.0049794: the peaks are read on samples). Our pinned 1.0056908
    # (re-flown with the full controller below) is larger: 1/(cos φ cos θ) raises the rotors'
    # common speed with the tilt and so lowers the linear plant's torque per command, a gain that
    # varies at twice the oscillation's frequency.
    ev = np.linalg.eigvals(matrices(spec["lowest_gain"])[1])
    leaving = ev[np.argmax(np.abs(ev))]
    per_cycle = abs(leaving) ** (2 * math.pi / abs(np.angle(leaving)))
    (_, ratio, _), left = search_flight(vehicle, hover, tuning, spec["name"], spec["lowest_gain"], linear_allocation=True)
    assert not left and abs(ratio - per_cycle) < 1e-6, (ratio, per_cycle)


# The searches' last decisions, re-flown on the sampled loop here (linear model, full controller,
# hold): the trajectory agrees with ours to ~1e-10, far inside the margins (the ratios at the
# bracket ends are 1 ± 2e-6 for altitude, 1 − 8e-6 / 1 + 4e-5 for x).
RATIO_TOL = 1e-8


def test_the_searches_decisions_reproduce(vehicle, hover, tuning, found):
    for spec in tuning["search"]:
        result = found[spec["name"]]
        if "Found" in result:
            lo, hi = result["Found"]["bracket"]
            (_, below, _), left_lo = search_flight(vehicle, hover, tuning, spec["name"], lo)
            (_, above, t_u), left_hi = search_flight(vehicle, hover, tuning, spec["name"], hi)
            assert not left_lo and not left_hi
            assert below < 1.0 <= above, (spec["name"], below, above)
            assert abs(t_u - result["Found"]["period"]) < 1e-8, spec["name"]
        else:
            pinned = result["GrowsAtEveryGain"]
            o, left = search_flight(vehicle, hover, tuning, spec["name"], pinned["lowest"])
            assert o is not None and not left
            peaks, ratio, t_u = o
            expected = pinned["oscillation"]
            assert peaks == expected["peaks"] and abs(t_u - expected["period"]) < 1e-8
            assert abs(ratio - expected["ratio_per_cycle"]) < RATIO_TOL and ratio > 1.0


# ---------------------------------------------------------------------------------------------
# 4. The slow tail of the attitude steps: a pole next to a zero (src/control/slow_tail.rs)

# Each stepped loop cut out of CasADi's Jacobian of the whole closed loop at hover: roll (φ, ω_x,
# ∫e_φ) from φ*, altitude (z, ż, ∫e_z) from z*, after checking the rest feeds nothing into it.
# Its step response is y(t) = T(0) + Σ r_i e^(λ_i t) with r_i = (C v_i)(w_i B) / λ_i (v_i, w_i
# the right and left eigenvectors of its 3×3 matrix: three simple poles); its zero is
# python-control's. Against the pinned tails: the same loop, so to the JSON's 9 decimals (TAIL_TOL;
# measured 5e-10). The prediction against the flown runs' pinned r − y at 30 s: the runs are
# sampled with a hold (h/2 of delay) and, on the linear model, nonlinear in the allocation;
# measured 2.8e-7 of the step (nonlinear) to 1.9e-5 (roll, linear) and 2.6e-4 (altitude,
# linear): TAIL_FLOWN_TOL.
TAIL_LOOPS = {"roll, pitch, yaw": ((6, 9, 12), 3, "φ"), "altitude": ((2, 5, 15), 2, "z")}
TAIL_TOL = 1e-8
TAIL_FLOWN_TOL = 4e-4


def loop_on_paper(v, hover, model, gains, states, reference):
    """(A, B, C) of one loop cut out of the closed loop's Jacobian at hover."""
    s, r, g, f = continuous_loop(v, hover, model, False)
    jac = ca.Function("J", [s, r, g], [ca.jacobian(f, s), ca.jacobian(f, r)])
    a_full, b_full = (np.array(m) for m in jac(np.zeros(STATES), np.zeros(6), gains))
    keep, rest = list(states), [i for i in range(STATES) if i not in states]
    assert np.max(np.abs(a_full[np.ix_(keep, rest)])) < 1e-9 * np.max(np.abs(a_full[np.ix_(keep, keep)]))
    return a_full[np.ix_(keep, keep)], b_full[keep, reference][:, None], np.eye(3)[[0]]


def test_the_slow_tail_is_a_near_cancellation(vehicle, hover, steps):
    pinned = snapshot_json("attitude_step")
    gains = gains_vector(steps["attitude"], steps["altitude"])
    horizon = steps["loop"]["horizon"]
    for tail in pinned["tails"]:
        states, reference, _ = TAIL_LOOPS[tail["name"]]
        for model in ("linear", "nonlinear"):
            a, b, c = loop_on_paper(vehicle, hover, model, gains, states, reference)
            lam, right = np.linalg.eig(a)
            left = np.linalg.inv(right)
            residues = (c @ right).ravel() * (left @ b).ravel() / lam
            slow = int(np.argmin(np.abs(lam)))
            assert abs(lam[slow].imag) < 1e-12
            assert abs(lam[slow].real - tail["slow_pole"]) < TAIL_TOL, (tail["name"], model, lam)
            assert abs(residues[slow].real - tail["residue"]) < TAIL_TOL, (tail["name"], model, residues)
            (zero,) = control.ss(a, b, c, 0).zeros()
            assert abs(zero - tail["zero"]) < TAIL_TOL
            dc = (-c @ np.linalg.solve(a, b)).item()
            error = 1.0 - dc - np.sum(residues * np.exp(lam * horizon)).real
            assert abs(error - tail["error_at_horizon"]) < TAIL_TOL, (tail["name"], model, error)
            # A near cancellation: the slow pole is within 5 % of the zero, and its residue is a
            # few % of the step although it decays 5 times slower than the pair.
            assert abs(lam[slow].real / zero - 1) < 0.05 and 0.01 < abs(residues[slow]) < 0.05


def test_the_tail_predicts_the_flown_error_at_the_end(steps):
    pinned = snapshot_json("attitude_step")
    tails = {t["name"]: t for t in pinned["tails"]}
    for prediction in pinned["tail_predictions"]:
        loop = "altitude" if prediction["channel"] == "z" else "roll, pitch, yaw"
        run_step = next(s for s in steps["step"] if s["name"] == prediction["step"])
        size = run_step.get("z", 0.0) if loop == "altitude" else math.radians(
            run_step.get({"φ": "roll", "θ": "pitch", "ψ": "yaw"}[prediction["channel"]], 0.0))
        assert abs(prediction["error"] - size * tails[loop]["error_at_horizon"]) < 1e-9 * max(1.0, abs(size))
        for run in pinned["runs"]:
            if run["step"]["name"] != prediction["step"]:
                continue
            (flown,) = [m["metrics"]["steady_state_error"] for m in run["metrics"] if m["channel"] == prediction["channel"]]
            assert abs(flown - prediction["error"]) < TAIL_FLOWN_TOL * abs(size), (prediction, run["model"], flown)
