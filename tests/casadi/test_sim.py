"""Sim-core cross-check: the reference closed loop (tests/sim.rs, `closed_loop_hover`)
re-simulated with CasADi.

Only the inputs come from the pinned JSON (gains, reference, control period, horizon); the
model is the cross-check's own (test_model.euler_model, from vehicle.toml), the allocation is
solved from the report's plus-layout torque equations, the controller is written out from its
formulas (src/model/hover_hold.rs documents them), and every control period is integrated by
CVODES with the rotor speeds held: the zero-order hold, independently of our RK4 runner.
"""

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json
from test_model import euler_model, rotor_terms

# RK4 at 1 ms against CVODES at 1e-12: the attitude loop (10 rad/s) makes RK4's error about
# (10 · 1e-3)^4 relative per unit time; the JSON keeps 9 decimals.
STATE_ATOL = 1e-6
ROTOR_RTOL = 1e-6


@pytest.fixture(scope="module")
def pinned():
    return snapshot_json("closed_loop_hover")


def mixing(v):
    """Column i: thrust and torques of Ω_i² = 1, the others 0 (from the report's equations)."""
    cols = []
    for i in range(4):
        e = [1.0 if j == i else 0.0 for j in range(4)]
        thrust, tau = rotor_terms(v, e)
        cols.append(np.array(ca.DM(ca.vertcat(thrust, tau))).ravel())
    return np.column_stack(cols)


def controller(v, gains, reference, x, integral):
    m, g = v["mass"], v["gravity"]
    inertia = v["inertia"]
    error_z = reference[0] - x[2]
    a_z = gains["kp_z"] * error_z - gains["kd_z"] * x[5] + gains["ki_z"] * integral
    thrust = m * (g + a_z) / (np.cos(x[6]) * np.cos(x[7]))
    wanted = [0.0, 0.0, reference[1]]
    tau = [inertia[i] * (gains["kp_attitude"] * (wanted[i] - x[6 + i]) - gains["kd_attitude"] * x[9 + i]) for i in range(3)]
    squares = np.linalg.solve(mixing(v), np.array([thrust, *tau]))
    return np.sqrt(np.maximum(squares, 0.0)), error_z


def test_closed_loop_matches_cvodes_with_a_zero_order_hold(pinned):
    v = exercise_data(pinned["vehicle"])
    s = pinned["settings"]
    period, horizon, every = s["control_period"], s["horizon"], s["log_every"]
    x_sym, u_sym, rhs = euler_model(v)
    step = ca.integrator("step", "cvodes", {"x": x_sym, "p": u_sym, "ode": rhs}, 0.0, period,
                         {"reltol": 1e-12, "abstol": 1e-14})
    n = int(round(horizon / period))
    x, integral = np.zeros(12), 0.0
    states, speeds = [], []
    for k in range(n + 1):
        u, error_z = controller(v, pinned["gains"], pinned["reference"], x, integral)
        if k % every == 0:
            states.append(x.copy())
            speeds.append(u if k < n else speeds_held)
        if k == n:
            break
        integral += error_z * period
        x = np.array(step(x0=x, p=u)["xf"]).ravel()
        speeds_held = u
    assert len(states) == len(pinned["times"])
    ours, theirs = np.array(pinned["states"]), np.array(states)
    worst = np.abs(ours - theirs).max()
    assert worst < STATE_ATOL, f"largest state difference {worst:.3e}"
    ours_u, theirs_u = np.array(pinned["rotor_speeds"]), np.array(speeds)
    rel = (np.abs(ours_u - theirs_u) / np.abs(theirs_u).max()).max()
    assert rel < ROTOR_RTOL, f"largest rotor-speed difference {rel:.3e} relative"
    # And the loop does what it is for: z and ψ at the reference at the end.
    assert abs(theirs[-1][2] - pinned["reference"][0]) < 1e-3
    assert abs(theirs[-1][8] - pinned["reference"][1]) < 1e-3
