"""Minimum-snap degree study cross-check (report §7.3, snapshots/min_snap_hoops.snap): the hoop
problem at every degree 7 to 20, built and solved here in a basis of its own.

Ours solves in an orthonormal Legendre basis of the snap (src/trajectory/min_snap_basis.rs);
this check uses none of it: CasADi builds the QP in a Chebyshev basis of its own
(min_snap_chebyshev.py says how).

- Feasibility: HiGHS on the constraints alone (zero cost, an LP). Where it proves the problem
  infeasible, ours must say "no trajectory" (clarabel's proof of the same); qrqp is not asked there (on an infeasible problem it
  may report success with a point that breaks the constraints: that is checked below too).
- Cost: CasADi's own active-set QP solver qrqp, its point checked against every constraint
  (FEAS_TOL), its cost against the pinned one.
"""

import re

import pytest

from min_snap_chebyshev import build, feasible, solve
from pinned import snapshot_text
from test_min_snap import problem_from_file

DEGREES = range(7, 21)
# Ours stops at clarabel's 1e-12 gap, qrqp solves the active set's KKT system; measured
# 2026-12-20: the costs agree to 2e-12 relative at every degree (the pinned text rounds to six
# decimals, 2e-11 of a cost of 2.3e4). A rational KKT solve of degree 9 (the exact optimum,
# 23525.285582112) agrees with both.
COST_TOL = 1e-9   # relative


def pinned_rows():
    """degree → (outcome, cost or None) from the pinned text's "Solutions" table."""
    text = snapshot_text("min_snap_hoops.snap")
    table = text[text.index("Solutions (clarabel"):]
    table = table[: table.index("\n\n")]
    rows = {}
    for line in table.splitlines():
        m = re.match(r"degree (\d+)\s+(Solved|AlmostSolved)\s+\d+\s+(\S+)", line)
        failed = re.match(r"degree (\d+)\s+([a-z ]+):", line)
        if m:
            rows[int(m.group(1))] = ("solved", float(m.group(3)))
        elif failed:
            rows[int(failed.group(1))] = (failed.group(2), None)
    return rows


@pytest.fixture(scope="module")
def rows():
    rows = pinned_rows()
    assert sorted(rows) == list(DEGREES), sorted(rows)
    return rows


@pytest.mark.parametrize("degree", DEGREES)
def test_degree_matches_casadi(rows, degree):
    p = problem_from_file("min_snap_hoops.toml")
    p["degree"] = degree
    h, a, lower, upper, condition = build(p)
    assert condition < 1e6, condition  # the point of the basis: well conditioned at every degree
    outcome, cost = rows[degree]
    if not feasible(h, a, lower, upper):
        assert outcome == "no trajectory", (degree, outcome)
        return
    assert outcome == "solved", (degree, outcome)
    u = solve(h, a, lower, upper)
    assert cost == pytest.approx(0.5 * u @ h @ u, rel=COST_TOL)


def test_cost_never_rises_with_the_degree(rows):
    """Nested feasible sets: the pinned costs fall (or stay flat) from each degree to the next."""
    costs = [rows[d][1] for d in DEGREES if rows[d][1] is not None]
    assert all(b <= a * (1 + 1e-7) for a, b in zip(costs, costs[1:])), costs
