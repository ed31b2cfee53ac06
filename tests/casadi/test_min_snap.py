"""Minimum-snap cross-check (report §6.4 and random problems): the same QP built and solved by
CasADi alone.

Unknowns are the raw-time coefficients a_i of x(t) = Σ a_i (t − t_s)^i on each segment (not our
scaled τ basis). The cost is integrated symbolically: CasADi differentiates x four times, squares
it, takes the polynomial coefficients of the result (poly_coeff) and integrates them term by term
over [0, T_s]; its Hessian is the cost matrix. Waypoint, continuity and corridor rows are built
from CasADi's own derivatives. qpOASES solves it. Our coefficients c_i = a_i T_s^i are compared.
"""

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json

# clarabel stops at a duality gap of ~1e-8 relative; qpOASES (active set) is exact to ~1e-10.
COEFFICIENT_TOL = 1e-5  # |c_ours − c_casadi| ≤ tol · (1 + |c|), metres
COST_TOL = 1e-6         # relative


def problem_from_file(name, data=None):
    data = exercise_data(name) if data is None else data
    waypoints = []
    for w in data.get("waypoint", []):
        waypoints.append({"time": w["time"], "fixed": [w.get(k) for k in ("position", "velocity", "acceleration", "jerk")]})
    c = data["corridors"]
    corridors = [
        {
            "time": t,
            "lower": [c["x_lower"][i], c["y_lower"][i], c["z_lower"][i]],
            "upper": [c["x_upper"][i], c["y_upper"][i], c["z_upper"][i]],
        }
        for i, t in enumerate(c["times"])
    ]
    return {
        "degree": data["degree"],
        "minimise": data["minimise"],
        "continuity": data["continuity"],
        "knots": data["knots"],
        "waypoints": waypoints,
        "corridors": corridors,
    }


def build_qp(p):
    """The QP's unknowns, cost and constraint rows with their bounds, all built by CasADi."""
    n, k, knots = p["degree"], p["minimise"], p["knots"]
    m = len(knots) - 1
    t = ca.SX.sym("t")
    a = [[ca.SX.sym(f"a_{axis}_{s}", n + 1) for s in range(m)] for axis in range(3)]
    def poly(coeffs):
        return sum(coeffs[i] * t**i for i in range(n + 1))
    def deriv(ex, d):
        for _ in range(d):
            ex = ca.jacobian(ex, t)
        return ex
    def at(ex, value):
        return ca.substitute(ex, t, value)
    cost = 0
    for axis in range(3):
        for s in range(m):
            length = knots[s + 1] - knots[s]
            sq = deriv(poly(a[axis][s]), k) ** 2
            b = ca.poly_coeff(sq, t)  # highest power first
            deg = b.shape[0] - 1
            cost += sum(b[j] * length ** (deg - j + 1) / (deg - j + 1) for j in range(deg + 1))
    g, lbg, ubg = [], [], []
    def equal(ex, value):
        g.append(ex); lbg.append(value); ubg.append(value)
    for w in p["waypoints"]:
        knot = min(range(m + 1), key=lambda i: abs(knots[i] - w["time"]))
        s, local = (m - 1, knots[m] - knots[m - 1]) if knot == m else (knot, 0.0)
        for d, value in enumerate(w["fixed"]):
            if value is None:
                continue
            for axis in range(3):
                equal(at(deriv(poly(a[axis][s]), d), local), value[axis])
    for s in range(1, m):
        length = knots[s] - knots[s - 1]
        for d in range(p["continuity"] + 1):
            for axis in range(3):
                equal(at(deriv(poly(a[axis][s - 1]), d), length) - at(deriv(poly(a[axis][s]), d), 0.0), 0.0)
    for c in p["corridors"]:
        s = max(i for i in range(m) if c["time"] >= knots[i])
        for axis in range(3):
            g.append(at(poly(a[axis][s]), c["time"] - knots[s]))
            lbg.append(c["lower"][axis]); ubg.append(c["upper"][axis])
    x = ca.vertcat(*[a[axis][s] for axis in range(3) for s in range(m)])
    return x, cost, ca.vertcat(*g), lbg, ubg


def to_scaled(p, flat):
    """Raw-time coefficients (the CasADi unknowns) as our [segment][axis] τ-basis ones."""
    n, knots = p["degree"], p["knots"]
    m = len(knots) - 1
    coefficients = []
    for s in range(m):
        length = knots[s + 1] - knots[s]
        row = []
        for axis in range(3):
            start = (axis * m + s) * (n + 1)
            row.append([flat[start + i] * length**i for i in range(n + 1)])
        coefficients.append(row)
    return np.array(coefficients)


def solve_with_casadi(p):
    x, cost, g, lbg, ubg = build_qp(p)
    solver = ca.qpsol("S", "qpoases", {"x": x, "f": cost, "g": g}, {"printLevel": "none", "error_on_fail": True})
    sol = solver(lbg=ca.DM(lbg), ubg=ca.DM(ubg))
    return to_scaled(p, np.array(sol["x"]).ravel()), float(sol["f"])


def assert_close(ours, theirs):
    ours = np.array(ours)
    assert ours.shape == theirs.shape
    assert np.all(np.abs(ours - theirs) <= COEFFICIENT_TOL * (1 + np.abs(theirs))), np.max(np.abs(ours - theirs))


def test_maze_problem_matches_casadi():
    pinned = snapshot_json("min_snap")
    p = problem_from_file("min_snap.toml")
    coefficients, cost = solve_with_casadi(p)
    assert_close(pinned["trajectory"]["coefficients"], coefficients)
    assert pinned["cost"] == pytest.approx(cost, rel=COST_TOL)


@pytest.mark.parametrize("index", range(4))
def test_random_problems_match_casadi(index):
    case = snapshot_json("min_snap_random")[index]
    coefficients, cost = solve_with_casadi(case["problem"])
    assert_close(case["coefficients"], coefficients)
    assert case["cost"] == pytest.approx(cost, rel=COST_TOL)
