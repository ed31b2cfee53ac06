"""Report §5.3 cross-check: the flatness map built symbolically in CasADi.

z_B, x_C, y_B, x_B, the thrust, the Z-X-Y angles (by the report's own extraction formulas, which
the book shows to be right) and the report's Z-Y-X rebuild are SX expressions of (a, ψ); they are
evaluated on the data file's cases and compared with the pinned JSON.
"""

import math

import casadi as ca
import numpy as np

from pinned import exercise_data, snapshot_json

TOL = 1e-9  # closed forms in double precision; the JSON keeps 9 decimals


def rz(a):
    return ca.vertcat(ca.horzcat(ca.cos(a), -ca.sin(a), 0), ca.horzcat(ca.sin(a), ca.cos(a), 0), ca.horzcat(0, 0, 1))


def rx(a):
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(a), -ca.sin(a)), ca.horzcat(0, ca.sin(a), ca.cos(a)))


def ry(a):
    return ca.vertcat(ca.horzcat(ca.cos(a), 0, ca.sin(a)), ca.horzcat(0, 1, 0), ca.horzcat(-ca.sin(a), 0, ca.cos(a)))


def flat_map(mass, g):
    a = ca.SX.sym("a", 3)
    psi = ca.SX.sym("psi")
    force = a + ca.vertcat(0, 0, g)
    z_b = force / ca.norm_2(force)
    x_c = ca.vertcat(ca.cos(psi), ca.sin(psi), 0)
    y_b = ca.cross(z_b, x_c) / ca.norm_2(ca.cross(z_b, x_c))
    x_b = ca.cross(y_b, z_b)
    r = ca.horzcat(x_b, y_b, z_b)
    phi = ca.asin(r[2, 1])
    yaw = ca.atan2(-r[0, 1], r[1, 1])
    theta = ca.atan2(-r[2, 0], r[2, 2])
    zyx = rz(yaw) @ ry(theta) @ rx(phi)
    zxy = rz(yaw) @ rx(phi) @ ry(theta)
    angle = lambda m: ca.acos(ca.fmin(1, ca.fmax(-1, (ca.trace(r.T @ m) - 1) / 2)))
    outs = [mass * ca.norm_2(force), z_b, y_b, x_b, r, ca.vertcat(yaw, phi, theta), angle(zyx), zyx, angle(zxy)]
    return ca.Function("flat", [a, psi], outs), ca.Function("singular", [a, psi], [ca.norm_2(force), ca.norm_2(ca.cross(z_b, x_c))])


def test_flat_attitude_matches_symbolic_map():
    data = exercise_data("flat_attitude.toml")
    pinned = snapshot_json("flat_attitude")
    f, singular = flat_map(data["mass"], data["gravity"])
    assert len(pinned["cases"]) == len(data["case"])
    for case, out in zip(data["case"], pinned["cases"]):
        a, psi = case["acceleration"], math.radians(case["yaw_deg"])
        if "Err" in out["result"]:
            force_norm = float(singular(a, psi)[0])
            if "free fall" in out["result"]["Err"]:
                assert force_norm < 1e-9
            else:
                assert float(singular(a, psi)[1]) < 1e-9
            continue
        ours = out["result"]["Ok"]
        thrust, z_b, y_b, x_b, r, angles, zyx_error, zyx, zxy_error = (np.array(v) for v in f(a, psi))
        assert ours["thrust"] == pytest_approx(thrust.item())
        np.testing.assert_allclose(ours["z_b"], z_b.ravel(), atol=TOL)
        np.testing.assert_allclose(ours["y_b"], y_b.ravel(), atol=TOL)
        np.testing.assert_allclose(ours["x_b"], x_b.ravel(), atol=TOL)
        np.testing.assert_allclose(ours["rotation"], r, atol=TOL)
        np.testing.assert_allclose(ours["zyx_rebuild"], zyx, atol=TOL)
        assert abs(zxy_error.item()) < 1e-6  # acos near 1 loses half the digits
        if ours["zxy"]["lock"] is None:
            np.testing.assert_allclose(ours["zxy"]["angles"], angles.ravel(), atol=TOL)
            # acos of a trace is ill-conditioned near 0, but the counterexample is far from it.
            assert ours["zyx_rebuild_error"] == pytest_approx(zyx_error.item(), 1e-7)
        for c in ours["index_checks"]:
            i, j = int(c["entry"][1]), int(c["entry"][2])
            assert c["matrix_value"] == pytest_approx(float(r[i, j]))


def pytest_approx(value, tol=TOL):
    import pytest

    return pytest.approx(value, abs=tol)
