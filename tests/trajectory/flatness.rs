//! §5.3 attitude from flat outputs: pinned cases, the report's formulas checked entry by entry,
//! and the properties the construction must have.

use crate::common::{self, pin_json, pin_text};

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use uas::rotation::{EulerSequence, orientation_distance};
use uas::trajectory::{FlatProblem, FlatnessError, flat_attitude};

fn bundled() -> FlatProblem {
    FlatProblem::load(uas::cli::bundled_data("flat_attitude.toml")).expect("bundled data")
}

#[test]
fn flat_attitude_answer_is_pinned() {
    let report = bundled().solve();
    pin_text!("flat_attitude", report.to_string());
    pin_json!("flat_attitude", report);
}

fn matrix(rows: &[[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| rows[i][j])
}

/// The report's closed form of Rz(θz) Rx(θx) Ry(θy), typed from §5.3 entry by entry.
fn report_zxy(x: f64, y: f64, z: f64) -> Matrix3<f64> {
    let (sx, cx, sy, cy, sz, cz) = (x.sin(), x.cos(), y.sin(), y.cos(), z.sin(), z.cos());
    Matrix3::new(
        cy * cz - sx * sy * sz,
        -cx * sz,
        cz * sy + cy * sx * sz,
        cz * sx * sy + cy * sz,
        cx * cz,
        -cy * cz * sx + sy * sz,
        -cx * sy,
        sx,
        cx * cy,
    )
}

#[test]
fn report_matrix_and_extraction_are_right() {
    let (x, y, z) = (0.3, -0.7, 1.1);
    let ours = EulerSequence::ZXY.matrix([z, x, y]).unwrap();
    assert!((report_zxy(x, y, z) - ours).abs().max() < 1e-15);
    // θx = asin(r21), θz = atan2(−r01, r11), θy = atan2(−r20, r22), zero-based indices.
    let r = ours;
    assert!((r[(2, 1)].asin() - x).abs() < 1e-12);
    assert!(((-r[(0, 1)]).atan2(r[(1, 1)]) - z).abs() < 1e-12);
    assert!(((-r[(2, 0)]).atan2(r[(2, 2)]) - y).abs() < 1e-12);
}

#[test]
fn general_case_breaks_the_report_zyx_rebuild() {
    let report = bundled().solve();
    let case = report.cases[0].result.as_ref().unwrap();
    assert!(case.zxy_round_trip < 1e-12);
    for c in &case.index_checks {
        assert_eq!(c.matrix_value, c.named_value, "{}", c.entry);
    }
    // Rz(ψ) Ry(θ) Rx(φ) with the Z-X-Y numbers is another attitude: over a degree away here.
    assert!(case.zyx_rebuild_error.to_degrees() > 1.0, "{}", case.zyx_rebuild_error);
}

#[test]
fn singular_cases_are_reported_not_nan() {
    let g = 9.80665;
    assert!(matches!(flat_attitude([0.0, 0.0, -g], 0.1, 1.0, g), Err(FlatnessError::FreeFall(_))));
    assert!(matches!(flat_attitude([5.0, 0.0, -g], 0.0, 1.0, g), Err(FlatnessError::HeadingParallel(_))));
    let lock = flat_attitude([0.0, -5.0, -g], 0.0, 1.0, g).unwrap();
    assert!(lock.zxy.lock.is_some());
    assert!(lock.zxy_round_trip < 1e-12);
    let text = bundled().solve().to_string();
    assert!(!text.contains("NaN"), "{text}");
}

proptest! {
    #![proptest_config(common::property_config(256))]
    /// Any acceleration and yaw away from the singular cases: R_B is a rotation, z_B is along
    /// a + g e3, the heading x_B lies in the plane of x_C and z_W, thrust is m‖a + g e3‖, and the
    /// Z-X-Y angles rebuild R_B and give back ψ.
    #[test]
    fn attitude_properties(ax in -8.0f64..8.0, ay in -8.0f64..8.0, az in -5.0f64..8.0, yaw in -3.1f64..3.1) {
        let g = 9.81;
        let f = Vector3::new(ax, ay, az + g);
        let xc = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        prop_assume!(f.normalize().cross(&xc).norm() > 0.1);
        let a = flat_attitude([ax, ay, az], yaw, 0.5, g).unwrap();
        let r = matrix(&a.rotation);
        prop_assert!((r.transpose() * r - Matrix3::identity()).abs().max() < 1e-12);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-12);
        prop_assert!((Vector3::from(a.z_b) - f.normalize()).norm() < 1e-12);
        prop_assert!((a.thrust - 0.5 * f.norm()).abs() < 1e-12);
        prop_assert!(Vector3::from(a.y_b).dot(&xc).abs() < 1e-12);
        let rebuilt = EulerSequence::ZXY.matrix(a.zxy.angles).unwrap();
        prop_assert!(orientation_distance(&r, &rebuilt) < 1e-7);
        if a.zxy.lock.is_none() {
            prop_assert!(uas::rotation::wrap_angle(a.zxy.angles[0] - yaw).abs() < 1e-9 || a.zxy.angles[1].cos() < 0.0);
        }
    }
}

#[test]
fn flat_attitude_rejects_bad_data() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("flat_attitude.toml")).unwrap();
    let line = good.lines().position(|l| l.starts_with("mass")).unwrap() + 1;
    common::assert_bad_input(
        "flat_attitude",
        "mass.toml",
        &good.replace("mass = 0.68", "mass = -0.68"),
        &[&format!("mass.toml:{line}: field `mass`"), "greater than 0"],
    );
    common::assert_bad_input(
        "flat_attitude",
        "yaw.toml",
        &good.replacen("yaw_deg = 30.0", "yaw_deg = nan", 1),
        &["yaw.toml:", "field `case[0].yaw_deg`", "finite"],
    );
    common::assert_bad_input(
        "flat_attitude",
        "short.toml",
        &good.replacen("[2.0, -1.0, 0.5]", "[2.0, -1.0]", 1),
        &["short.toml:"],
    );
}
