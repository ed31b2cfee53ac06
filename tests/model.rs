//! Answer key for the Modelling chapter (report Part II).

mod common;
use common::{assert_report, pin_json, pin_text, prop_below};

use approx::assert_abs_diff_eq;
use nalgebra::{SVector, Vector3, Vector4};
use proptest::prelude::*;
use uas::model::dynamics::{EULER_PITCH_LIMIT, angular_acceleration, report_angular_acceleration};
use uas::model::open_loop::closed_form;
use uas::model::*;
use uas::rotation::Quat;
use uas::sim::Dynamics;

#[path = "model/data_files.rs"]
mod data_files;
#[path = "model/hover.rs"]
mod hover;
#[path = "model/open_loop.rs"]
mod open_loop;

fn vehicle() -> Vehicle {
    Vehicle::course().expect("bundled vehicle is valid")
}

fn spec() -> OpenLoopSpec {
    OpenLoopSpec::bundled().expect("bundled runs are valid")
}

// The rotation functions the model uses, in the vector form these tests compare (all from
// uas::rotation: the model keeps no rotation code of its own).
fn zyx_matrix(e: &Vector3<f64>) -> nalgebra::Matrix3<f64> {
    uas::rotation::euler::zyx_matrix(e.x, e.y, e.z).unwrap()
}
fn euler_rate_matrix(e: &Vector3<f64>) -> nalgebra::Matrix3<f64> {
    uas::rotation::euler::euler_rate_matrix(e.x, e.y).unwrap()
}
fn euler_rate_matrix_inverse(e: &Vector3<f64>) -> nalgebra::Matrix3<f64> {
    uas::rotation::euler::euler_rate_matrix_inverse(e.x, e.y).unwrap()
}
fn quat_from_zyx(e: &Vector3<f64>) -> Vector4<f64> {
    Vector4::from(uas::rotation::quaternion::zyx_quaternion(e.x, e.y, e.z).unwrap().components())
}
fn quat(q: &Vector4<f64>) -> Quat<f64> {
    Quat { w: q[0], x: q[1], y: q[2], z: q[3] }
}
fn quat_matrix(q: &Vector4<f64>) -> nalgebra::Matrix3<f64> {
    quat(q).to_matrix()
}
fn zyx_from_matrix(r: &nalgebra::Matrix3<f64>) -> Vector3<f64> {
    Vector3::from(uas::rotation::euler::zyx_angles(r))
}
fn speeds(w: [f64; 4]) -> RotorSpeeds {
    RotorSpeeds::from(w)
}

// ---- the pinned answers ----

/// §2.1.4 / §2.2.3: the open-loop runs the book shows, and the states CasADi re-integrates.
#[test]
fn open_loop_answer_is_pinned() {
    let study = OpenLoopStudy::run(&vehicle(), &spec()).unwrap();
    pin_text!("open_loop", study.to_string());
    pin_json!("open_loop", study.check_points());
}

/// §2.3: Ω0, A, B and the linear-vs-nonlinear comparison.
#[test]
fn hover_linear_answer_is_pinned() {
    let study = HoverStudy::run(&vehicle(), &spec()).unwrap();
    pin_text!("hover_linear", study.to_string());
    pin_json!("hover_linear", study);
}

/// The bundled airframes and the hover hold flown on each through the sim core.
#[test]
fn airframes_answer_is_pinned() {
    let vehicles: Vec<Vehicle> = ["vehicle.toml", "maze-vehicle.toml", "crazyflie.toml"]
        .iter()
        .map(|f| Vehicle::bundled(f).unwrap())
        .collect();
    let report = fly_airframes(&vehicles).unwrap();
    pin_text!("airframes", report.to_string());
    for flight in &report.flights {
        assert!(flight.run.completed(), "{}: {:?}", flight.vehicle.name, flight.run.outcome);
        let z = *flight.run.log.channel("z").unwrap().last().unwrap();
        assert_abs_diff_eq!(z, 1.0, epsilon = 1e-3);
    }
}

