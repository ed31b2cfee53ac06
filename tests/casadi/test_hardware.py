"""Report Part VII cross-check: the thrust-to-PWM fits and the motion-capture calibration,
recomputed from the data files with numpy, scipy and CasADi.

Only the inputs (examples/data/thrust_pwm.toml, mocap_calibration.toml) and the pinned answers
(the JSON snapshots) come from the Rust side. The fits here are made independently: numpy's
lstsq for the linear and quadratic fits, CasADi solving the normal equations of the firmware
form, scipy's Student t for the intervals, scipy's polar decomposition for the rotation, and
the firmware map inverted with numpy's polynomial roots.
"""

import casadi as ca
import numpy as np
import pytest
from scipy import linalg, stats

from pinned import exercise_data, snapshot_json

COEFFICIENT_TOL = 1e-6   # relative: the snapshot keeps 9 decimals; SVD and lstsq agree to ~1e-12
INTERVAL_TOL = 1e-6      # relative, on the half-widths
PWM_TOL = 1e-4           # PWM units at hover
ROUTE_TOL = 1e-9         # metres (JSON rounding)


def close(a, b, rel):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert np.all(np.abs(a - b) <= rel * np.maximum(1.0, np.abs(b))), (a, b)


def fit(x, y):
    """Least squares with 95 % intervals, as any statistics text writes it."""
    beta, *_ = np.linalg.lstsq(x, y, rcond=None)
    r = y - x @ beta
    dof = x.shape[0] - x.shape[1]
    s2 = r @ r / dof
    se = np.sqrt(np.diag(s2 * np.linalg.inv(x.T @ x)))
    return beta, stats.t.ppf(0.975, dof) * se


@pytest.fixture(scope="module")
def thrust():
    data = exercise_data("thrust_pwm.toml")
    cols = data["log"]["columns"]
    rows = np.array(data["log"]["rows"], float)
    pwm = rows[:, cols.index("pwm")]
    t = data["vehicle"]["mass"] * data["vehicle"]["gravity"] * rows[:, cols.index("acc_z")]
    return data, pwm, t, snapshot_json("thrust_pwm")


def test_linear_and_quadratic_fits(thrust):
    _, pwm, t, pinned = thrust
    for name, powers in [("linear", [0, 1]), ("quadratic", [0, 1, 2])]:
        beta, half = fit(np.column_stack([t**k for k in powers]), pwm)
        close(pinned[name], beta, COEFFICIENT_TOL)
        close(pinned[f"{name}_half_widths"], half, INTERVAL_TOL)


def test_firmware_form_by_casadi(thrust):
    data, pwm, t, pinned = thrust
    p = pwm / 65535.0
    x = ca.DM(np.column_stack([p**2, p]))
    y = ca.DM(t / data["firmware"]["rotors"])
    beta = np.array(ca.solve(x.T @ x, x.T @ y)).ravel()
    close(pinned["firmware_form"], beta, COEFFICIENT_TOL)
    _, half = fit(np.column_stack([p**2, p]), t / data["firmware"]["rotors"])
    close(pinned["firmware_form_half_widths"], half, INTERVAL_TOL)


def test_mappings_at_hover(thrust):
    data, pwm, t, pinned = thrust
    fw, r = data["firmware"], data["report"]
    weight = data["vehicle"]["mass"] * data["vehicle"]["gravity"]

    def force(u):
        p = min(max(u, 0.0), 65535.0) / 65535.0
        return fw["rotors"] * (fw["a"] * p * p + fw["b"] * p)

    roots = np.roots([fw["a"], fw["b"], -weight / fw["rotors"]])
    inverse = 65535.0 * roots[roots > 0][0]
    lin, _ = fit(np.column_stack([np.ones_like(t), t]), pwm)
    quad, _ = fit(np.column_stack([np.ones_like(t), t, t**2]), pwm)
    expected = [
        r["regression"]["c0"] + r["regression"]["c1"] * weight,
        r["hover_anchored"]["c0"] + r["hover_anchored"]["c1"] * weight,
        r["hover_anchored"]["c0"],
        lin[0] + lin[1] * weight,
        quad[0] + quad[1] * weight + quad[2] * weight**2,
        inverse,
    ]
    got = pinned["hover"]
    assert len(got) == len(expected)
    for h, e in zip(got, expected):
        assert abs(h["pwm"] - e) < PWM_TOL, (h, e)
        assert abs(h["thrust_to_weight"] - force(e) / weight) < 1e-8, (h, e)
    implied = (r["anchor_pwm"] - r["hover_anchored"]["c1"]) / r["anchor_constant"] / data["vehicle"]["gravity"]
    assert abs(pinned["implied_mass"] - implied) < 1e-9
    assert abs(pinned["firmware_mass_at_anchor"] - force(r["hover_anchored"]["c0"]) / data["vehicle"]["gravity"]) < 1e-9


@pytest.fixture(scope="module")
def mocap():
    return exercise_data("mocap_calibration.toml"), snapshot_json("mocap_calibration")


def test_per_axis_and_affine_fits(mocap):
    data, pinned = mocap
    for sample, got in zip(data["sample"], pinned["samples"]):
        cols = sample["log"]["columns"]
        rows = np.array(sample["log"]["rows"], float)
        m = rows[:, [cols.index(c) for c in ("map_x", "map_y", "map_z")]]
        w = rows[:, [cols.index(c) for c in ("mocap_x", "mocap_y", "mocap_z")]]
        ss = 0.0
        for axis in range(3):
            x = np.column_stack([np.ones(len(m)), m[:, axis]])
            beta, half = fit(x, w[:, axis])
            close(got["per_axis"][axis][0], beta, COEFFICIENT_TOL)
            close(got["per_axis"][axis][1], half, INTERVAL_TOL)
            ss += np.sum((w[:, axis] - x @ beta) ** 2)
        assert abs(got["per_axis_rms"] - np.sqrt(ss / len(m))) < 1e-9
        design = np.column_stack([np.ones(len(m)), m])
        coef, *_ = np.linalg.lstsq(design, w, rcond=None)
        a, t = coef[1:].T, coef[0]
        close(np.array(got["affine"]["matrix"]), a, COEFFICIENT_TOL)
        close(got["affine"]["translation"], t, COEFFICIENT_TOL)
        rot, stretch = linalg.polar(a)  # a = rot @ stretch
        close(np.array(got["affine"]["rotation"]), rot, COEFFICIENT_TOL)
        close(got["affine"]["stretch"], np.diag(stretch), COEFFICIENT_TOL)
        yaw = np.degrees(np.arctan2(rot[1, 0], rot[0, 0]))
        assert abs(got["affine"]["yaw"] - yaw) < 1e-6
        rms = np.sqrt(np.sum((w - design @ coef) ** 2) / len(m))
        assert abs(got["affine"]["rms_residual"] - rms) < 1e-9
        assert got["rotation_needed"] == bool(got["per_axis_rms"] > 1.5 * rms)


def test_route_uses_the_first_calibration(mocap):
    data, pinned = mocap
    offsets_scales = pinned["samples"][0]["per_axis"]
    hover, landing = data["route"]["hover"], data["route"]["landing"]
    route = pinned["route"]
    for i, wp in enumerate(route):
        expected = [offsets_scales[a][0][0] + offsets_scales[a][0][1] * wp["cell"][a] for a in range(3)]
        expected[2] += hover - (landing if i == len(route) - 1 else 0.0)
        close(wp["position"], expected, 1e-8)
