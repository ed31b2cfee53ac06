"""Rotations cross-check, matrices (report §1.1–1.3, §2.1.1, §2.1.2).

CasADi builds the elementary rotations symbolically and multiplies them. Against that product
we compare (1) the closed forms as the book and the report print them, typed here, over a few
thousand random angles, and (2) every matrix the Rust side pinned. W(φ, θ) is derived here from
scratch: ω× = Rᵀ Ṙ with Ṙ from CasADi's symbolic Jacobian of R, then W = ∂ω/∂Θ̇.
"""

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json

PRODUCT_TOL = 1e-12   # closed form vs product: both exact to a few ulps
PINNED_TOL = 2e-9     # pinned JSON is rounded to 1e-9
N_RANDOM = 3000

psi, theta, phi = ca.SX.sym("psi"), ca.SX.sym("theta"), ca.SX.sym("phi")


def rx(a):
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(a), -ca.sin(a)), ca.horzcat(0, ca.sin(a), ca.cos(a)))


def ry(a):
    return ca.vertcat(ca.horzcat(ca.cos(a), 0, ca.sin(a)), ca.horzcat(0, 1, 0), ca.horzcat(-ca.sin(a), 0, ca.cos(a)))


def rz(a):
    return ca.vertcat(ca.horzcat(ca.cos(a), -ca.sin(a), 0), ca.horzcat(ca.sin(a), ca.cos(a), 0), ca.horzcat(0, 0, 1))


ELEMENTARY = {"X": rx, "Y": ry, "Z": rz}


def product(sequence):
    """R = R_a(first) R_b(second) R_c(third), symbolic, as a Function of the three angles."""
    a, b, c = (ELEMENTARY[s] for s in sequence)
    return ca.Function(sequence, [psi, theta, phi], [ca.mtimes([a(psi), b(theta), c(phi)])])


ZXZ = product("ZXZ")
ZYX = product("ZYX")


def report_eq3(p, t, f):
    """Report eq. (3), typed from the report."""
    cp, sp, ct, st, cf, sf = np.cos(p), np.sin(p), np.cos(t), np.sin(t), np.cos(f), np.sin(f)
    return np.array([
        [cp * cf - sf * ct * sp, -cp * sf - sp * ct * cf, sp * st],
        [sp * cf + cp * ct * sf, -sp * sf + cp * ct * cf, -cp * st],
        [st * sf, st * cf, ct],
    ])


def zyx_closed(p, t, f):
    """The ZYX closed form of report §1.3 and of the book."""
    cp, sp, ct, st, cf, sf = np.cos(p), np.sin(p), np.cos(t), np.sin(t), np.cos(f), np.sin(f)
    return np.array([
        [cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf],
        [sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf],
        [-st, ct * sf, ct * cf],
    ])


def evaluate(f, angles):
    return np.array(f(*angles))


@pytest.fixture(scope="module")
def random_angles():
    rng = np.random.default_rng(20261213)
    return rng.uniform(-np.pi, np.pi, size=(N_RANDOM, 3))


def test_report_eq3_matches_the_product_entry_by_entry(random_angles):
    worst = np.zeros((3, 3))
    for a in random_angles:
        worst = np.maximum(worst, np.abs(report_eq3(*a) - evaluate(ZXZ, a)))
    assert worst.max() < PRODUCT_TOL, worst


def test_zyx_closed_form_matches_the_product(random_angles):
    for a in random_angles:
        assert np.abs(zyx_closed(*a) - evaluate(ZYX, a)).max() < PRODUCT_TOL