/// Issue 30, class 4: a hover hold that never held (k = 1e3 N s²: the aircraft climbs to 5e10 m)
/// printed its altitude as a result, "within 2 % of the step from t = (never) s"; it is a failure.
#[test]
fn a_hover_hold_that_never_holds_is_a_failure() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("crazyflie.toml")).unwrap();
    let line = good.lines().find(|l| l.starts_with("thrust_coefficient =")).expect("k in the file");
    let path = common::scratch_dir("hold_never_holds").join("airframe.toml");
    std::fs::write(&path, good.replace(line, "thrust_coefficient = 1e3")).unwrap();
    let text = fly_airframes(&[Vehicle::load(&path).unwrap()]).unwrap().to_string();
    assert!(
        text.contains("hover hold FAILED: z = ") && text.contains("it never stayed within 2 %"),
        "{text}"
    );
    assert!(!text.contains("(never)"), "{text}");
}

// ---- vehicle and rotor conventions ----

#[test]
fn course_vehicle_is_report_8_2_1() {
    let v = vehicle();
    let constants = (v.mass, v.gravity, v.thrust_coefficient, v.arm_length, v.drag_torque_coefficient);
    assert_report(
        "(mass, gravity, k, L, b) of the course vehicle",
        constants,
        (0.5, 9.81, 0.01, 0.225, 0.001),
        "vehicle.toml",
    );
    assert_report("the course vehicle's linear drag", v.linear_drag, [0.01; 3], "vehicle.toml");
    assert_report("the course vehicle's inertia", v.inertia, [3e-6, 3e-6, 1e-5], "vehicle.toml");
    // Izz > Ixx + Iyy: no rigid body has this inertia (the chapter says so).
    assert!(!v.inertia_is_physical());
}

proptest! {
    #![proptest_config(common::property_config(256))]
    /// The geometry (rotor positions, spins) gives exactly the report's torque equations.
    #[test]
    fn geometry_gives_report_torques(w in prop::array::uniform4(0.0f64..2000.0)) {
        let v = vehicle();
        let (k, l, b) = (v.thrust_coefficient, v.arm_length, v.drag_torque_coefficient);
        let s: Vec<f64> = w.iter().map(|x| x * x).collect();
        let (thrust, tau) = v.thrust_and_torque(&w);
        let scale = 1.0 + s.iter().sum::<f64>() * k;
        prop_below!((thrust - k * s.iter().sum::<f64>()).abs(), 1e-12 * scale);
        prop_below!((tau.x - l * k * (s[0] - s[2])).abs(), 1e-12 * scale);
        prop_below!((tau.y - l * k * (s[1] - s[3])).abs(), 1e-12 * scale);
        prop_below!((tau.z - b * (s[0] - s[1] + s[2] - s[3])).abs(), 1e-12 * scale);
    }

    /// The quaternion of ZYX angles gives the same matrix Rz Ry Rx, and the angles come back.
    #[test]
    fn zyx_quaternion_and_matrix_agree(phi in -3.0f64..3.0, theta in -1.5f64..1.5, psi in -3.0f64..3.0) {
        let e = Vector3::new(phi, theta, psi);
        let r = zyx_matrix(&e);
        prop_below!((quat_matrix(&quat_from_zyx(&e)) - r).norm(), 1e-12);
        prop_below!((r.transpose() * r - nalgebra::Matrix3::identity()).norm(), 1e-12);
        prop_below!((zyx_from_matrix(&r) - e).norm(), 1e-9);
        prop_below!((euler_rate_matrix(&e) * euler_rate_matrix_inverse(&e) - nalgebra::Matrix3::identity()).norm(), 1e-9);
        // The fused version the Euler form uses is the same arithmetic.
        let w = Vector3::new(0.3, -1.2, 2.5);
        let (d, rates) = uas::model::dynamics::thrust_direction_and_euler_rates(&e, &w);
        prop_below!((d - r.column(2)).norm(), 1e-15);
        prop_below!((rates - euler_rate_matrix_inverse(&e) * w).norm(), 1e-12 * (1.0 + rates.norm()));
    }

    /// ω = W(Θ) Θ̇ is the body angular velocity: Rᵀ Ṙ = [ω]× (checked by a finite difference).
    #[test]
    fn euler_rates_give_body_rates(phi in -1.0f64..1.0, theta in -1.0f64..1.0, psi in -3.0f64..3.0,
                                   rates in prop::array::uniform3(-2.0f64..2.0)) {
        let e = Vector3::new(phi, theta, psi);
        let de = Vector3::from(rates);
        let h = 1e-6;
        let r_dot = (zyx_matrix(&(e + de * h)) - zyx_matrix(&(e - de * h))) / (2.0 * h);
        let skew = zyx_matrix(&e).transpose() * r_dot;
        let w = Vector3::new(skew[(2, 1)], skew[(0, 2)], skew[(1, 0)]);
        prop_below!((w - euler_rate_matrix(&e) * de).norm(), 1e-7);
    }

    /// Both forms have the same physics: at the same attitude and rates, the same accelerations,
    /// and q̇ is the derivative of the quaternion along Θ̇.
    #[test]
    fn both_forms_agree_on_the_derivative(phi in -1.0f64..1.0, theta in -1.0f64..1.0, psi in -3.0f64..3.0,
                                          rates in prop::array::uniform3(-5.0f64..5.0),
                                          vel in prop::array::uniform3(-3.0f64..3.0),
                                          w in prop::array::uniform4(0.0f64..20.0)) {
        let v = vehicle();
        let mut xe = EulerState::zeros();
        xe.fixed_rows_mut::<3>(3).copy_from(&Vector3::from(vel));
        xe.fixed_rows_mut::<3>(6).copy_from(&Vector3::new(phi, theta, psi));
        xe.fixed_rows_mut::<3>(9).copy_from(&Vector3::from(rates));
        let mut xq = QuaternionModel::state_from([0.0; 3], [phi, theta, psi]);
        xq.fixed_rows_mut::<3>(3).copy_from(&Vector3::from(vel));
        xq.fixed_rows_mut::<3>(10).copy_from(&Vector3::from(rates));
        let de = EulerModel { vehicle: &v }.derivative(0.0, &xe, &speeds(w));
        let dq = QuaternionModel { vehicle: &v }.derivative(0.0, &xq, &speeds(w));
        for i in 0..6 {
            prop_assert!((de[i] - dq[i]).abs() < 1e-9 * (1.0 + de[i].abs()), "row {}: {} against {}", i, de[i], dq[i]);
        }
        for i in 0..3 {
            prop_below!((de[9 + i] - dq[10 + i]).abs(), 1e-9 * (1.0 + de[9 + i].abs()));
        }
        let e = Vector3::new(phi, theta, psi);
        let euler_rate = Vector3::new(de[6], de[7], de[8]);
        let h = 1e-6;
        let q_dot = (quat_from_zyx(&(e + euler_rate * h)) - quat_from_zyx(&(e - euler_rate * h))) / (2.0 * h);
        let model_q_dot = Vector4::new(dq[6], dq[7], dq[8], dq[9]);
        prop_below!((q_dot - model_q_dot).norm(), 1e-6 * (1.0 + q_dot.norm()));
    }
}

