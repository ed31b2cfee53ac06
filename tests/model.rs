//! Answer key for the Modelling chapter (report Part II).

mod common;
use common::{pin_json, pin_text};

use approx::assert_abs_diff_eq;
use nalgebra::{SVector, Vector3, Vector4};
use proptest::prelude::*;
use uas::model::dynamics::{EULER_PITCH_LIMIT, angular_acceleration, report_angular_acceleration};
use uas::rotation::Quat;
use uas::sim::Dynamics;
use uas::model::open_loop::closed_form;
use uas::model::*;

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
    let vehicles: Vec<Vehicle> =
        ["vehicle.toml", "maze-vehicle.toml", "crazyflie.toml"].iter().map(|f| Vehicle::bundled(f).unwrap()).collect();
    let report = fly_airframes(&vehicles).unwrap();
    pin_text!("airframes", report.to_string());
    for flight in &report.flights {
        assert!(flight.run.completed(), "{}: {:?}", flight.vehicle.name, flight.run.outcome);
        let z = *flight.run.log.channel("z").unwrap().last().unwrap();
        assert_abs_diff_eq!(z, 1.0, epsilon = 1e-3);
    }
}

// ---- vehicle and rotor conventions ----

#[test]
fn course_vehicle_is_report_8_2_1() {
    let v = vehicle();
    assert_eq!(
        (v.mass, v.gravity, v.thrust_coefficient, v.arm_length, v.drag_torque_coefficient),
        (0.5, 9.81, 0.01, 0.225, 0.001)
    );
    assert_eq!(v.linear_drag, [0.01; 3]);
    assert_eq!(v.inertia, [3e-6, 3e-6, 1e-5]);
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
        prop_assert!((thrust - k * s.iter().sum::<f64>()).abs() < 1e-12 * scale);
        prop_assert!((tau.x - l * k * (s[0] - s[2])).abs() < 1e-12 * scale);
        prop_assert!((tau.y - l * k * (s[1] - s[3])).abs() < 1e-12 * scale);
        prop_assert!((tau.z - b * (s[0] - s[1] + s[2] - s[3])).abs() < 1e-12 * scale);
    }

    /// The quaternion of ZYX angles gives the same matrix Rz Ry Rx, and the angles come back.
    #[test]
    fn zyx_quaternion_and_matrix_agree(phi in -3.0f64..3.0, theta in -1.5f64..1.5, psi in -3.0f64..3.0) {
        let e = Vector3::new(phi, theta, psi);
        let r = zyx_matrix(&e);
        prop_assert!((quat_matrix(&quat_from_zyx(&e)) - r).norm() < 1e-12);
        prop_assert!((r.transpose() * r - nalgebra::Matrix3::identity()).norm() < 1e-12);
        prop_assert!((zyx_from_matrix(&r) - e).norm() < 1e-9);
        prop_assert!((euler_rate_matrix(&e) * euler_rate_matrix_inverse(&e) - nalgebra::Matrix3::identity()).norm() < 1e-9);
        // The fused version the Euler form uses is the same arithmetic.
        let w = Vector3::new(0.3, -1.2, 2.5);
        let (d, rates) = uas::model::dynamics::thrust_direction_and_euler_rates(&e, &w);
        prop_assert!((d - r.column(2)).norm() < 1e-15);
        prop_assert!((rates - euler_rate_matrix_inverse(&e) * w).norm() < 1e-12 * (1.0 + rates.norm()));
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
        prop_assert!((w - euler_rate_matrix(&e) * de).norm() < 1e-7);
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
            prop_assert!((de[i] - dq[i]).abs() < 1e-9 * (1.0 + de[i].abs()), "row {}", i);
        }
        for i in 0..3 {
            prop_assert!((de[9 + i] - dq[10 + i]).abs() < 1e-9 * (1.0 + de[9 + i].abs()));
        }
        let e = Vector3::new(phi, theta, psi);
        let euler_rate = Vector3::new(de[6], de[7], de[8]);
        let h = 1e-6;
        let q_dot = (quat_from_zyx(&(e + euler_rate * h)) - quat_from_zyx(&(e - euler_rate * h))) / (2.0 * h);
        let model_q_dot = Vector4::new(dq[6], dq[7], dq[8], dq[9]);
        prop_assert!((q_dot - model_q_dot).norm() < 1e-6 * (1.0 + q_dot.norm()));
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

// ---- open-loop runs: real values ----

