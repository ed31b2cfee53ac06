"""Rotations cross-check, quaternions and operation counts (report §1.4–1.6, §2.2.1).

The Hamilton product, quaternion → matrix and the rotation formulas are written here with
CasADi SX symbols. Operation counts are read off CasADi's own instruction list of each
symbolic expression (OP_MUL, OP_ADD/OP_SUB, OP_DIV, OP_SQRT), not taken from the Rust side.
"""

from collections import Counter

import casadi as ca
import numpy as np
import pytest

from pinned import exercise_data, snapshot_json

PINNED_TOL = 2e-9   # pinned JSON is rounded to 1e-9
ANGLE_TOL = 1e-7    # orientation errors in radians, after rounding of the inputs


def hamilton(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ]


def conj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def quat_matrix(q):
    """R(q) of a unit quaternion, from q (0, v) q* applied to the three basis vectors."""
    cols = []
    for e in np.eye(3):
        r = hamilton(hamilton(q, [0.0, *e]), conj(q))
        cols.append(r[1:])
    return np.array(cols, dtype=float).T


def q_of(d):
    return [d["w"], d["x"], d["y"], d["z"]]


def orientation_angle(qa, qb):
    """Angle of the rotation between two unit quaternions, robust at 0 and π."""
    r = hamilton(conj(qa), qb)
    return 2 * np.arctan2(np.linalg.norm(r[1:]), abs(r[0]))


def axis_quaternion(axis, a):
    v = [0.0, 0.0, 0.0]
    v[axis] = np.sin(a / 2)
    return [np.cos(a / 2), *v]


# ---- §1.4 ----

def test_vector_to_vector():
    pinned = snapshot_json("vector_to_vector")
    data = exercise_data("vector_to_vector.toml")
    for p, given in zip(pinned["pairs"], data["pair"]):
        v, w = np.array(given["v"], float), np.array(given["w"], float)
        q = q_of(p["q"])
        assert np.linalg.norm(q) == pytest.approx(1.0, abs=PINNED_TOL)
        np.testing.assert_allclose(quat_matrix(q) @ v, w, atol=5 * PINNED_TOL)
        # shortest arc: the angle is acos(v·w)
        assert p["angle"] == pytest.approx(np.arccos(np.clip(v @ w, -1, 1)), abs=1e-8)
        # the report's (cos θ/2, (v × w) sin θ/2) has norm² = cos²(θ/2) + |v × w|² sin²(θ/2)
        t = np.arccos(np.clip(v @ w, -1, 1))
        expect = np.sqrt(np.cos(t / 2) ** 2 + np.linalg.norm(np.cross(v, w)) ** 2 * np.sin(t / 2) ** 2)
        assert p["report_norm"] == pytest.approx(expect, abs=PINNED_TOL)
        # the report's quaternion itself, and how far its normalised form turns v from w
        r = np.array([np.cos(t / 2), *(np.cross(v, w) * np.sin(t / 2))])
        np.testing.assert_allclose(q_of(p["report_q"]), r, atol=PINNED_TOL)
        if np.linalg.norm(r) < 1e-12:
            assert p["report_miss"] is None  # the zero quaternion: nothing to normalise
        else:
            turned = quat_matrix(list(r / np.linalg.norm(r))) @ v
            assert p["report_miss"] == pytest.approx(np.arccos(np.clip(turned @ w, -1, 1)), abs=ANGLE_TOL)
        if p["case"] == "Antiparallel":
            assert p["report_norm"] == pytest.approx(0.0, abs=PINNED_TOL)
            assert np.dot(q[1:], v) == pytest.approx(0.0, abs=PINNED_TOL)


# ---- §1.5 ----

def test_half_turns_and_their_product():
    pinned = snapshot_json("quaternion_compose")
    data = exercise_data("quaternion_compose.toml")
    r1, r2 = np.array(data["q1_matrix"], float), np.array(data["q2_matrix"], float)
    q1, q2 = q_of(pinned["q1"]["q"]), q_of(pinned["q2"]["q"])
    np.testing.assert_allclose(quat_matrix(q1), r1, atol=PINNED_TOL)
    np.testing.assert_allclose(quat_matrix(q2), r2, atol=PINNED_TOL)
    # symbolic Hamilton product, evaluated at the pinned factors
    a, b = ca.SX.sym("a", 4), ca.SX.sym("b", 4)
    prod = ca.Function("prod", [a, b], [ca.vertcat(*hamilton([a[i] for i in range(4)], [b[i] for i in range(4)]))])
    q = np.array(prod(q1, q2)).ravel()
    np.testing.assert_allclose(q_of(pinned["product"]), q, atol=PINNED_TOL)
    np.testing.assert_allclose(quat_matrix(q), r1 @ r2, atol=PINNED_TOL)
    # angle and axis: Rodrigues' formula with them gives R1 R2
    aa = pinned["axis_angle"]
    n, t = np.array(aa["axis"]), aa["angle"]
    k = np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])
    rodrigues = np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k
    np.testing.assert_allclose(rodrigues, r1 @ r2, atol=PINNED_TOL)
    assert t == pytest.approx(np.pi, abs=PINNED_TOL)
    np.testing.assert_allclose(q_of(pinned["reversed"]), np.array(prod(q2, q1)).ravel(), atol=PINNED_TOL)


# ---- §2.2.1 ----

