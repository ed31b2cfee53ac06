"""Report Part II cross-check: the quadrotor model rebuilt with CasADi.

From `examples/data/vehicle.toml` and `examples/data/open_loop.toml` alone, CasADi builds the
Newton–Euler model symbolically, written the way the report (with its errata fixed) states it:
thrust k·ΣΩ², torques τx = Lk(Ω1² − Ω3²), τy = Lk(Ω2² − Ω4²), τz = b(Ω1² − Ω2² + Ω3² − Ω4²),
R = Rz(ψ) Ry(θ) Rx(φ), ω = W(Θ) Θ̇ solved for Θ̇, and I ω̇ = τ − ω × Iω. It then
- takes the Jacobians at hover and compares them with the pinned A, B;
- integrates the open-loop runs with CVODES (Euler form, quaternion form without any norm
  correction, and its own linear model) and compares the states at the pinned sample times.
"""

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json

# Tolerances, each stated for what it compares.
JACOBIAN_TOL = 1e-8          # analytic A, B against CasADi's symbolic Jacobians; JSON keeps 9 decimals
HOVER_SPEED_TOL = 1e-9       # Ω0 = sqrt(mg/4k), rounded to 9 decimals in the JSON
STATE_RTOL = 1e-7            # relative to each state component's largest magnitude over the run:
                             # Dopri5 at rtol 1e-10 and CVODES at 1e-12 agree far better than this
STATE_ATOL = 2e-9            # the JSON rounds every number to 1e-9
CVODES_OPTS = {
    "reltol": 1e-12,
    "abstol": 1e-14,
    "max_num_steps": 2_000_000,
    # The quaternion turns up to 2e6 rad/s: a non-stiff method without Newton iterations.
    "linear_multistep_method": "adams",
    "nonlinear_solver_iteration": "functional",
}


@pytest.fixture(scope="module")
def vehicle():
    return exercise_data("vehicle.toml")


def rotor_terms(v, w):
    k, L, b = v["thrust_coefficient"], v["arm_length"], v["drag_torque_coefficient"]
    s = [w[i] ** 2 for i in range(4)]
    thrust = k * (s[0] + s[1] + s[2] + s[3])
    tau = ca.vertcat(L * k * (s[0] - s[2]), L * k * (s[1] - s[3]), b * (s[0] - s[1] + s[2] - s[3]))
    return thrust, tau


def rz(a):
    return ca.vertcat(ca.horzcat(ca.cos(a), -ca.sin(a), 0), ca.horzcat(ca.sin(a), ca.cos(a), 0), ca.horzcat(0, 0, 1))


def ry(a):
    return ca.vertcat(ca.horzcat(ca.cos(a), 0, ca.sin(a)), ca.horzcat(0, 1, 0), ca.horzcat(-ca.sin(a), 0, ca.cos(a)))


def rx(a):
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(a), -ca.sin(a)), ca.horzcat(0, ca.sin(a), ca.cos(a)))


