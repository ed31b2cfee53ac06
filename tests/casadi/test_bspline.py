"""Report §5.2 cross-check: the Cox–de Boor recursion written out symbolically in CasADi.

Each basis function is built as an SX expression in u from the recursion itself (box functions
with if_else, 0/0 terms dropped, the last non-empty interval closed), differentiated by CasADi,
and evaluated where the pinned tables list values. Only the knots come from the Rust side.
"""

import casadi as ca
import numpy as np
import pytest

from pinned import snapshot_json

VALUE_TOL = 1e-12  # the same recursion in double precision; the JSON keeps 9 decimals
JSON_TOL = 1e-9


def basis_expr(knots, k, p, u):
    if p == 0:
        a, b = knots[k], knots[k + 1]
        last_nonempty = max(i for i in range(len(knots) - 1) if knots[i] < knots[-1])
        inside = ca.logic_and(u >= a, u < b)
        if k == last_nonempty:
            inside = ca.logic_or(inside, u == b)
        return ca.if_else(inside, 1, 0) if a < b else ca.SX(0)
    out = ca.SX(0)
    d1 = knots[k + p] - knots[k]
    d2 = knots[k + p + 1] - knots[k + 1]
    if d1 != 0:
        out += (u - knots[k]) / d1 * basis_expr(knots, k, p - 1, u)
    if d2 != 0:
        out += (knots[k + p + 1] - u) / d2 * basis_expr(knots, k + 1, p - 1, u)
    return out


@pytest.mark.parametrize("index", [0, 1])
def test_basis_tables_match_symbolic_recursion(index):
    table = snapshot_json("bspline_basis")[index]
    knots, p = table["knots"], table["degree"]
    u = ca.SX.sym("u")
    count = len(knots) - p - 1
    exprs = [basis_expr(knots, k, p, u) for k in range(count)]
    f = ca.Function("N", [u], [ca.vertcat(*exprs), ca.jacobian(ca.vertcat(*exprs), u)])
    for x, values, derivs in zip(table["u"], table["values"], table["derivatives"]):
        n, dn = (np.array(v).ravel() for v in f(x))
        np.testing.assert_allclose(values, n, atol=JSON_TOL)
        # At a knot the one-sided derivative of a piecewise expression is the right-hand one,
        # which is what the recursion gives too (the box functions are right-continuous).
        np.testing.assert_allclose(derivs, dn, atol=JSON_TOL * (1 + np.max(np.abs(dn))))
        assert abs(sum(n) - 1.0) < VALUE_TOL or x < knots[p] or x > knots[count]


def test_report_example():
    pinned = snapshot_json("bspline")
    knots = pinned["spline"]["knots"]
    points = np.array(pinned["spline"]["control_points"])
    u = ca.SX.sym("u")
    exprs = ca.vertcat(*[basis_expr(knots, k, 1, u) for k in range(2)])
    f = ca.Function("N", [u], [exprs])
    for row in pinned["samples"]:
        n = np.array(f(row["u"])).ravel()
        np.testing.assert_allclose(row["basis"], n, atol=JSON_TOL)
        np.testing.assert_allclose(row["point"], n @ points, atol=JSON_TOL)
    # The report's closed box functions at u = 1: both B_{0,1} and B_{1,1} are 1 there.
    closed = (1 - 0) / 1 * 1 + (2 - 1) / 1 * 1
    assert pinned["closed_interval_sum"] == pytest.approx(closed, abs=0)
    # Tree weights are the recursion's own fractions.
    for tree in pinned["trees"]:
        k, d = tree["index"], tree["order"]
        (left, _), (right, _) = tree["children"]
        assert (left["offset"], left["denominator"]) == (knots[k], knots[k + d - 1] - knots[k])
        assert (right["offset"], right["denominator"]) == (knots[k + d], knots[k + d] - knots[k + 1])