def test_euler_quaternion_by_hamilton_products():
    pinned = snapshot_json("euler_quaternion")
    data = exercise_data("euler_quaternion.toml")
    phi, theta, psi = ca.SX.sym("phi"), ca.SX.sym("theta"), ca.SX.sym("psi")
    sym = lambda axis, a: [ca.cos(a / 2)] + [ca.sin(a / 2) if i == axis else 0 for i in range(3)]
    q_sym = hamilton(hamilton(sym(2, psi), sym(1, theta)), sym(0, phi))
    q_fun = ca.Function("q", [phi, theta, psi], [ca.vertcat(*q_sym)])
    for a, deg in zip(pinned["attitudes"], data["attitudes_deg"]):
        f, t, p = np.radians(deg)
        q = np.array(q_fun(f, t, p)).ravel()
        ours = q_of(a["q"])
        assert min(np.abs(ours - q).max(), np.abs(ours + q).max()) < PINNED_TOL
        # the report's sum, normalised, and how far it is from the right orientation
        h = np.array([f, t, p]) / 2
        s = np.array([np.cos(h).sum(), *np.sin(h)])
        s /= np.linalg.norm(s)
        np.testing.assert_allclose(q_of(a["summed"]), s, atol=PINNED_TOL)
        assert a["summed_error"] == pytest.approx(orientation_angle(list(q), list(s)), abs=ANGLE_TOL)
        wrong = hamilton(hamilton(axis_quaternion(0, f), axis_quaternion(1, t)), axis_quaternion(2, p))
        assert a["wrong_order_error"] == pytest.approx(orientation_angle(list(q), wrong), abs=ANGLE_TOL)


# ---- §1.6 ----

def count(expr_inputs, outputs):
    f = ca.Function("f", expr_inputs, outputs)
    c = Counter(f.instruction_id(k) for k in range(f.n_instructions()))
    return {
        # CasADi stores 2·x (OP_TWICE) and x·x (OP_SQ) as instructions of their own
        "multiplications": c[ca.OP_MUL] + c[ca.OP_TWICE] + c[ca.OP_SQ],
        "additions": c[ca.OP_ADD] + c[ca.OP_SUB],
        # 1/x is an instruction of its own too (OP_INV): a division
        "divisions": c[ca.OP_DIV] + c[ca.OP_INV],
        "square_roots": c[ca.OP_SQRT],
    }


def plus(*counts):
    """The operations of steps done one after the other."""
    return {k: sum(c[k] for c in counts) for k in counts[0]}


def test_op_counts_match_casadi_instruction_counts():
    """Each count is CasADi's own, of an expression built here; none is corrected afterwards.
    Where CasADi would rewrite the computation (drop an output nobody asks for, turn c·(1/s) into
    c/s), the expression asks for every output, or is counted step by step, as the code does it."""
    pinned = {r["operation"]: r["measured"] for r in snapshot_json("op_counts")["rows"]}
    a, b = ca.SX.sym("A", 3, 3), ca.SX.sym("B", 3, 3)
    v = ca.SX.sym("v", 3)
    q, p = ca.SX.sym("q", 4), ca.SX.sym("p", 4)
    s = ca.SX.sym("s")  # a number computed by an earlier step
    ql, pl, vl = [q[i] for i in range(4)], [p[i] for i in range(4)], [v[i] for i in range(3)]

    def two_cross(q, v):
        u = ca.vertcat(q[1], q[2], q[3])
        t = 2 * ca.cross(u, v)
        return v + q[0] * t + ca.cross(u, t)

    def to_matrix(q):
        # each of the nine products once (SX does not merge repeated products by itself)
        w, x, y, z = q
        xx, yy, zz, xy, xz, yz, wx, wy, wz = x * x, y * y, z * z, x * y, x * z, y * z, w * x, w * y, w * z
        return [
            1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy),
            2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx),
            2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy),
        ]

    n2 = ql[0] * ql[0] + ql[1] * ql[1] + ql[2] * ql[2] + ql[3] * ql[3]
    expected = {
        "compose two matrices  A B": count([a, b], [ca.mtimes(a, b)]),
        "compose two quaternions  p ⊗ q": count([p, q], [ca.vertcat(*hamilton(pl, ql))]),
        "rotate v by a matrix  R v": count([a, v], [ca.mtimes(a, v)]),
        # v as a general quaternion p: two full products, all four parts of each computed
        # (ask for the scalar part too, or CasADi drops the work that only it needs)
        "rotate v: q v q*, two full products": count([q, p], [ca.vertcat(*hamilton(hamilton(ql, pl), conj(ql)))]),
        # v as (0, v): CasADi drops the products with the zero itself
        "rotate v: q v q*, zeros skipped": count([q, v], [ca.vertcat(*hamilton(hamilton(ql, [0] + vl), conj(ql))[1:])]),
        "rotate v: v + w t + u × t": count([q, v], [two_cross(q, v)]),
        # two steps: s = 1/|q| once, then the four products q_i · s
        "normalise  q / |q|": plus(count([q], [1 / ca.sqrt(n2)]), count([q, s], [ca.vertcat(*[c * s for c in ql])])),
        "quaternion → matrix": count([q], [ca.vertcat(*to_matrix(ql))]),
    }
    for name, want in expected.items():
        got = {k: pinned[name][k] for k in want}
        assert got == want, name