def quat_matrix(q):
    w, x, y, z = q[0], q[1], q[2], q[3]
    return ca.vertcat(
        ca.horzcat(1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
        ca.horzcat(2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
        ca.horzcat(2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
    )


def translational(v, rot, vel, thrust):
    m, g = v["mass"], v["gravity"]
    drag = ca.diag(ca.DM(v["linear_drag"]))
    return ca.vertcat(0, 0, -g) + rot @ ca.vertcat(0, 0, thrust) / m - drag @ vel / m


def rotational(v, rate, tau):
    inertia = ca.diag(ca.DM(v["inertia"]))
    return ca.solve(inertia, tau - ca.cross(rate, inertia @ rate))


def euler_model(v):
    """x = [p, v, Θ, ω] (12), u = Ω (4): symbolic right-hand side."""
    x, u = ca.SX.sym("x", 12), ca.SX.sym("u", 4)
    vel, th, rate = x[3:6], x[6:9], x[9:12]
    phi, theta, psi = th[0], th[1], th[2]
    thrust, tau = rotor_terms(v, u)
    rot = rz(psi) @ ry(theta) @ rx(phi)
    w = ca.vertcat(
        ca.horzcat(1, 0, -ca.sin(theta)),
        ca.horzcat(0, ca.cos(phi), ca.cos(theta) * ca.sin(phi)),
        ca.horzcat(0, -ca.sin(phi), ca.cos(theta) * ca.cos(phi)),
    )
    rhs = ca.vertcat(vel, translational(v, rot, vel, thrust), ca.solve(w, rate), rotational(v, rate, tau))
    return x, u, rhs


def quaternion_model(v):
    """x = [p, v, q, ω] (13): q̇ = ½ q ⊗ (0, ω), no norm correction."""
    x, u = ca.SX.sym("x", 13), ca.SX.sym("u", 4)
    vel, q, rate = x[3:6], x[6:10], x[10:13]
    thrust, tau = rotor_terms(v, u)
    w, a, b, c = q[0], q[1], q[2], q[3]
    p, r, s = rate[0], rate[1], rate[2]
    q_dot = 0.5 * ca.vertcat(-a * p - b * r - c * s, w * p + b * s - c * r, w * r - a * s + c * p, w * s + a * r - b * p)
    rhs = ca.vertcat(vel, translational(v, quat_matrix(q), vel, thrust), q_dot, rotational(v, rate, tau))
    return x, u, rhs


def hover_speed(v):
    return np.sqrt(v["mass"] * v["gravity"] / (4 * v["thrust_coefficient"]))


@pytest.fixture(scope="module")
def jacobians(vehicle):
    x, u, rhs = euler_model(vehicle)
    f = ca.Function("J", [x, u], [ca.jacobian(rhs, x), ca.jacobian(rhs, u)])
    w0 = hover_speed(vehicle)
    a, b = f(np.zeros(12), np.full(4, w0))
    return w0, np.array(a), np.array(b)


def test_hover_speed(jacobians):
    pinned = snapshot_json("hover_linear")["linearization"]
    assert pinned["hover_speed"] == pytest.approx(jacobians[0], abs=HOVER_SPEED_TOL)


def test_hover_jacobians_match_pinned_a_b(jacobians):
    pinned = snapshot_json("hover_linear")["linearization"]
    _, a, b = jacobians
    np.testing.assert_allclose(np.array(pinned["a"]), a, rtol=1e-12, atol=JACOBIAN_TOL)
    np.testing.assert_allclose(np.array(pinned["b"]), b, rtol=1e-12, atol=JACOBIAN_TOL)
    # And the state is at equilibrium: the right-hand side vanishes at hover.
    x, u, rhs = euler_model(exercise_data("vehicle.toml"))
    f0 = ca.Function("f", [x, u], [rhs])(np.zeros(12), np.full(4, jacobians[0]))
    assert np.max(np.abs(np.array(f0))) < 1e-12


def cvodes(x, u, rhs, x0, w, times):
    """States at `times` (times[0] = 0) from CVODES, one column per time."""
    f = ca.integrator("F", "cvodes", {"x": x, "p": u, "ode": rhs}, 0.0, list(times[1:]), CVODES_OPTS)
    xf = np.array(f(x0=x0, p=w)["xf"])
    return np.hstack([np.reshape(x0, (-1, 1)), xf])


def compare(name, pinned_rows, ours):
    """pinned_rows: [t, state...] per sample; ours: states (columns) at those times."""
    pinned = np.array(pinned_rows)[:, 1:].T
    scale = np.max(np.abs(ours), axis=1, keepdims=True)
    err = np.abs(pinned - ours)
    limit = STATE_RTOL * scale + STATE_ATOL
    worst = np.unravel_index(np.argmax(err - limit), err.shape)
    assert np.all(err <= limit), f"{name}: state {worst[0]} at sample {worst[1]}: ours {ours[worst]}, pinned {pinned[worst]}"


@pytest.fixture(scope="module")
def open_loop():
    return snapshot_json("open_loop")


def run_names():
    return [r["name"] for r in exercise_data("open_loop.toml")["run"]]


@pytest.mark.parametrize("name", run_names())
def test_euler_form_matches_cvodes(vehicle, open_loop, name):
    run = next(r for r in open_loop["runs"] if r["name"] == name)
    data = next(r for r in exercise_data("open_loop.toml")["run"] if r["name"] == name)
    assert run["rotor_speeds"] == data["rotor_speeds"] and run["horizon"] == data["horizon"]
    times = [row[0] for row in run["euler"]]
    if run["euler_stopped_at"] is None:
        assert times[-1] == pytest.approx(data["horizon"], abs=1e-12)
    else:
        # The Euler form stopped at gimbal lock: its pitch reached 89° there, not before.
        assert run["euler_stopped_at"] == times[-1]
    x, u, rhs = euler_model(vehicle)
    ours = cvodes(x, u, rhs, np.zeros(12), data["rotor_speeds"], times)
    compare(f"{name} (Euler form)", run["euler"], ours)
    if run["euler_stopped_at"] is not None:
        assert abs(ours[7, -1]) > np.radians(88.0) and np.all(np.abs(ours[7, :]) <= np.radians(89.0) + 1e-6)


@pytest.mark.parametrize("name", run_names())
def test_quaternion_form_matches_cvodes(vehicle, open_loop, name):
    run = next(r for r in open_loop["runs"] if r["name"] == name)
    data = next(r for r in exercise_data("open_loop.toml")["run"] if r["name"] == name)
    times = [row[0] for row in run["quaternion"]]
    assert times[-1] == pytest.approx(data["horizon"], abs=1e-12)
    x, u, rhs = quaternion_model(vehicle)
    x0 = np.zeros(13)
    x0[6] = 1.0
    ours = cvodes(x, u, rhs, x0, data["rotor_speeds"], times)
    # Without a norm correction CVODES's quaternion stays unit to its tolerance.
    assert np.max(np.abs(np.linalg.norm(ours[6:10, :], axis=0) - 1)) < 1e-8
    compare(f"{name} (quaternion form)", run["quaternion"], ours)


@pytest.mark.parametrize("name", run_names())
def test_linear_model_matches_cvodes(vehicle, jacobians, open_loop, name):
    """The linear model CasADi builds from its own Jacobians, δẋ = A δx + B (Ω − Ω0)."""
    run = next(r for r in open_loop["runs"] if r["name"] == name)
    data = next(r for r in exercise_data("open_loop.toml")["run"] if r["name"] == name)
    w0, a, b = jacobians
    x, u = ca.SX.sym("x", 12), ca.SX.sym("u", 4)
    rhs = ca.DM(a) @ x + ca.DM(b) @ (u - w0)
    times = [row[0] for row in run["linear"]]
    ours = cvodes(x, u, rhs, np.zeros(12), data["rotor_speeds"], times)
    compare(f"{name} (linear)", run["linear"], ours)


def test_small_input_error_is_what_cvodes_finds(vehicle, jacobians):
    """The small-input case: the pinned end states of both models and the largest position
    difference, recomputed with CVODES on a fine grid."""
    pinned = snapshot_json("hover_linear")["small_input"]
    spec = exercise_data("open_loop.toml")["small_input"]
    w0, a, b = jacobians
    speeds = [w0 + d for d in spec["delta_rotor_speeds"]]
    n = int(round(spec["horizon"] / spec["sample_step"]))
    times = np.linspace(0.0, spec["horizon"], n + 1)
    x, u, rhs = euler_model(vehicle)
    nonlinear = cvodes(x, u, rhs, np.zeros(12), speeds, times)
    xl, ul = ca.SX.sym("x", 12), ca.SX.sym("u", 4)
    linear = cvodes(xl, ul, ca.DM(a) @ xl + ca.DM(b) @ (ul - w0), np.zeros(12), speeds, times)
    np.testing.assert_allclose(pinned["nonlinear_end"]["position"], nonlinear[0:3, -1], rtol=0, atol=1e-8)
    np.testing.assert_allclose(pinned["linear_end"]["position"], linear[0:3, -1], rtol=0, atol=1e-8)
    np.testing.assert_allclose(pinned["nonlinear_end"]["euler"], nonlinear[6:9, -1], rtol=0, atol=1e-8)
    dp = np.max(np.linalg.norm(nonlinear[0:3, :] - linear[0:3, :], axis=0))
    assert pinned["difference"]["position"] == pytest.approx(dp, abs=1e-8)
    assert pinned["relative_position_error"] == pytest.approx(dp / np.max(np.linalg.norm(nonlinear[0:3, :], axis=0)), abs=1e-8)


def test_model_terms_match_casadi(vehicle):
    """§2.1.3 / §2.2.2: at each pinned state (its inputs: attitude, velocity, body rate, rotor
    speeds), CasADi's own right-hand sides give the pinned derivatives of both forms."""
    pinned = snapshot_json("model_terms")
    xe, ue, rhs_e = euler_model(vehicle)
    xq, uq, rhs_q = quaternion_model(vehicle)
    fe = ca.Function("fe", [xe, ue], [rhs_e])
    fq = ca.Function("fq", [xq, uq], [rhs_q])
    for t in pinned["states"]:
        s = t["state"]
        phi, theta, psi = np.radians(s["attitude_deg"])
        x = np.concatenate([np.zeros(3), s["velocity"], [phi, theta, psi], s["body_rate"]])
        got = np.array(fe(x, s["rotor_speeds"])).ravel()
        assert np.allclose(got, t["euler_derivative"], rtol=1e-9, atol=2e-9), s["name"]
        # The quaternion of Rz(ψ) Ry(θ) Rx(φ), built here from half angles.
        c, sn = np.cos(np.array([phi, theta, psi]) / 2), np.sin(np.array([phi, theta, psi]) / 2)
        q = [c[2] * c[1] * c[0] + sn[2] * sn[1] * sn[0], c[2] * c[1] * sn[0] - sn[2] * sn[1] * c[0],
             c[2] * sn[1] * c[0] + sn[2] * c[1] * sn[0], sn[2] * c[1] * c[0] - c[2] * sn[1] * sn[0]]
        assert np.allclose(q, t["quaternion"], atol=2e-9), s["name"]
        xqv = np.concatenate([np.zeros(3), s["velocity"], q, s["body_rate"]])
        got = np.array(fq(xqv, s["rotor_speeds"])).ravel()
        assert np.allclose(got, t["quaternion_derivative"], rtol=1e-9, atol=2e-9), s["name"]
