//! Answer key for the Rotations chapter (report Part I, §2.1.1, §2.1.2, §2.2.1).

mod common;
use common::{assert_bad_input, pin_json, pin_text, prop_below};

use approx::assert_abs_diff_eq;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use uas::cli::bundled_data;
use uas::rotation::euler::{elementary, euler_rate_matrix, euler_rate_matrix_inverse, zyx_matrix};
use uas::rotation::exercises::*;
use uas::rotation::kernels;
use uas::rotation::quaternion::{VectorPairCase, quaternion_between};
use uas::rotation::{
    Axis, AxisAngle, AxisAngleCase, EulerSequence, Quat, RotationError, TraceFormula, orientation_distance,
    require_rotation,
};

fn d(a: f64) -> f64 {
    a.to_radians()
}

// ---------------- pinned answers ----------------

#[test]
fn zxz_matrix_is_pinned() {
    let r = ZxzProblem::load(bundled_data("zxz_matrix.toml")).unwrap().solve().unwrap();
    pin_text!("zxz_matrix", r.to_string());
    pin_json!("zxz_matrix", r);
}

#[test]
fn gimbal_lock_is_pinned() {
    let r = GimbalProblem::load(bundled_data("gimbal_lock.toml")).unwrap().solve().unwrap();
    pin_text!("gimbal_lock", r.to_string());
    pin_json!("gimbal_lock", r);
}

#[test]
fn vector_to_vector_is_pinned() {
    let r = VectorPairProblem::load(bundled_data("vector_to_vector.toml")).unwrap().solve().unwrap();
    pin_text!("vector_to_vector", r.to_string());
    pin_json!("vector_to_vector", r);
}

#[test]
fn quaternion_compose_is_pinned() {
    let r = ComposeProblem::load(bundled_data("quaternion_compose.toml")).unwrap().solve().unwrap();
    pin_text!("quaternion_compose", r.to_string());
    pin_json!("quaternion_compose", r);
}

#[test]
fn op_counts_are_pinned() {
    let r = op_counts();
    pin_text!("op_counts", r.to_string());
    pin_json!("op_counts", r);
}

#[test]
fn euler_rates_are_pinned() {
    let r = EulerRatesProblem::load(bundled_data("euler_rates.toml")).unwrap().solve().unwrap();
    pin_text!("euler_rates", r.to_string());
    pin_json!("euler_rates", r);
}

#[test]
fn euler_quaternion_is_pinned() {
    let r = EulerQuaternionProblem::load(bundled_data("euler_quaternion.toml")).unwrap().solve().unwrap();
    pin_text!("euler_quaternion", r.to_string());
    pin_json!("euler_quaternion", r);
}

// ---------------- real values ----------------

/// §1.1: the product against nalgebra's own rotations, and the report's eq. (3) holds.
#[test]
fn zxz_product_matches_nalgebra_and_eq3() {
    let mut rng = SplitMix(7);
    for _ in 0..500 {
        let [psi, theta, phi] = rng.angles();
        let ours = EulerSequence::ZXZ.matrix([psi, theta, phi]).unwrap();
        let na = Rotation3::from_axis_angle(&Vector3::z_axis(), psi)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), theta)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), phi);
        assert!((ours - na.matrix()).abs().max() < 1e-14);
        assert!((ours - uas::rotation::report::eq3(psi, theta, phi)).abs().max() < 1e-14);
    }
    let check = zxz_check(&[], 2000, 1).unwrap();
    assert!(check.eq3_max_error.iter().flatten().all(|&e| e < 1e-14));
    assert!(check.eq1_max_error.iter().all(|&e| e < 1e-14));
}