#[test]
fn free_fall_matches_the_closed_form() {
    let v = vehicle();
    let run = simulate(
        &EulerModel { vehicle: &v },
        &hold([0.0; 4]),
        EulerState::zeros(),
        2.0,
        0.01,
        Integrator::Dopri5 { rtol: 1e-10, atol: 1e-12 },
    )
    .unwrap();
    assert!(run.completed());
    let tau = v.mass / v.linear_drag[2];
    for s in &run.samples {
        let z = -v.gravity * tau * (s.t - tau * (1.0 - (-s.t / tau).exp()));
        assert!(
            (s.position[2] - z).abs() < 1e-9 * (1.0 + z.abs()),
            "t = {}: {} vs {}",
            s.t,
            s.position[2],
            z
        );
    }
    // Almost −g t²/2 over 2 s: drag takes 0.4 m off the 19.6 m of a vacuum fall.
    assert_abs_diff_eq!(run.last().position[2], -19.360995, epsilon = 1e-6);
}

#[test]
fn diagonal_rotors_spin_the_vehicle_in_opposite_directions() {
    let study = OpenLoopStudy::run(&vehicle(), &spec()).unwrap();
    let (a, b) = (&study.runs[1], &study.runs[2]);
    assert_eq!(a.spec.rotor_speeds, [10000.0, 0.0, 10000.0, 0.0]);
    let (ea, eb) = (a.euler.last(), b.euler.last());
    // ψ = ½ (τz / Izz) t² = ½ · 2e10 · (1e-4)² = 100 rad, not an exponential.
    assert_abs_diff_eq!(ea.euler[2], 100.0, epsilon = 1e-8);
    assert_abs_diff_eq!(eb.euler[2], -100.0, epsilon = 1e-8);
    assert_abs_diff_eq!(ea.position[2], eb.position[2], epsilon = 1e-15);
    let c = closed_form(&study.vehicle, &a.spec.rotor_speeds, 1e-4).unwrap();
    assert_abs_diff_eq!(ea.position[2], c.z, epsilon = 1e-12);
    // Terminal speed (T − mg)/D ≈ 2e8 m/s, reached only after many m/D = 50 s.
    assert!(c.terminal_velocity > 1.99e8 && c.time_constant == 50.0);
    for r in &study.runs {
        assert!(
            r.quaternion.max_constraint_error < 1e-8,
            "{}: {}",
            r.spec.name,
            r.quaternion.max_constraint_error
        );
        assert!(r.euler_vs_quaternion.attitude < 1e-8, "{}", r.spec.name);
        assert!(
            r.euler_vs_quaternion.position < 1e-9 * (1.0 + r.euler_vs_quaternion.position_scale),
            "{}",
            r.spec.name
        );
        assert!(r.dopri5_vs_rk4.attitude < 1e-8, "{}", r.spec.name);
        assert!(r.quaternion.completed());
    }
}

#[test]
fn euler_form_stops_at_gimbal_lock_and_quaternion_form_carries_on() {
    let study = OpenLoopStudy::run(&vehicle(), &spec()).unwrap();
    let r = study.runs.iter().find(|r| r.spec.name == "rotor 2 alone").unwrap();
    match &r.euler.outcome {
        Outcome::Stopped { t, reason } => {
            assert_eq!(*reason, StopReason::GimbalLock);
            assert!(*t > 5e-6 && *t < 8e-6, "{t}");
        }
        other => panic!("expected a stop, got {other:?}"),
    }
    assert!(r.euler.samples.iter().all(|s| s.euler[1].abs() <= EULER_PITCH_LIMIT));
    assert!(r.euler.samples.iter().flat_map(|s| s.position.iter().chain(&s.euler)).all(|v| v.is_finite()));
    assert!(r.quaternion.completed());
    assert_abs_diff_eq!(r.quaternion.last().t, 1e-5, epsilon = 1e-15);
}

