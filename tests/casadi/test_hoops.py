"""Hoops cross-check (Hardware chapter, report §7.3): the plan through the hoops rebuilt here,
and its clearance to each rim measured here, against the pinned planned records of
snapshots/hoops.json.snap.

Taken from the Rust side: the data files the example reads (examples/data/hoops.toml and the
trajectory file it names, min_snap_hoops.toml) and the pinned answer. Rebuilt here:
- the trajectory: CasADi's own QP at hoops.toml's degree, in the scaled basis τ = (t − t_s)/T_s
  (the raw-time form of test_min_snap is too ill-conditioned at degree 9 over 6 s segments: t⁹
  reaches 1e7); the cost and every constraint row built from CasADi's symbolic derivatives in τ,
  times T_s^−d for the d-th derivative in t; CasADi's own qrqp solves it;
- the geometry: for each hoop, d = (p − c)·n, ρ = |(p − c) − d n| and the gap
  √((ρ − R)² + d²) − r − r_v, with numpy, at the trajectory's points every millisecond (as the
  Rust watch samples the plan); a crossing is a sign change of d at ρ < R (ρ interpolated).
"""

import numpy as np
import pytest

import casadi as ca

from pinned import exercise_data, snapshot_json
from test_min_snap import problem_from_file

# The two solutions (ours by clarabel, which stops at a relative gap of ~1e-8, this one by
# qrqp) differ by a few micrometres: measured 2026-12-16, smallest gaps by 5.6e-6 m at most,
# radii at a crossing by 2.7e-6 m. A hoop moved by a millimetre moves them 200 times as much.
GAP_TOL = 5e-5          # m
RADIAL_TOL = 1e-4       # m, at a crossing
# A smallest gap's instant sits at the bottom of a flat minimum: a micrometre in the plan moves
# it by a millisecond or two (measured: the same instant). A crossing at a hoop's centre is where
# the plan is at rest (d grows like (t − t_k)³), so its instant moves by tens of milliseconds for
# the same difference (measured: 1 to 3 ms).
GAP_TIME_TOL = 0.005    # s
CROSSING_TIME_TOL = 0.05  # s


def solve_scaled(p):
    """min Σ_s ∫ ‖x^(k)(t)‖² dt over the coefficients c of x = Σ c_i τ^i per segment and axis:
    ∫_{t_s}^{t_s+T} (d^k x/dt^k)² dt = T^(1−2k) ∫₀¹ (d^k x/dτ^k)² dτ."""
    n, k, knots = p["degree"], p["minimise"], p["knots"]
    m = len(knots) - 1
    lengths = [knots[s + 1] - knots[s] for s in range(m)]
    tau = ca.SX.sym("tau")
    c = [[ca.SX.sym(f"c_{axis}_{s}", n + 1) for s in range(m)] for axis in range(3)]

    def deriv(axis, s, d):
        """d-th derivative in t of segment s's polynomial, as an expression in τ."""
        ex = sum(c[axis][s][i] * tau**i for i in range(n + 1))
        for _ in range(d):
            ex = ca.jacobian(ex, tau)
        return ex / lengths[s] ** d

    def at(ex, value):
        return ca.substitute(ex, tau, value)

    cost = 0
    for axis in range(3):
        for s in range(m):
            sq = deriv(axis, s, k) ** 2
            b = ca.poly_coeff(sq, tau)  # highest power first
            deg = b.shape[0] - 1
            cost += lengths[s] * sum(b[j] / (deg - j + 1) for j in range(deg + 1))
    g, lbg, ubg = [], [], []
    for w in p["waypoints"]:
        knot = min(range(m + 1), key=lambda i: abs(knots[i] - w["time"]))
        s, local = (m - 1, 1.0) if knot == m else (knot, 0.0)
        for d, value in enumerate(w["fixed"]):
            if value is not None:
                for axis in range(3):
                    g.append(at(deriv(axis, s, d), local)); lbg.append(value[axis]); ubg.append(value[axis])
    for s in range(1, m):
        for d in range(p["continuity"] + 1):
            for axis in range(3):
                g.append(at(deriv(axis, s - 1, d), 1.0) - at(deriv(axis, s, d), 0.0)); lbg.append(0.0); ubg.append(0.0)
    for corridor in p["corridors"]:
        s = min(max(i for i in range(m) if corridor["time"] >= knots[i]), m - 1)
        for axis in range(3):
            g.append(at(deriv(axis, s, 0), (corridor["time"] - knots[s]) / lengths[s]))
            lbg.append(corridor["lower"][axis]); ubg.append(corridor["upper"][axis])
    x = ca.vertcat(*[c[axis][s] for axis in range(3) for s in range(m)])
    # qrqp, CasADi's own active-set QP solver (qpOASES in its dense mode gives up on this one).
    quiet = {"print_iter": False, "print_header": False, "print_info": False}
    solver = ca.qpsol("S", "qrqp", {"x": x, "f": cost, "g": ca.vertcat(*g)}, {**quiet, "error_on_fail": True})
    flat = np.array(solver(lbg=ca.DM(lbg), ubg=ca.DM(ubg))["x"]).ravel()
    return [[flat[(axis * m + s) * (n + 1):(axis * m + s + 1) * (n + 1)] for axis in range(3)] for s in range(m)]