/// ZYX against nalgebra's from_euler_angles (roll, pitch, yaw) = Rz(yaw) Ry(pitch) Rx(roll).
#[test]
fn zyx_matches_nalgebra() {
    let mut rng = SplitMix(8);
    for _ in 0..500 {
        let [a, b, c] = rng.angles();
        let ours = zyx_matrix(a, b, c).unwrap();
        let na = Rotation3::from_euler_angles(a, b, c);
        assert!((ours - na.matrix()).abs().max() < 1e-14);
    }
}

/// §1.2: ZXZ at θ = 0 is Rz(ψ + φ); at θ = π it is Rz(ψ − φ) Rx(π), not the report's eq. (5).
#[test]
fn zxz_collapses_as_derived() {
    let (psi, phi) = (d(40.0), d(20.0));
    let m = EulerSequence::ZXZ.matrix([psi, 0.0, phi]).unwrap();
    assert!((m - elementary(Axis::Z, psi + phi)).abs().max() < 1e-15);
    let m = EulerSequence::ZXZ.matrix([psi, PI, phi]).unwrap();
    let expect = Matrix3::new(
        (psi - phi).cos(),
        (psi - phi).sin(),
        0.0,
        (psi - phi).sin(),
        -(psi - phi).cos(),
        0.0,
        0.0,
        0.0,
        -1.0,
    );
    assert!((m - expect).abs().max() < 1e-15);
    let eq5 = uas::rotation::report::eq5(psi, phi);
    // The report's eq. (5) negates the whole upper-left block: off by 2 cos(ψ − φ) in R11.
    assert_abs_diff_eq!((eq5 - m).abs().max(), 2.0 * (psi - phi).cos(), epsilon = 1e-12);
    // Every such matrix is a half turn about the horizontal axis at (ψ − φ)/2.
    let aa = AxisAngle::from_matrix(&m).unwrap();
    assert_eq!(aa.case, AxisAngleCase::HalfTurn);
    assert_abs_diff_eq!(aa.angle, PI, epsilon = 1e-12);
    let n = aa.axis.unwrap();
    let h = 0.5 * (psi - phi);
    assert_abs_diff_eq!((n[0] * h.cos() + n[1] * h.sin()).abs(), 1.0, epsilon = 1e-12);
}

/// §1.2/§1.3: the inverse at lock returns γ = 0 and the combination, and it round-trips.
#[test]
fn inverse_reports_the_lock_and_the_combination() {
    let cases = [
        (EulerSequence::ZXZ, [d(40.0), 0.0, d(20.0)], 1.0, d(60.0)),
        (EulerSequence::ZXZ, [d(40.0), PI, d(20.0)], -1.0, d(20.0)),
        (EulerSequence::ZYX, [d(40.0), FRAC_PI_2, d(20.0)], -1.0, d(20.0)),
        (EulerSequence::ZYX, [d(50.0), -FRAC_PI_2, d(40.0)], 1.0, d(90.0)),
        (EulerSequence::ZXY, [d(50.0), FRAC_PI_2, d(40.0)], 1.0, d(90.0)),
    ];
    for (seq, angles, sign, combination) in cases {
        let m = seq.matrix(angles).unwrap();
        let e = seq.angles(&m).unwrap();
        let lock = e.lock.as_ref().unwrap_or_else(|| panic!("{seq} {angles:?} should be locked"));
        assert_eq!(lock.sign, sign, "{seq}");
        assert_abs_diff_eq!(lock.combination, combination, epsilon = 1e-9);
        assert_eq!(e.angles[2], 0.0);
        assert!(orientation_distance(&m, &seq.matrix(e.angles).unwrap()) < 1e-12);
    }
}