#[test]
fn hover_speed_carries_the_weight() {
    let v = vehicle();
    let w0 = v.hover_speed();
    assert_abs_diff_eq!(w0, (0.5f64 * 9.81 / 0.04).sqrt(), epsilon = 1e-12);
    let (thrust, tau) = v.thrust_and_torque(&[w0; 4]);
    assert_abs_diff_eq!(thrust, v.mass * v.gravity, epsilon = 1e-12);
    assert_abs_diff_eq!(tau.norm(), 0.0, epsilon = 1e-15);
    // At hover, from rest, nothing moves.
    let d = EulerModel { vehicle: &v }.derivative(0.0, &EulerState::zeros(), &speeds([w0; 4]));
    assert!(d.norm() < 1e-12, "{d}");
}

// ---- the report's §2.1.3 equations ----

/// The report's expanded angular dynamics flip the sign of every gyroscopic term and divide
/// the yaw row by Ixx; Euler's equations I ω̇ = τ − ω × Iω say otherwise.
#[test]
fn report_expanded_angular_dynamics_are_wrong() {
    let v = vehicle();
    let [ixx, iyy, izz] = v.inertia;
    let rate = Vector3::new(2.0, -3.0, 5.0);
    let omega = [0.0; 4];
    let ours = angular_acceleration(&v, &rate, &omega);
    // Euler's equations written out: Ixx ω̇x = (Iyy − Izz) ωy ωz, and so on.
    let by_hand = Vector3::new(
        (iyy - izz) / ixx * rate.y * rate.z,
        (izz - ixx) / iyy * rate.x * rate.z,
        (ixx - iyy) / izz * rate.x * rate.y,
    );
    assert_abs_diff_eq!((ours - by_hand).norm(), 0.0, epsilon = 1e-9);
    let report = report_angular_acceleration(&v, &rate, &omega);
    assert_abs_diff_eq!(report.x, -ours.x, epsilon = 1e-9);
    assert_abs_diff_eq!(report.y, -ours.y, epsilon = 1e-9);
    // With Ixx = Iyy the yaw gyroscopic term is 0 either way; with unequal ones the report's
    // 1/Ixx shows: make Iyy differ.
    let mut w = v.clone();
    w.inertia = [3e-6, 4e-6, 1e-5];
    let ours = angular_acceleration(&w, &rate, &omega);
    let report = report_angular_acceleration(&w, &rate, &omega);
    assert_abs_diff_eq!(ours.z, (3e-6 - 4e-6) / 1e-5 * rate.x * rate.y, epsilon = 1e-9);
    assert_abs_diff_eq!(report.z, -(3e-6 - 4e-6) / 3e-6 * rate.x * rate.y, epsilon = 1e-9);
    // And the torque terms agree: the yaw torque row of the report does use Izz.
    let spin = [100.0, 0.0, 0.0, 0.0];
    let a = angular_acceleration(&v, &Vector3::zeros(), &spin);
    let b = report_angular_acceleration(&v, &Vector3::zeros(), &spin);
    assert_abs_diff_eq!((a - b).norm(), 0.0, epsilon = 1e-6);
}

