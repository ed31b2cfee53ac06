"""Report §5.1 cross-check: the boundary-value polynomial rebuilt with CasADi.

CasADi differentiates x(t) = sum a_i t^i symbolically, forms the conditions at both ends as
expressions in the unknown coefficients, takes their Jacobian (the constraint matrix) and solves
the linear system itself. Only the problem file and the pinned answer come from the Rust side.
"""

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json

DERIVATIVES = ["position", "velocity", "acceleration", "jerk"]

# Tolerances, each stated for what it compares.
COEFFICIENT_TOL = 1e-9  # the pinned JSON is rounded to 1e-9; the solves are exact to ~1e-14
PEAK_VALUE_TOL = 1e-7   # the dense grid misses a smooth peak by (dt/2)^2 |f''| / 2, here < 1e-8
PEAK_TIME_TOL = 1e-4    # a flat peak locates less sharply than it evaluates


def conditions(end: dict) -> list[float]:
    values = []
    for name in DERIVATIVES:
        if name not in end:
            break
        values.append(float(end[name]))
    return values


@pytest.fixture(scope="module")
def problem():
    data = exercise_data("quintic.toml")
    start, end = conditions(data["start"]), conditions(data["end"])
    assert len(start) == len(end)
    k, duration = len(start), float(data["duration"])
    n = 2 * k

    t = ca.SX.sym("t")
    a = ca.SX.sym("a", n)
    x = sum(a[i] * t**i for i in range(n))
    derivs = [x]
    for _ in range(1, k + 1):
        derivs.append(ca.jacobian(derivs[-1], t))
    residual = []
    for order in range(k):
        d = ca.Function("d", [t, a], [derivs[order]])
        residual.append(d(0, a) - start[order])
        residual.append(d(duration, a) - end[order])
    g = ca.vertcat(*residual)
    big_c = ca.Function("C", [a], [ca.jacobian(g, a)])(np.zeros(n))
    rhs = -ca.Function("g", [a], [g])(np.zeros(n))
    coefficients = np.array(ca.solve(ca.DM(big_c), ca.DM(rhs))).ravel()
    return {
        "duration": duration,
        "coefficients": coefficients,
        "derivative": [ca.Function(f"x{o}", [t, a], [derivs[o]]) for o in range(k + 1)],
    }


@pytest.fixture(scope="module")
def pinned():
    return snapshot_json("quintic")


def test_coefficients_match(problem, pinned):
    ours = np.array(pinned["polynomial"]["coefficients"])
    assert ours.shape == problem["coefficients"].shape
    np.testing.assert_allclose(ours, problem["coefficients"], rtol=0, atol=COEFFICIENT_TOL)


def test_duration_matches(problem, pinned):
    assert pinned["duration"] == pytest.approx(problem["duration"], abs=0)


def test_boundary_values_hold(problem, pinned):
    a = problem["coefficients"]
    for check in pinned["boundary_check"]:
        t = problem["duration"] if check["at_end"] else 0.0
        value = float(problem["derivative"][check["derivative"]](t, a))
        assert check["achieved"] == pytest.approx(value, abs=COEFFICIENT_TOL)
        assert check["wanted"] == pytest.approx(value, abs=COEFFICIENT_TOL)


def test_peaks_match_dense_sampling(problem, pinned):
    a = problem["coefficients"]
    grid = np.linspace(0.0, problem["duration"], 200_001)
    assert pinned["peaks"], "the pinned answer lists no peaks"
    for peak in pinned["peaks"]:
        f = problem["derivative"][peak["derivative"]].map(len(grid))
        values = np.abs(np.array(f(grid, ca.repmat(ca.DM(a), 1, len(grid)))).ravel())
        i = int(np.argmax(values))
        assert abs(peak["value"]) == pytest.approx(values[i], abs=PEAK_VALUE_TOL)
        # Where the peak value is reached (any place within tolerance counts, for ties).
        near = grid[np.abs(values - values[i]) < PEAK_VALUE_TOL]
        assert np.min(np.abs(near - peak["t"])) < PEAK_TIME_TOL