/// §1.2 axis–angle at lock: the angle is |ψ + φ| wrapped, the axis −z when ψ + φ < 0, and the
/// trace formula has no axis at a half turn while the robust inverse does.
#[test]
fn axis_angle_at_zxz_lock() {
    let m = EulerSequence::ZXZ.matrix([d(-20.0), 0.0, d(-40.0)]).unwrap();
    let aa = AxisAngle::from_matrix(&m).unwrap();
    assert_abs_diff_eq!(aa.angle, d(60.0), epsilon = 1e-12);
    assert_abs_diff_eq!(aa.axis.unwrap()[2], -1.0, epsilon = 1e-12);
    let half = EulerSequence::ZXZ.matrix([d(100.0), 0.0, d(80.0)]).unwrap();
    assert_eq!(TraceFormula::of(&half).unwrap().axis, None);
    let aa = AxisAngle::from_matrix(&half).unwrap();
    assert_eq!(aa.case, AxisAngleCase::HalfTurn);
    assert_abs_diff_eq!(aa.axis.unwrap()[2].abs(), 1.0, epsilon = 1e-12);
    let ident = EulerSequence::ZXZ.matrix([d(30.0), 0.0, d(-30.0)]).unwrap();
    assert_eq!(AxisAngle::from_matrix(&ident).unwrap().case, AxisAngleCase::Identity);
    assert_eq!(TraceFormula::of(&ident).unwrap().axis, None);
}

/// §1.4: the shortest-arc quaternion, also parallel and antiparallel.
#[test]
fn vector_to_vector_cases() {
    let (v, w) = (Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.6, 0.0, 0.8));
    let (q, case) = quaternion_between(&v, &w).unwrap();
    assert_eq!(case, VectorPairCase::General);
    assert_abs_diff_eq!(q.angle(), 0.8f64.acos(), epsilon = 1e-12);
    assert!((q.rotate(&v) - w).norm() < 1e-14);
    let na = UnitQuaternion::rotation_between(&v, &w).unwrap();
    assert!(orientation_distance(&q.to_matrix(), na.to_rotation_matrix().matrix()) < 1e-12);
    let (q, case) = quaternion_between(&v, &v).unwrap();
    assert_eq!((q, case), (Quat::IDENTITY, VectorPairCase::Parallel));
    let u = Vector3::new(0.6, 0.8, 0.0);
    let (q, case) = quaternion_between(&u, &-u).unwrap();
    assert_eq!(case, VectorPairCase::Antiparallel);
    assert!((q.rotate(&u) + u).norm() < 1e-14);
    assert_abs_diff_eq!(q.angle(), PI, epsilon = 1e-12);
    // The report's formula is not a unit quaternion unless v ⟂ w.
    let r = uas::rotation::report::vector_pair_quaternion(&v, &w);
    assert!((r.norm() - 1.0).abs() > 0.03);
    // At w = −v it is the zero quaternion (up to rounding): no rotation, so no miss angle, and
    // the general pair misses w by the closed-form angle acos(0.8) − 2 atan(sin(θ/2)·0.6 / cos(θ/2)).
    let anti = uas::rotation::exercises::vector_pair(&u, &-u).unwrap();
    assert!(anti.report_norm < 1e-12);
    assert_eq!(anti.report_miss, None);
    let general = uas::rotation::exercises::vector_pair(&v, &w).unwrap();
    let half = 0.5 * 0.8f64.acos();
    let turned = 2.0 * (0.6 * half.sin()).atan2(half.cos());
    assert_abs_diff_eq!(general.report_miss.unwrap(), 0.8f64.acos() - turned, epsilon = 1e-12);
}

/// §1.5: 180° about x and z from their matrices; q1 ⊗ q2 = −j, a half turn about y.
#[test]
fn half_turns_compose_to_a_half_turn_about_y() {
    let r1 = elementary(Axis::X, PI);
    let r2 = elementary(Axis::Z, PI);
    let report = compose(&r1, &r2).unwrap();
    assert_abs_diff_eq!(report.q1.q.x, 1.0, epsilon = 1e-15);
    assert_abs_diff_eq!(report.q2.q.z, 1.0, epsilon = 1e-15);
    let p = report.product;
    assert_abs_diff_eq!(p.y, -1.0, epsilon = 1e-15);
    assert!(p.w.abs() + p.x.abs() + p.z.abs() < 1e-15);
    assert_abs_diff_eq!(report.axis_angle.angle, PI, epsilon = 1e-15);
    assert!((report.product.to_matrix() - elementary(Axis::Y, PI)).abs().max() < 1e-15);
    assert!(report.q1.trace_route.is_none());
    // nalgebra agrees on the orientation.
    let na = UnitQuaternion::from_matrix(&r1) * UnitQuaternion::from_matrix(&r2);
    assert!(orientation_distance(&p.to_matrix(), na.to_rotation_matrix().matrix()) < 1e-9);
}