/// ẋ = x², x(0) = 1 blows up at t = 1: the run stops as diverged, with finite samples only.
#[test]
fn a_diverging_run_stops_with_a_reason() {
    struct BlowUp;
    impl Dynamics<1, 4> for BlowUp {
        fn derivative(&self, _t: f64, x: &SVector<f64, 1>, _u: &RotorSpeeds) -> SVector<f64, 1> {
            SVector::<f64, 1>::new(x[0] * x[0])
        }
        fn state_names(&self) -> [&'static str; 1] {
            ["x"]
        }
        fn input_names(&self) -> [&'static str; 4] {
            uas::model::dynamics::ROTOR_NAMES
        }
        fn name(&self) -> &'static str {
            "blow-up"
        }
    }
    impl Model<1> for BlowUp {
        fn sample(&self, t: f64, x: &SVector<f64, 1>) -> Sample {
            Sample {
                t,
                position: [x[0], 0.0, 0.0],
                velocity: [0.0; 3],
                euler: [0.0; 3],
                quaternion: [1.0, 0.0, 0.0, 0.0],
                body_rate: [0.0; 3],
            }
        }
    }
    for integrator in [Integrator::Dopri5 { rtol: 1e-8, atol: 1e-10 }, Integrator::Rk4 { step: 1e-4 }] {
        let run = simulate(&BlowUp, &hold([0.0; 4]), SVector::<f64, 1>::new(1.0), 2.0, 0.01, integrator).unwrap();
        assert!(!run.completed(), "{integrator}");
        let Outcome::Stopped { t, .. } = run.outcome else { unreachable!() };
        assert!(t < 1.0 + 1e-9 && t > 0.9, "{integrator}: {t}");
        assert!(run.samples.iter().all(|s| s.position[0].is_finite()));
    }
}

#[test]
fn bad_simulation_settings_are_errors() {
    let v = vehicle();
    let m = EulerModel { vehicle: &v };
    let u = hold([0.0; 4]);
    let x0 = EulerState::zeros();
    let d = Integrator::Dopri5 { rtol: 1e-8, atol: 1e-10 };
    assert_eq!(simulate(&m, &u, x0, 0.0, 0.1, d).unwrap_err(), SimulationError::BadHorizon(0.0));
    assert_eq!(simulate(&m, &u, x0, 1.0, 2.0, d).unwrap_err(), SimulationError::BadSampleStep(2.0));
    assert!(matches!(
        simulate(&m, &u, x0, 1.0, 0.1, Integrator::Rk4 { step: 0.03 }),
        Err(SimulationError::BadStep { .. })
    ));
    assert!(matches!(
        simulate(&m, &u, x0, 1.0, 0.1, Integrator::Dopri5 { rtol: -1.0, atol: 1e-9 }),
        Err(SimulationError::BadTolerance { .. })
    ));
    let mut locked = x0;
    locked[7] = 1.56;
    assert_eq!(
        simulate(&m, &u, locked, 1.0, 0.1, d).unwrap_err(),
        SimulationError::BadInitialState(StopReason::GimbalLock)
    );
}

// ---- hover linearization ----

/// A and B by hand equal central differences of the nonlinear Euler form at hover.
#[test]
fn hover_matrices_match_finite_differences() {
    let v = vehicle();
    let (w0, a, b) = hover_matrices(&v);
    let f = |x: &EulerState, w: [f64; 4]| EulerModel { vehicle: &v }.derivative(0.0, x, &speeds(w));
    let h = 1e-6;
    for j in 0..12 {
        let mut e = EulerState::zeros();
        e[j] = h;
        let col = (f(&e, [w0; 4]) - f(&(-e), [w0; 4])) / (2.0 * h);
        for i in 0..12 {
            assert!(
                (col[i] - a[(i, j)]).abs() < 1e-6 * (1.0 + a[(i, j)].abs()),
                "A[{i},{j}]: {} vs {}",
                col[i],
                a[(i, j)]
            );
        }
    }
    for j in 0..4 {
        let (mut up, mut down) = ([w0; 4], [w0; 4]);
        up[j] += h;
        down[j] -= h;
        let col = (f(&EulerState::zeros(), up) - f(&EulerState::zeros(), down)) / (2.0 * h);
        for i in 0..12 {
            assert!(
                (col[i] - b[(i, j)]).abs() < 1e-5 * (1.0 + b[(i, j)].abs()),
                "B[{i},{j}]: {} vs {}",
                col[i],
                b[(i, j)]
            );
        }
    }
    // The entries the chapter names.
    assert_abs_diff_eq!(a[(3, 7)], v.gravity, epsilon = 1e-12);
    assert_abs_diff_eq!(a[(4, 6)], -v.gravity, epsilon = 1e-12);
    assert_abs_diff_eq!(b[(5, 0)], 2.0 * v.thrust_coefficient * w0 / v.mass, epsilon = 1e-12);
    assert_abs_diff_eq!(
        b[(9, 0)],
        2.0 * w0 * v.arm_length * v.thrust_coefficient / v.inertia[0],
        epsilon = 1e-9
    );
    assert_abs_diff_eq!(b[(11, 1)], -2.0 * w0 * v.drag_torque_coefficient / v.inertia[2], epsilon = 1e-9);
}

