"""Minimum snap built and solved by CasADi in a Chebyshev basis of its own, shared by the degree
study's check (test_min_snap_degrees.py) and the hoops' (test_hoops.py).

Ours solves in an orthonormal Legendre basis of the snap (src/trajectory/min_snap_basis.rs);
this uses none of it. Unknowns are the coefficients of Chebyshev polynomials T_j(2τ − 1),
τ = (t − t_s)/T_s, each divided by (1 + j²)^k so that its k-th derivative is of order one (the
Chebyshev recurrence is written out in CasADi SX, and every derivative comes from ca.jacobian).
The cost ∫₀¹ (d^k x/dτ^k)² dτ is integrated by Gauss–Legendre quadrature with n + 1 nodes, exact
for the polynomial of degree 2(n − k) it integrates; times T_s^(1−2k). Its Hessian's condition
number (block j ≥ k) stays below 1e5 up to degree 20, where the monomial block is singular in
double precision. A point is evaluated in the same basis (numpy's Chebyshev series), never
through monomials.
"""

import casadi as ca
import numpy as np

FEAS_TOL = 1e-8   # m (and m/s^d for derivative rows): how far CasADi's point may break a row


def build(p):
    """The QP's Hessian H (½ uᵀHu = cost), constraint rows A and bounds, as numpy arrays."""
    n, k, knots = p["degree"], p["minimise"], p["knots"]
    m = len(knots) - 1
    lengths = [knots[s + 1] - knots[s] for s in range(m)]
    tau = ca.SX.sym("tau")
    x = 2 * tau - 1
    cheb = [ca.SX(1), x]
    for j in range(1, n):
        cheb.append(2 * x * cheb[j] - cheb[j - 1])
    basis = ca.vertcat(*[cheb[j] / (1.0 + j * j) ** k for j in range(n + 1)])
    derivatives = [basis]
    for _ in range(max(k, p["continuity"])):
        derivatives.append(ca.jacobian(derivatives[-1], tau))
    rows_at = ca.Function("rows", [tau], derivatives)

    def row(d, t):
        return np.array(rows_at(t)[d]).ravel()

    nodes, weights = np.polynomial.legendre.leggauss(n + 1)
    gram = sum(w * np.outer(row(k, (t + 1) / 2), row(k, (t + 1) / 2)) for t, w in zip(nodes, weights / 2))
    width = n + 1
    size = 3 * m * width

    def var(axis, s):
        return slice((axis * m + s) * width, (axis * m + s + 1) * width)

    h = np.zeros((size, size))
    for axis in range(3):
        for s in range(m):
            h[var(axis, s), var(axis, s)] = 2 * gram * lengths[s] ** (1 - 2 * k)
    a, lower, upper = [], [], []

    def add(entries, lo, hi):
        r = np.zeros(size)
        for where, values in entries:
            r[where] += values
        a.append(r)
        lower.append(lo)
        upper.append(hi)

    for w in p["waypoints"]:
        knot = min(range(m + 1), key=lambda i: abs(knots[i] - w["time"]))
        s, t = (m - 1, 1.0) if knot == m else (knot, 0.0)
        for d, value in enumerate(w["fixed"]):
            if value is not None:
                for axis in range(3):
                    add([(var(axis, s), row(d, t) / lengths[s] ** d)], value[axis], value[axis])
    for s in range(1, m):
        for d in range(p["continuity"] + 1):
            for axis in range(3):
                add([(var(axis, s - 1), row(d, 1.0) / lengths[s - 1] ** d),
                     (var(axis, s), -row(d, 0.0) / lengths[s] ** d)], 0.0, 0.0)
    for c in p["corridors"]:
        s = min(max(i for i in range(m) if c["time"] >= knots[i]), m - 1)
        t = (c["time"] - knots[s]) / lengths[s]
        for axis in range(3):
            add([(var(axis, s), row(0, t))], c["lower"][axis], c["upper"][axis])
    return h, np.array(a), np.array(lower), np.array(upper), np.linalg.cond(gram[k:, k:])


def conic(name, h, a, options):
    qp = {"h": ca.DM(h).sparsity(), "a": ca.DM(a).sparsity()}
    return ca.conic("S", name, qp, {"error_on_fail": False, **options})


def feasible(h, a, lower, upper):
    """HiGHS on the constraints alone: True, or False when it proves them infeasible."""
    solver = conic("highs", 0 * h, a, {"highs": {"output_flag": False}})
    solver(h=ca.DM(0 * h), a=ca.DM(a), lba=ca.DM(lower), uba=ca.DM(upper), lbx=-ca.inf, ubx=ca.inf)
    status = solver.stats()["return_status"]
    assert status in ("Optimal", "Infeasible"), status
    return status == "Optimal"


def solve(h, a, lower, upper):
    """qrqp's point u, checked against every row (FEAS_TOL); its cost is ½ uᵀHu."""
    quiet = {"print_iter": False, "print_header": False, "print_info": False}
    solver = conic("qrqp", h, a, quiet)
    u = np.array(solver(h=ca.DM(h), a=ca.DM(a), lba=ca.DM(lower), uba=ca.DM(upper),
                        lbx=-ca.inf, ubx=ca.inf)["x"]).ravel()
    assert solver.stats()["success"], solver.stats()["return_status"]
    g = a @ u
    broken = max(np.max(lower - g), np.max(g - upper))
    assert broken <= FEAS_TOL, f"qrqp's point breaks a constraint by {broken}"
    return u


def position(p, u, t):
    """The solution's position [m] at time t (array of 3), from qrqp's point u of build(p)."""
    n, k, knots = p["degree"], p["minimise"], p["knots"]
    m = len(knots) - 1
    s = min(max(i for i in range(m) if t >= knots[i]), m - 1)
    tau = (t - knots[s]) / (knots[s + 1] - knots[s])
    scale = np.array([(1.0 + j * j) ** k for j in range(n + 1)])
    width = n + 1
    return np.array([np.polynomial.chebyshev.chebval(2 * tau - 1, u[(axis * m + s) * width:(axis * m + s + 1) * width] / scale)
                     for axis in range(3)])