/// §1.6: the measured counts.
#[test]
fn measured_op_counts() {
    let t = op_counts();
    let get = |i: usize| (t.rows[i].measured.multiplications, t.rows[i].measured.additions);
    assert_eq!(get(0), (27, 18));
    assert_eq!(get(1), (16, 12));
    assert_eq!(get(2), (9, 6));
    assert_eq!(get(3), (32, 24));
    assert_eq!(get(4), (24, 17));
    assert_eq!(get(5), (18, 12));
    assert_eq!(get(6), (8, 3));
    assert_eq!((t.rows[6].measured.divisions, t.rows[6].measured.square_roots), (1, 1));
}

/// The counted kernels compute the same rotation every way.
#[test]
fn all_rotation_kernels_agree() {
    let mut rng = SplitMix(11);
    for _ in 0..200 {
        let [a, b, c] = rng.angles();
        let q = zyx_quaternion(a, b, c).unwrap();
        let m = uas::rotation::to_rows(&q.to_matrix());
        let v = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let by_m = kernels::mat_vec(&m, &v);
        for r in [
            kernels::rotate_sandwich(&q, &v),
            kernels::rotate_sandwich_sparse(&q, &v),
            kernels::rotate_two_cross(&q, &v),
        ] {
            for i in 0..3 {
                assert_abs_diff_eq!(r[i], by_m[i], epsilon = 1e-13);
            }
        }
    }
}

/// §2.1.2: W and its inverse; det W = cos θ; singular at θ = 90°.
#[test]
fn w_and_inverse() {
    let (phi, theta) = (d(10.0), d(20.0));
    let w = euler_rate_matrix(phi, theta).unwrap();
    assert!((w - uas::rotation::report::w(phi, theta)).abs().max() < 1e-15);
    assert_abs_diff_eq!(w.determinant(), theta.cos(), epsilon = 1e-14);
    let wi = euler_rate_matrix_inverse(phi, theta).unwrap();
    assert!((w * wi - Matrix3::identity()).abs().max() < 1e-14);
    assert!(matches!(euler_rate_matrix_inverse(phi, FRAC_PI_2), Err(RotationError::SingularRates { .. })));
}

/// §2.2.1: the Hamilton product equals nalgebra's from_euler_angles; the sum does not.
#[test]
fn euler_quaternion_matches_nalgebra() {
    let (phi, theta, psi) = (d(10.0), d(20.0), d(30.0));
    let q = zyx_quaternion(phi, theta, psi).unwrap();
    let na = UnitQuaternion::from_euler_angles(phi, theta, psi);
    assert!(orientation_distance(&q.to_matrix(), na.to_rotation_matrix().matrix()) < 1e-12);
    let e = euler_quaternion([d(90.0), 0.0, 0.0]).unwrap();
    // Roll 90° alone: the sum gives 2 atan(sin 45° / (cos 45° + 2)) ≈ 29.3°, 60.7° short.
    let got = 2.0 * (d(45.0).sin() / (d(45.0).cos() + 2.0)).atan();
    assert_abs_diff_eq!(e.summed_error, d(90.0) - got, epsilon = 1e-12);
}

// ---------------- properties ----------------

fn angle() -> impl Strategy<Value = f64> {
    -PI..PI
}