#[test]
fn linear_model_falls_twice_as_fast_with_rotors_off() {
    let study = HoverStudy::run(&vehicle(), &spec()).unwrap();
    let c = &study.comparisons[0];
    // δΩ = −Ω0 on every rotor: linear thrust mg − 8kΩ0² = −mg.
    assert_abs_diff_eq!(c.linear_thrust, -0.5 * 9.81, epsilon = 1e-12);
    assert_abs_diff_eq!(c.linear_end.position[2] / c.nonlinear_end.position[2], 2.0, epsilon = 1e-9);
    // 10000 rad/s: the linear thrust and yaw torque are short by about Ω / 2Ω0 ≈ 450.
    let big = &study.comparisons[1];
    assert!(big.thrust / big.linear_thrust > 400.0 && big.yaw_torque / big.linear_yaw_torque > 400.0);
    // Small input: within a quarter percent.
    assert!(
        study.small_input.relative_position_error < 3e-3,
        "{}",
        study.small_input.relative_position_error
    );
    assert!(study.small_input.relative_position_error > 1e-4);
}

// ---- bad input: each mistake names its file, line and field ----

fn write_scratch(test: &str, name: &str, text: &str) -> std::path::PathBuf {
    let dir = common::scratch_dir(test);
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn bundled_text(name: &str) -> String {
    std::fs::read_to_string(uas::cli::bundled_data(name)).unwrap()
}

#[test]
fn vehicle_errors_name_line_and_field() {
    let good = bundled_text("vehicle.toml");
    let line = |key: &str| good.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    let cases = [
        ("mass = 0.5 ", "mass = -0.5 ", "mass", "greater than 0"),
        ("inertia = [3e-6, 3e-6, 1e-5]", "inertia = [3e-6, 0.0, 1e-5]", "inertia[1]", "greater than 0"),
        ("arm_length = 0.225", "arm_length = nan", "arm_length", "finite"),
        (
            "linear_drag = [0.01, 0.01, 0.01]",
            "linear_drag = [0.01, -1.0, 0.01]",
            "linear_drag[1]",
            "at least 0",
        ),
    ];
    for (i, (from, to, field, expect)) in cases.iter().enumerate() {
        assert!(good.contains(from), "{from}");
        let path = write_scratch(&format!("vehicle_bad_{i}"), "vehicle.toml", &good.replace(from, to));
        let e = Vehicle::load(&path).unwrap_err();
        assert_eq!(e.field.as_deref(), Some(*field), "{e}");
        assert_eq!(e.line, Some(line(field.split('[').next().unwrap())), "{e}");
        assert!(e.message.contains(expect), "{e}");
    }
    let path = write_scratch("vehicle_bad_key", "vehicle.toml", &good.replace("mass =", "masss ="));
    let e = Vehicle::load(&path).unwrap_err();
    assert!(e.to_string().contains("masss"), "{e}");
    let path =
        write_scratch("vehicle_bad_len", "vehicle.toml", &good.replace("[3e-6, 3e-6, 1e-5]", "[3e-6, 3e-6]"));
    let e = Vehicle::load(&path).unwrap_err();
    assert_eq!(e.line, Some(line("inertia")), "{e}");
}

#[test]
fn run_file_errors_name_line_and_field() {
    let good = bundled_text("open_loop.toml");
    let cases = [
        ("horizon = 2.0 ", "horizon = 0.0 ", "run[0].horizon", "greater than 0"),
        ("rk4_step = 0.001", "rk4_step = 0.003", "run[0].rk4_step", "whole number"),
        (
            "rotor_speeds = [0.0, 0.0, 0.0, 0.0]",
            "rotor_speeds = [0.0, -5.0, 0.0, 0.0]",
            "run[0].rotor_speeds[1]",
            "at least 0",
        ),
        ("rtol = 1e-10", "rtol = 0.0", "dopri5.rtol", "greater than 0"),
    ];
    for (i, (from, to, field, expect)) in cases.iter().enumerate() {
        assert!(good.contains(from), "{from}");
        let text = good.replacen(from, to, 1);
        let path = write_scratch(&format!("runs_bad_{i}"), "runs.toml", &text);
        let e = OpenLoopSpec::load(&path).unwrap_err();
        assert_eq!(e.field.as_deref(), Some(*field), "{e}");
        let want_line = text
            .lines()
            .position(|l| l.starts_with(to.split(' ').next().unwrap()) && l.contains(to.trim()))
            .unwrap()
            + 1;
        assert_eq!(e.line, Some(want_line), "{e}");
        assert!(e.message.contains(expect), "{e}");
    }
}

/// The examples as a student runs them: a broken file ends them with exit code 2 and a message
/// naming file, line and field; nothing on stdout, no panic.
#[test]
fn examples_reject_bad_files() {
    let good_vehicle = bundled_text("vehicle.toml");
    let line = good_vehicle.lines().position(|l| l.starts_with("mass")).unwrap() + 1;
    let bad = write_scratch(
        "example_bad_vehicle",
        "heavy.toml",
        &good_vehicle.replace("mass = 0.5 ", "mass = 0.0 "),
    );
    let figures = common::scratch_dir("example_bad_figures");
    for example in ["open_loop", "hover_linear"] {
        let out = common::run_example(
            example,
            &["--vehicle", bad.to_str().unwrap(), "--figures", figures.to_str().unwrap()],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{example}: {stderr}");
        assert!(stderr.contains(&format!("heavy.toml:{line}: field `mass`")), "{example}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(out.stdout.is_empty());
        let runs =
            write_scratch(&format!("example_bad_runs_{example}"), "runs.toml", "[dopri5]\nrtol = 1e-9\n");
        let out = common::run_example(
            example,
            &["--data", runs.to_str().unwrap(), "--figures", figures.to_str().unwrap()],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{example}: {stderr}");
        assert!(stderr.contains("runs.toml") && stderr.contains("atol"), "{example}: {stderr}");
        let out = common::run_example(example, &["--vehicle", "/no/such/vehicle.toml"]);
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/vehicle.toml: cannot read"));
    }
}

/// One sample interval (sample step = horizon) from rest into a fast spin: the first step is
/// bounded by the sample step, so the spin is not stepped over and the end sample is right.
#[test]
fn a_single_sample_interval_is_integrated_properly() {
    let v = vehicle();
    let m = QuaternionModel { vehicle: &v };
    let run = simulate(
        &m,
        &hold([10000.0, 0.0, 10000.0, 0.0]),
        QuaternionModel::state_from([0.0; 3], [0.0; 3]),
        1e-4,
        1e-4,
        Integrator::Dopri5 { rtol: 1e-10, atol: 1e-12 },
    )
    .unwrap();
    assert!(run.completed(), "{:?}", run.outcome);
    assert_eq!(run.samples.len(), 2);
    let q = run.last().quaternion;
    // ψ = 100 rad: q = (cos 50, 0, 0, sin 50).
    assert_abs_diff_eq!(q[0], 50f64.cos(), epsilon = 1e-6);
    assert_abs_diff_eq!(q[3], 50f64.sin(), epsilon = 1e-6);
}

/// The Euler form's angles are its own states, continuous by construction: a coarse sample step
/// (the spin turns more than half a turn between samples) must not "unwrap" them.
#[test]
fn euler_form_angles_are_not_unwrapped_at_coarse_samples() {
    let v = vehicle();
    let w = [10000.0, 0.0, 10000.0, 0.0];
    let run = simulate(
        &EulerModel { vehicle: &v },
        &hold(w),
        EulerState::zeros(),
        1e-4,
        1e-5,
        Integrator::Dopri5 { rtol: 1e-10, atol: 1e-12 },
    )
    .unwrap();
    assert!(run.completed());
    for s in &run.samples {
        let c = closed_form(&v, &w, s.t).unwrap();
        assert_abs_diff_eq!(s.euler[2], c.psi, epsilon = 1e-9 * (1.0 + c.psi.abs()));
    }
}

/// A vehicle file written here (not the bundled one edited), so the test does not depend on
/// the bundled values: a plus layout with the given spins and rotors.
fn airframe_text(rotors: &[(f64, &str)], extra: &str) -> String {
    let mut text = String::from(
        "name = \"test airframe\"\nmass = 1.0\ngravity = 9.81\nthrust_coefficient = 1e-5\narm_length = 0.2\n\
         drag_torque_coefficient = 1e-7\nlinear_drag = [0.0, 0.0, 0.0]\ninertia = [0.01, 0.01, 0.02]\n",
    );
    text.push_str(extra);
    for (angle, spin) in rotors {
        text.push_str(&format!("\n[[rotor]]\narm_angle = {angle}\nspin = \"{spin}\"\n"));
    }
    text
}

#[test]
fn airframe_layout_errors_name_line_and_field() {
    let plus = [(0.0, "clockwise"), (90.0, "counter-clockwise"), (180.0, "clockwise"), (270.0, "counter-clockwise")];
    let load = |test: &str, text: &str| Vehicle::load(write_scratch(test, "airframe.toml", text));
    assert!(load("airframe_good", &airframe_text(&plus, "")).is_ok());
    let e = load("airframe_three", &airframe_text(&plus[..3], "")).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("rotor"), "{e}");
    assert!(e.message.contains("exactly four") && e.message.contains("found 3"), "{e}");
    // All four the same way round: no yaw torque can be made, the mixing matrix is singular.
    let same: Vec<(f64, &str)> = plus.iter().map(|(a, _)| (*a, "clockwise")).collect();
    let e = load("airframe_singular", &airframe_text(&same, "")).unwrap_err();
    assert!(e.message.contains("singular"), "{e}");
    let text = airframe_text(&[plus[0], (90.0, "sideways"), plus[2], plus[3]], "");
    let e = load("airframe_spin", &text).unwrap_err();
    let line = text.lines().position(|l| l.contains("sideways")).unwrap() + 1;
    assert_eq!(e.line, Some(line), "{e}");
    assert!(e.message.contains("counter-clockwise"), "{e}");
    let text = airframe_text(&plus, "max_rotor_speed = -5.0\n");
    let e = load("airframe_limit", &text).unwrap_err();
    let line = text.lines().position(|l| l.starts_with("max_rotor_speed")).unwrap() + 1;
    assert_eq!((e.field.as_deref(), e.line), (Some("max_rotor_speed"), Some(line)), "{e}");
    let e = load("airframe_name", &airframe_text(&plus, "").replace("\"test airframe\"", "\"  \"")).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("name"), "{e}");
}

/// The X layout at 45° multiples is exactly symmetric (no sin/cos rounding between rotors).
#[test]
fn x_layout_positions_are_exact() {
    let x = [(45.0, "clockwise"), (135.0, "counter-clockwise"), (225.0, "clockwise"), (315.0, "counter-clockwise")];
    let v = Vehicle::load(write_scratch("airframe_x", "airframe.toml", &airframe_text(&x, ""))).unwrap();
    let p: Vec<_> = (0..4).map(|i| v.rotor_position(i)).collect();
    assert_eq!((p[0].x, p[0].y), (p[3].x, -p[3].y));
    assert_eq!((p[1].x, p[1].y), (-p[0].x, p[0].y));
    assert_eq!(p[2], -p[0]);
    assert_abs_diff_eq!(p[0].x, 0.2 / 2f64.sqrt(), epsilon = 1e-16);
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

/// Tiny numbers are refused where they are read (issue 16): a mass of 1e-308 made the Modelling
/// answers print NaN (1/m overflows); 1e-300 tolerances asked the integrator for steps it never
/// finishes.
#[test]
fn tiny_values_are_refused() {
    let vehicle = std::fs::read_to_string(uas::cli::bundled_data("vehicle.toml")).unwrap();
    let tiny_mass = vehicle.replacen("mass = 0.5 ", "mass = 1e-308 ", 1);
    assert_ne!(tiny_mass, vehicle, "the bundled vehicle states its mass as the test expects");
    common::assert_bad_input_with("model_terms", "--vehicle", "vehicle.toml", &tiny_mass, &["vehicle.toml:", "field `mass`", "1e-15"]);
    let runs = std::fs::read_to_string(uas::cli::bundled_data("open_loop.toml")).unwrap();
    let tiny_tolerance = runs.replacen("rtol = 1e-10", "rtol = 1e-300", 1);
    assert_ne!(tiny_tolerance, runs);
    common::assert_bad_input_with("open_loop", "--data", "open_loop.toml", &tiny_tolerance, &["open_loop.toml:", "field `dopri5.rtol`", "1e-15"]);
}

/// Two open-loop runs of one name: the second one's figure overwrote the first's (issue 16,
/// defect 5). Names are checked where the file is read, as in every chapter's data files.
#[test]
fn open_loop_run_names_are_unique_and_not_empty() {
    let runs = std::fs::read_to_string(uas::cli::bundled_data("open_loop.toml")).unwrap();
    let first = runs.find("[[run]]").expect("a [[run]]");
    let twice = format!("{runs}\n{}", &runs[first..first + runs[first + 7..].find("[[run]]").map_or(runs.len() - first, |n| n + 7)]);
    common::assert_bad_input_with("open_loop", "--data", "open_loop.toml", &twice, &["open_loop.toml:", "name`", "used once"]);
}