def report_eq1_z(a):
    """Report eq. (1a)/(1c), typed from the report: the passive z matrix at −a."""
    c, s = np.cos(-a), np.sin(-a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def report_eq1_x(a):
    """Report eq. (1b), typed from the report: the passive x matrix at −a."""
    c, s = np.cos(-a), np.sin(-a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


RZ = ca.Function("rz", [psi], [rz(psi)])
RX = ca.Function("rx", [psi], [rx(psi)])


def splitmix_angles(seed, n):
    """The random triples of the Rust check: SplitMix64 from `seed`, uniform in [−π, π)."""
    mask, state, out = (1 << 64) - 1, seed, []

    def next_u64():
        nonlocal state
        state = (state + 0x9E3779B97F4A7C15) & mask
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        return z ^ (z >> 31)

    for _ in range(n):
        out.append([-np.pi + 2 * np.pi * ((next_u64() >> 11) / float(1 << 53)) for _ in range(3)])
    return np.array(out)


def test_pinned_zxz_error_tables_are_rebuilt_here():
    """The pinned max errors of eq. (3) (per entry) and eq. (1a)–(1c) (per factor), recomputed
    over the same random triples from the report's formulas typed here and the CasADi product,
    not read from the Rust side."""
    pinned = snapshot_json("zxz_matrix")
    data = exercise_data("zxz_matrix.toml")
    assert pinned["random_samples"] == data["random_samples"]
    assert pinned["seed"] == data["seed"]
    triples = splitmix_angles(data["seed"], data["random_samples"])
    eq3_worst, eq1_worst = np.zeros((3, 3)), np.zeros(3)
    for p, t, f in triples:
        eq3_worst = np.maximum(eq3_worst, np.abs(report_eq3(p, t, f) - evaluate(ZXZ, (p, t, f))))
        eq1 = [
            np.abs(report_eq1_z(p) - np.array(RZ(p))).max(),
            np.abs(report_eq1_x(t) - np.array(RX(t))).max(),
            np.abs(report_eq1_z(f) - np.array(RZ(f))).max(),
        ]
        eq1_worst = np.maximum(eq1_worst, eq1)
    np.testing.assert_allclose(pinned["eq3_max_error"], eq3_worst, atol=PINNED_TOL)
    np.testing.assert_allclose(pinned["eq1_max_error"], eq1_worst, atol=PINNED_TOL)


def test_pinned_zxz_samples():
    pinned = snapshot_json("zxz_matrix")
    data = exercise_data("zxz_matrix.toml")
    assert len(pinned["samples"]) == len(data["samples_deg"])
    for s, deg in zip(pinned["samples"], data["samples_deg"]):
        angles = np.radians(deg)
        np.testing.assert_allclose(s["angles"], angles, atol=PINNED_TOL)
        np.testing.assert_allclose(s["product"], evaluate(ZXZ, angles), atol=PINNED_TOL)
        # the report's eq. (3) as the Rust side typed it, against the one typed here
        np.testing.assert_allclose(s["eq3"], report_eq3(*angles), atol=PINNED_TOL)
        # the recovered angles give the same matrix
        np.testing.assert_allclose(evaluate(ZXZ, s["recovered"]["angles"]), evaluate(ZXZ, angles), atol=1e-8)


def test_gimbal_lock_cases():
    pinned = snapshot_json("gimbal_lock")
    data = exercise_data("gimbal_lock.toml")
    t = ca.SX.sym("t")
    for case, given in zip(pinned["cases"], data["case"]):
        seq = given["sequence"]
        f = product(seq)
        angles = np.radians(given["angles_deg"])
        m = evaluate(f, angles)
        np.testing.assert_allclose(case["matrix"], m, atol=PINNED_TOL)
        np.testing.assert_allclose(evaluate(f, case["inverse"]["angles"]), m, atol=1e-8)
        lock = case["inverse"]["lock"]
        assert lock is not None, f"{seq} {given['angles_deg']} is at gimbal lock"
        sigma = lock["sign"]
        # Along ψ + t, φ − σ t the matrix is constant: its symbolic t-derivative vanishes there,
        # and along the other combination it does not.
        for s, should_vanish in [(sigma, True), (-sigma, False)]:
            path = f(angles[0] + t, angles[1], angles[2] - s * t)
            slope = np.array(ca.Function("d", [t], [ca.jacobian(ca.vec(path), t)])(0.0))
            assert (np.abs(slope).max() < 1e-12) == should_vanish, (seq, s, slope)
        # The combination is ψ + σφ, wrapped.
        combo = angles[0] + sigma * angles[2]
        assert np.cos(lock["combination"] - combo) == pytest.approx(1.0, abs=1e-12)


def test_report_eq5_is_wrong_and_the_derived_form_is_right(random_angles):
    """ZXZ at θ = π: the product is Rz(ψ − φ) Rx(π); the report's eq. (5) flips the upper block."""
    for p, _, f in random_angles[:500]:
        m = evaluate(ZXZ, [p, np.pi, f])
        d = p - f
        ours = np.array([[np.cos(d), np.sin(d), 0], [np.sin(d), -np.cos(d), 0], [0, 0, -1]])
        report = np.array([[-np.cos(d), -np.sin(d), 0], [-np.sin(d), np.cos(d), 0], [0, 0, -1]])
        assert np.abs(ours - m).max() < PRODUCT_TOL
        assert np.abs(report - m).max() == pytest.approx(2 * max(abs(np.cos(d)), abs(np.sin(d))), abs=1e-12)


# ---- W(φ, θ) derived here ----

def derived_w():
    """ω_B = vee(Rᵀ Ṙ) with Ṙ = Σ ∂R/∂Θ_i Θ̇_i, then W = ∂ω_B/∂Θ̇ (columns φ̇, θ̇, ψ̇)."""
    rates = ca.SX.sym("rates", 3)  # (φ̇, θ̇, ψ̇)
    r = ca.mtimes([rz(psi), ry(theta), rx(phi)])
    attitude = ca.vertcat(phi, theta, psi)
    r_dot = ca.reshape(ca.mtimes(ca.jacobian(ca.vec(r), attitude), rates), 3, 3)
    omega_hat = ca.mtimes(r.T, r_dot)
    omega = ca.vertcat(omega_hat[2, 1], omega_hat[0, 2], omega_hat[1, 0])
    return ca.Function("W", [phi, theta, psi], [ca.jacobian(omega, rates)])


def report_w(f, t):
    return np.array([[1, 0, -np.sin(t)], [0, np.cos(f), np.cos(t) * np.sin(f)], [0, -np.sin(f), np.cos(t) * np.cos(f)]])


def test_w_derived_matches_report_and_pinned(random_angles):
    w = derived_w()
    for p, t, f in random_angles:
        derived = np.array(w(f, t, p))
        assert np.abs(derived - report_w(f, t)).max() < PRODUCT_TOL
    pinned = snapshot_json("euler_rates")
    data = exercise_data("euler_rates.toml")
    for att, deg in zip(pinned["attitudes"], data["attitudes_deg"]):
        f, t, p = np.radians(deg)
        derived = np.array(w(f, t, p))
        np.testing.assert_allclose(att["w"], derived, atol=PINNED_TOL)
        np.testing.assert_allclose(att["matrix"], evaluate(ZYX, [p, t, f]), atol=PINNED_TOL)
        assert att["det_w"] == pytest.approx(np.linalg.det(derived), abs=PINNED_TOL)
        if abs(np.cos(t)) > 1e-9:
            np.testing.assert_allclose(att["w_inverse"], np.linalg.inv(derived), atol=PINNED_TOL)
        else:
            assert att["w_inverse"] is None
            assert np.linalg.matrix_rank(derived, tol=1e-9) == 2


def test_rate_sweep():
    pinned = snapshot_json("euler_rates")
    w = derived_w()
    data = exercise_data("euler_rates.toml")
    omega = np.array(data["body_rate"], dtype=float)
    assert len(pinned["sweep"]) == len(data["pitch_sweep_deg"])
    for point, deg in zip(pinned["sweep"], data["pitch_sweep_deg"]):
        # θ from the data file: the pinned θ is rounded, and near 90° the rates are steep in θ
        t = np.radians(deg)
        assert point["theta"] == pytest.approx(t, abs=PINNED_TOL)
        if abs(np.cos(t)) < 1e-9:
            assert point["euler_rates"] is None
            continue
        rates = np.linalg.solve(np.array(w(0.0, t, 0.0)), omega)
        # rates grow like 1/cos θ: compare relative to their size
        np.testing.assert_allclose(point["euler_rates"], rates, rtol=1e-9, atol=PINNED_TOL)