proptest! {
    #![proptest_config(common::property_config(256))]
    #[test]
    fn euler_round_trip_is_the_same_orientation(a in angle(), b in angle(), c in angle(), which in 0usize..3) {
        let seq = [EulerSequence::ZXZ, EulerSequence::ZYX, EulerSequence::ZXY][which];
        let m = seq.matrix([a, b, c]).unwrap();
        prop_below!((m.transpose() * m - Matrix3::identity()).abs().max(), 1e-14);
        prop_below!((m.determinant() - 1.0).abs(), 1e-14);
        let e = seq.angles(&m).unwrap();
        prop_below!(orientation_distance(&m, &seq.matrix(e.angles).unwrap()), 1e-9);
    }

    /// At and near every singularity: β at the lock plus a tiny offset, or exactly at it.
    #[test]
    fn round_trip_at_and_near_locks(a in angle(), c in angle(), which in 0usize..4, offset in prop_oneof![Just(0.0), -1e-7..1e-7f64]) {
        let (seq, beta) = [
            (EulerSequence::ZXZ, 0.0),
            (EulerSequence::ZXZ, PI),
            (EulerSequence::ZYX, FRAC_PI_2),
            (EulerSequence::ZYX, -FRAC_PI_2),
        ][which];
        let m = seq.matrix([a, beta + offset, c]).unwrap();
        let e = seq.angles(&m).unwrap();
        prop_below!(orientation_distance(&m, &seq.matrix(e.angles).unwrap()), 1e-8);
    }

    #[test]
    fn matrix_quaternion_axis_angle_round_trips(a in angle(), b in angle(), c in angle()) {
        let m = zyx_matrix(a, b, c).unwrap();
        let q = Quat::from_matrix(&m).unwrap();
        prop_below!(orientation_distance(&m, &q.to_matrix()), 1e-12);
        let aa = AxisAngle::from_matrix(&m).unwrap();
        if let Some(n) = aa.axis {
            let back = Quat::from_axis_angle(&Vector3::from(n), aa.angle).unwrap();
            prop_below!(orientation_distance(&m, &back.to_matrix()), 1e-9);
        }
        let na = UnitQuaternion::from_matrix(&m);
        prop_below!(orientation_distance(&m, na.to_rotation_matrix().matrix()), 1e-9);
    }

    /// Half turns (trace −1) and near-identities: the robust conversion still round-trips.
    #[test]
    fn quaternion_from_matrix_at_half_turns(x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64, angle in prop_oneof![Just(PI), Just(0.0), Just(1e-9), PI - 1e-9..PI]) {
        let n = Vector3::new(x, y, z);
        prop_assume!(n.norm() > 1e-3);
        let n = n.normalize();
        let m = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(n), angle).into_inner();
        let q = Quat::from_matrix(&m).unwrap();
        prop_below!(orientation_distance(&m, &q.to_matrix()), 1e-9);
        prop_below!((q.norm() - 1.0).abs(), 1e-14);
    }

    #[test]
    fn vector_to_vector_turns_v_onto_w(a in angle(), b in -1.0..1.0f64, c in angle(), e in -1.0..1.0f64, flip in any::<bool>()) {
        let v = Vector3::new(b.acos().sin() * a.cos(), b.acos().sin() * a.sin(), b);
        let w = if flip { -v } else { Vector3::new(e.acos().sin() * c.cos(), e.acos().sin() * c.sin(), e) };
        let (q, _) = quaternion_between(&v, &w).unwrap();
        prop_below!((q.rotate(&v) - w).norm(), 1e-9);
        prop_below!((q.norm() - 1.0).abs(), 1e-14);
    }

    #[test]
    fn w_inverse_inverts(phi in angle(), theta in -1.5..1.5f64) {
        let w = euler_rate_matrix(phi, theta).unwrap();
        let wi = euler_rate_matrix_inverse(phi, theta).unwrap();
        prop_below!((w * wi - Matrix3::identity()).abs().max(), 1e-12);
    }
}