/// Report §2.2.1 sums the axis quaternions; the rotation is their product.
#[test]
fn euler_quaternion_is_a_product_not_a_sum() {
    let (phi, theta, psi) = (0.3f64, -0.2f64, 1.1f64);
    // The product's matrix is Rz(ψ) Ry(θ) Rx(φ), taken from nalgebra as an outside reference.
    let q = quat_from_zyx(&Vector3::new(phi, theta, psi));
    let reference = nalgebra::Rotation3::from_euler_angles(phi, theta, psi).into_inner();
    assert_abs_diff_eq!((quat_matrix(&q) - reference).norm(), 0.0, epsilon = 1e-14);
    let sum = Vector4::new(
        (phi / 2.0).cos() + (theta / 2.0).cos() + (psi / 2.0).cos(),
        (phi / 2.0).sin(),
        (theta / 2.0).sin(),
        (psi / 2.0).sin(),
    );
    let sum = sum / sum.norm();
    // The summed quaternion is a different rotation: about 0.80 rad (46°) off at this attitude.
    let error = uas::rotation::orientation_distance(&quat_matrix(&sum), &reference);
    assert!((0.78..0.82).contains(&error), "the summed quaternion is {error} rad off");
}

/// §2.1.3 / §2.2.2: every term at the stated states, pinned; the terms sum to what the model
/// integrates (both forms), so the printed terms are the model's, not a second copy of it.
#[test]
fn model_terms_answer_is_pinned() {
    let v = vehicle();
    let problem = TermsProblem::load(uas::cli::bundled_data("model_terms.toml")).unwrap();
    let terms = model_terms(&v, &problem);
    pin_text!("model_terms", terms.to_string());
    pin_json!("model_terms", terms);
    for t in &terms.states {
        let e = &t.euler_derivative;
        let q = &t.quaternion_derivative;
        for i in 0..3 {
            assert_abs_diff_eq!(e[i], t.state.velocity[i], epsilon = 1e-15);
            assert_abs_diff_eq!(e[3 + i], t.acceleration[i], epsilon = 1e-12);
            assert_abs_diff_eq!(q[3 + i], t.acceleration[i], epsilon = 1e-12);
            assert_abs_diff_eq!(e[6 + i], t.euler_rates[i], epsilon = 1e-12);
            assert_abs_diff_eq!(e[9 + i], t.angular_acceleration[i], epsilon = 1e-9 * (1.0 + e[9 + i].abs()));
        }
        for i in 0..4 {
            // On the unit sphere the norm correction vanishes: q̇ is ½ q ⊗ (0, ω) alone.
            assert_abs_diff_eq!(q[6 + i], t.quaternion_rate[i], epsilon = 1e-12);
        }
    }
    // Near hover the thrust carries the weight: p̈ ≈ 0 (the file types Ω0 to five digits).
    let w = terms.states[0].state.rotor_speeds[0];
    let expected = 4.0 * v.thrust_coefficient * w * w / v.mass - v.gravity;
    assert_abs_diff_eq!(terms.states[0].acceleration[2], expected, epsilon = 1e-12);
    assert!(expected.abs() < 1e-3);
}