def evaluate(p, coefficients, t):
    """Position at time t from [segment][axis][i] coefficients of τ = (t − t_s)/T_s."""
    knots = p["knots"]
    s = min(max(i for i in range(len(knots) - 1) if t >= knots[i]), len(knots) - 2)
    tau = (t - knots[s]) / (knots[s + 1] - knots[s])
    return np.array([np.polyval(coefficients[s][axis][::-1], tau) for axis in range(3)])


@pytest.fixture(scope="module")
def plan():
    mission = exercise_data("hoops.toml")
    p = problem_from_file(mission["trajectory"])
    p["degree"] = mission["degree"]
    coefficients = solve_scaled(p)
    return mission, p, coefficients


def watch(mission, p, coefficients):
    """Each hoop's smallest gap (gap, t) and crossings (t, ρ, forward) over the plan, every ms."""
    points = [w["fixed"][0] for w in p["waypoints"]]
    records = []
    start, end = p["knots"][0], p["knots"][-1]
    times = np.arange(round(start * 1000), round(end * 1000) + 1) / 1000.0
    positions = np.array([evaluate(p, coefficients, t) for t in times])
    for hoop in mission["hoop"]:
        c = np.array(points[hoop["waypoint"] - 1], float)
        n = np.array(hoop["normal"], float)
        n /= np.linalg.norm(n)
        offset = positions - c
        d = offset @ n
        rho = np.linalg.norm(offset - np.outer(d, n), axis=1)
        gap = np.sqrt((rho - hoop["radius"]) ** 2 + d**2) - hoop["tube"] - mission["vehicle_radius"]
        k = int(np.argmin(gap))
        crossings = []
        for i in range(1, len(times)):
            if (d[i - 1] < 0.0) != (d[i] < 0.0):
                s = d[i - 1] / (d[i - 1] - d[i])
                radial = rho[i - 1] + s * (rho[i] - rho[i - 1])
                if radial < hoop["radius"]:
                    crossings.append((times[i], radial, bool(d[i - 1] < 0.0)))
        records.append({"smallest": (gap[k], times[k]), "crossings": crossings})
    return records


def test_the_plan_clears_every_rim_as_pinned(plan):
    mission, p, coefficients = plan
    pinned = snapshot_json("hoops")["planned"]
    ours = watch(mission, p, coefficients)
    assert len(ours) == len(pinned) == len(mission["hoop"])
    for hoop, mine, theirs in zip(mission["hoop"], ours, pinned):
        gap, t, _ = theirs["smallest"]
        assert mine["smallest"][0] == pytest.approx(gap, abs=GAP_TOL), hoop["name"]
        assert mine["smallest"][1] == pytest.approx(t, abs=GAP_TIME_TOL), hoop["name"]
        assert len(mine["crossings"]) == len(theirs["crossings"]), (hoop["name"], mine["crossings"], theirs["crossings"])
        for (time, radial, forward), c in zip(mine["crossings"], theirs["crossings"]):
            assert forward == c["forward"], hoop["name"]
            assert time == pytest.approx(c["time"], abs=CROSSING_TIME_TOL), hoop["name"]
            assert radial == pytest.approx(c["radial"], abs=RADIAL_TOL), hoop["name"]


def test_the_plan_goes_through_each_hoop_forward_inside_its_opening(plan):
    """Independent of the pin: every hoop is crossed in its own direction, inside the opening."""
    mission, p, coefficients = plan
    for hoop, record in zip(mission["hoop"], watch(mission, p, coefficients)):
        opening = hoop["radius"] - hoop["tube"] - mission["vehicle_radius"]
        assert any(forward and radial < opening for _, radial, forward in record["crossings"]), hoop["name"]
        assert record["smallest"][0] > 0.0, hoop["name"]