// ---------------- bad input ----------------

#[test]
fn library_rejects_bad_input() {
    let bad = Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert!(matches!(require_rotation(&bad), Err(RotationError::NotOrthonormal { .. })));
    assert!(matches!(Quat::from_matrix(&bad), Err(RotationError::NotOrthonormal { .. })));
    assert!(matches!(EulerSequence::ZYX.angles(&bad), Err(RotationError::NotOrthonormal { .. })));
    let mirror = Matrix3::new(-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert!(matches!(AxisAngle::from_matrix(&mirror), Err(RotationError::Reflection { .. })));
    let nan = Matrix3::new(f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert!(matches!(TraceFormula::of(&nan), Err(RotationError::NotFinite { .. })));
    let zero = Vector3::zeros();
    let e = Vector3::x();
    assert!(matches!(quaternion_between(&zero, &e), Err(RotationError::NotUnit { .. })));
    assert!(matches!(quaternion_between(&e, &(2.0 * e)), Err(RotationError::NotUnit { .. })));
    assert!(matches!(
        quaternion_between(&Vector3::new(f64::NAN, 0.0, 0.0), &e),
        Err(RotationError::NotFinite { .. })
    ));
    let err = EulerSequence::ZXZ.matrix([0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(err.to_string().contains("θ"), "{err}");
    assert!(matches!(zyx_quaternion(f64::INFINITY, 0.0, 0.0), Err(RotationError::NotFinite { .. })));
    assert!(matches!(Quat::new_normalised(0.0, 0.0, 0.0, 0.0), Err(RotationError::ZeroQuaternion)));
    assert!(matches!(EulerSequence::parse("ZZX"), Err(RotationError::BadSequence(_))));
    assert_eq!(EulerSequence::parse("zxz").unwrap(), EulerSequence::ZXZ);
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

// The bad-data tests edit files of their own, not the bundled ones: an instructor who changes
// examples/data/ changes the answers, never what these tests break.
const ZXZ_GOOD: &str = "samples_deg = [\n  [30.0, 45.0, 60.0],\n]\nrandom_samples = 10\nseed = 1\n";
const GIMBAL_GOOD: &str = "[[case]]\nsequence = \"ZXZ\"\nangles_deg = [40.0, 0.0, 20.0]\n";
const PAIR_GOOD: &str = "[[pair]]\nv = [1.0, 0.0, 0.0]\nw = [0.0, 1.0, 0.0]\n";
const COMPOSE_GOOD: &str = "q1_matrix = [\n  [1.0, 0.0, 0.0],\n  [0.0, -1.0, 0.0],\n  [0.0, 0.0, -1.0],\n]\n\
                            q2_matrix = [\n  [-1.0, 0.0, 0.0],\n  [0.0, -1.0, 0.0],\n  [0.0, 0.0, 1.0],\n]\n";
const RATES_GOOD: &str =
    "attitudes_deg = [\n  [10.0, 20.0, 30.0],\n]\nbody_rate = [0.0, 0.0, 1.0]\npitch_sweep_deg = [0.0, 30.0]\n";
const EULER_QUATERNION_GOOD: &str = "attitudes_deg = [\n  [90.0, 0.0, 0.0],\n]\nsweep_deg = [-180.0, 180.0, 2.0]\n";

/// Each good file above is a valid input (so that each bad one fails for its one edit).
#[test]
fn the_bad_data_tests_start_from_valid_files() {
    for (example, text) in [
        ("zxz_matrix", ZXZ_GOOD),
        ("gimbal_lock", GIMBAL_GOOD),
        ("vector_to_vector", PAIR_GOOD),
        ("quaternion_compose", COMPOSE_GOOD),
        ("euler_rates", RATES_GOOD),
        ("euler_quaternion", EULER_QUATERNION_GOOD),
    ] {
        let dir = common::scratch_dir(&format!("good_{example}"));
        let path = dir.join("good.toml");
        std::fs::write(&path, text).unwrap();
        let args = ["--data", path.to_str().unwrap(), "--figures", dir.to_str().unwrap()];
        let out = common::run_example(example, &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{example} on its good file:\n{stderr}");
    }
}

#[test]
fn zxz_matrix_rejects_bad_data() {
    let good = ZXZ_GOOD;
    let text = good.replace("[30.0, 45.0, 60.0]", "[30.0, nan, 60.0]");
    let line = line_of(&text, "nan");
    assert_bad_input(
        "zxz_matrix",
        "nan.toml",
        &text,
        &[&format!("nan.toml:{line}: field `samples_deg[0]`"), "finite"],
    );
    assert_bad_input(
        "zxz_matrix",
        "two.toml",
        &good.replace("[30.0, 45.0, 60.0]", "[30.0, 45.0]"),
        &["three angles"],
    );
}

#[test]
fn gimbal_lock_rejects_bad_data() {
    let good = GIMBAL_GOOD;
    let text = good.replacen("sequence = \"ZXZ\"", "sequence = \"ZZX\"", 1);
    let line = line_of(&text, "ZZX");
    assert_bad_input(
        "gimbal_lock",
        "seq.toml",
        &text,
        &[&format!("seq.toml:{line}: field `case[0].sequence`"), "\"ZXZ\" or \"ZYX\""],
    );
}

#[test]
fn vector_to_vector_rejects_non_unit_and_zero_vectors() {
    let good = PAIR_GOOD;
    let text = good.replacen("w = [0.0, 1.0, 0.0]", "w = [0.0, 2.0, 0.0]", 1);
    let line = line_of(&text, "2.0, 0.0]");
    assert_bad_input(
        "vector_to_vector",
        "long.toml",
        &text,
        &[&format!("long.toml:{line}: field `pair[0].w`"), "unit vector", "length is 2"],
    );
    let text = good.replacen("v = [1.0, 0.0, 0.0]", "v = [0.0, 0.0, 0.0]", 1);
    assert_bad_input("vector_to_vector", "zero.toml", &text, &["field `pair[0].v`", "length is 0"]);
}

#[test]
fn quaternion_compose_rejects_a_non_rotation() {
    let good = COMPOSE_GOOD;
    let text = good.replacen("[1.0, 0.0, 0.0],", "[1.0, 0.5, 0.0],", 1);
    assert_bad_input("quaternion_compose", "skew.toml", &text, &["field `q1_matrix`", "not orthonormal"]);
    let text = good.replacen("[0.0, 0.0, 1.0],\n]", "[0.0, 0.0, -1.0],\n]", 1);
    assert_bad_input("quaternion_compose", "mirror.toml", &text, &["field `q2_matrix`", "reflection"]);
}

#[test]
fn euler_rates_rejects_bad_data() {
    let good = RATES_GOOD;
    let text = good.replace("body_rate = [0.0, 0.0, 1.0]", "body_rate = [0.0, 1.0]");
    let line = line_of(&text, "body_rate =");
    assert_bad_input(
        "euler_rates",
        "rate.toml",
        &text,
        &[&format!("rate.toml:{line}: field `body_rate`"), "three numbers"],
    );
}

#[test]
fn euler_quaternion_rejects_bad_data() {
    let good = EULER_QUATERNION_GOOD;
    let text = good.replace("sweep_deg = [-180.0, 180.0, 2.0]", "sweep_deg = [-180.0, 180.0, 0.0]");
    assert_bad_input("euler_quaternion", "step.toml", &text, &["field `sweep_deg`", "step > 0"]);
    let text = good.replace("[90.0, 0.0, 0.0]", "[90.0, inf, 0.0]");
    assert_bad_input("euler_quaternion", "inf.toml", &text, &["field `attitudes_deg[0]`", "finite"]);
}
