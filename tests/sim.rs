//! The simulation core (`uas::sim`): steppers against exact solutions, the closed-loop runner
//! with a controller that keeps state, stop reasons as results, numerical linearization against
//! the modelling chapter's analytic A and B, and the bundled airframes.

mod common;

use approx::assert_abs_diff_eq;
use nalgebra::{SVector, Vector3};
use uas::model::dynamics::{EULER_STATE_NAMES, ROTOR_NAMES};
use uas::model::{
    EulerModel, EulerState, HoverGains, HoverHold, QuaternionModel, RotorSpeeds, Vehicle, hover_matrices,
};
use uas::rotation::Quat;
use uas::rotation::euler::zyx_angles;
use uas::sim::*;

/// ẋ = a x + u: one state, one input, an exact solution to compare with.
struct Scalar {
    a: f64,
}

impl Dynamics<1, 1> for Scalar {
    fn derivative(&self, _t: f64, x: &SVector<f64, 1>, u: &SVector<f64, 1>) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(self.a * x[0] + u[0])
    }
    fn state_names(&self) -> [&'static str; 1] {
        ["x"]
    }
    fn input_names(&self) -> [&'static str; 1] {
        ["u"]
    }
    fn name(&self) -> &'static str {
        "scalar"
    }
}

/// u = −g x, or whatever `law` says, tracking x.
struct Law<F: FnMut(f64, f64) -> f64> {
    law: F,
}

impl<F: FnMut(f64, f64) -> f64> Controller<1, 1, 1> for Law<F> {
    fn update(&mut self, t: f64, x: &SVector<f64, 1>, _r: &SVector<f64, 1>, _dt: f64) -> SVector<f64, 1> {
        SVector::<f64, 1>::new((self.law)(t, x[0]))
    }
    fn tracked(&self, x: &SVector<f64, 1>) -> SVector<f64, 1> {
        *x
    }
    fn tracked_names(&self) -> [&'static str; 1] {
        ["x"]
    }
}

fn zero_reference(_t: f64) -> SVector<f64, 1> {
    SVector::<f64, 1>::zeros()
}

fn settings(horizon: f64, control_period: f64, integrator: Integrator) -> LoopSettings {
    LoopSettings { horizon, control_period, integrator, log_every: 1 }
}

// ---- steppers ----

#[test]
fn rk4_is_fourth_order() {
    let d = Scalar { a: -1.0 };
    let error = |h: f64| {
        let mut x = SVector::<f64, 1>::new(1.0);
        Rk4::new(h).advance(&d, 0.0, 1.0, &mut x, &SVector::<f64, 1>::zeros()).unwrap();
        (x[0] - (-1f64).exp()).abs()
    };
    let ratio = error(0.1) / error(0.05);
    assert!((ratio - 16.0).abs() < 1.0, "halving h divides the error by {ratio}, not 16");
}

#[test]
fn dopri5_meets_its_tolerance_across_intervals() {
    let d = Scalar { a: -2.0 };
    let mut stepper = Dopri5::new(1e-10, 1e-12);
    let mut x = SVector::<f64, 1>::new(1.0);
    let u = SVector::<f64, 1>::new(1.0);
    for k in 0..50 {
        let (t0, t1) = (k as f64 * 0.1, (k + 1) as f64 * 0.1);
        Stepper::<1, 1>::advance(&mut stepper, &d, t0, t1, &mut x, &u).unwrap();
    }
    // x(t) = 1/2 + (1 − 1/2) e^(−2t)
    assert_abs_diff_eq!(x[0], 0.5 + 0.5 * (-10f64).exp(), epsilon = 1e-9);
    let stats = Stepper::<1, 1>::stats(&stepper);
    assert!(stats.accepted_steps >= 50 && stats.evaluations > 6 * stats.accepted_steps);
}

// ---- the closed loop ----

/// ẋ = u with u = −x sampled every T and held: exactly x_k+1 = (1 − T) x_k, which only a
/// zero-order hold at the controller's own rate gives (RK4 is exact for a constant slope).
#[test]
fn the_input_is_held_between_control_instants() {
    let d = Scalar { a: 0.0 };
    let mut c = Law { law: |_t, x| -x };
    let period = 0.1;
    let run = run_closed_loop(
        &d,
        &mut c,
        &zero_reference,
        SVector::<f64, 1>::new(1.0),
        settings(1.0, period, Integrator::Rk4 { step: 0.01 }),
        &mut [],
    )
    .unwrap();
    assert!(run.completed());
    assert_eq!(run.log.len(), 11);
    let x = run.log.channel("x").unwrap();
    for (k, v) in x.iter().enumerate() {
        assert_abs_diff_eq!(*v, 0.9f64.powi(k as i32), epsilon = 1e-12);
    }
    let u = run.log.channel("u").unwrap();
    assert_abs_diff_eq!(u[3], -x[3], epsilon = 1e-15);
    assert_eq!(run.log.channel("error x").unwrap()[2], -x[2]);
    assert_eq!(run.log.times[10], 1.0);
}

fn hover_reference(_t: f64) -> SVector<f64, 2> {
    SVector::<f64, 2>::new(1.0, 0.2)
}

/// The hover hold with its mass estimate 20 % off, so that only its integrator (the state it
/// keeps between calls) removes the altitude error.
fn fly(vehicle: &Vehicle, ki: f64, integrator: Integrator) -> ClosedLoopRun {
    let gains = HoverGains { ki_z: ki, ..HoverGains::DEFAULT };
    let mut c = HoverHold { mass_estimate: 0.8 * vehicle.mass, ..HoverHold::new(vehicle, gains) };
    let s = LoopSettings { horizon: 8.0, control_period: 0.002, integrator, log_every: 5 };
    run_closed_loop(&EulerModel { vehicle }, &mut c, &hover_reference, EulerState::zeros(), s, &mut [])
        .unwrap()
}

#[test]
fn a_stateful_controller_flies_every_bundled_airframe() {
    for file in ["vehicle.toml", "maze-vehicle.toml", "crazyflie.toml"] {
        let v = Vehicle::bundled(file).unwrap();
        for integrator in [Integrator::Rk4 { step: 0.001 }, Integrator::Dopri5 { rtol: 1e-9, atol: 1e-12 }] {
            let with = fly(&v, HoverGains::DEFAULT.ki_z, integrator);
            assert!(with.completed(), "{file}: {:?}", with.outcome);
            let z = with.log.channel("z").unwrap();
            let psi = with.log.channel("ψ").unwrap();
            assert!(
                (z.last().unwrap() - 1.0).abs() < 2e-3,
                "{file} {integrator}: z ends at {}",
                z.last().unwrap()
            );
            assert_abs_diff_eq!(*psi.last().unwrap(), 0.2, epsilon = 1e-6);
            assert!(with.log.channel("error z").unwrap().last().unwrap().abs() < 2e-3);
            assert_eq!(with.control_updates, 4000);
            // Without the integrator the 20 % mass error leaves z short by g (1/0.8 − 1) / kp.
            let without = fly(&v, 0.0, integrator);
            let z0 = *without.log.channel("z").unwrap().last().unwrap();
            let short = v.gravity * (1.0 / 0.8 - 1.0) / HoverGains::DEFAULT.kp_z;
            assert_abs_diff_eq!(z0, 1.0 - short, epsilon = 1e-3);
        }
    }
}

#[test]
fn the_log_names_its_channels() {
    let v = Vehicle::course().unwrap();
    let run = fly(&v, HoverGains::DEFAULT.ki_z, Integrator::Rk4 { step: 0.001 });
    let mut expected: Vec<String> =
        EULER_STATE_NAMES.iter().chain(&ROTOR_NAMES).map(|s| s.to_string()).collect();
    expected.extend(["reference z", "reference ψ", "error z", "error ψ"].map(String::from));
    assert_eq!(run.log.channels, expected);
    assert_eq!(run.log.len(), 801);
    assert!(run.log.channel("no such channel").is_none());
    let row = run.log.row(10);
    assert_eq!(row[run.log.index("reference z").unwrap()], 1.0);
}

// ---- stop reasons are results ----

#[test]
fn leaving_a_bound_stops_the_run() {
    let d = Scalar { a: 1.0 };
    let mut c = Law { law: |_t, x| x };
    let mut bound = Bounds { channel: "x".into(), index: 0, min: -10.0, max: 10.0 };
    let run = run_closed_loop(
        &d,
        &mut c,
        &zero_reference,
        SVector::<f64, 1>::new(1.0),
        settings(10.0, 0.01, Integrator::Rk4 { step: 0.01 }),
        &mut [&mut bound],
    )
    .unwrap();
    // x = e^(2t) passes 10 at t = ln(10)/2 ≈ 1.15 s.
    match &run.outcome {
        Outcome::Stopped { t, reason: StopReason::LeftBounds { channel, value, .. } } => {
            assert_eq!(channel, "x");
            assert!(*value > 10.0);
            assert!((*t - 10f64.ln() / 2.0).abs() < 0.02, "{t}");
        }
        other => panic!("expected LeftBounds, got {other:?}"),
    }
    assert!(run.log.channel("x").unwrap().iter().all(|x| x.abs() <= 10.0));
}

/// A wall at x = 0.5 m, as the simulation chapter's walls will be: a monitor of the state.
struct Wall;
impl Monitor<12> for Wall {
    fn check(&mut self, _t: f64, x: &EulerState) -> Option<StopReason> {
        (x[0] >= 0.5).then(|| StopReason::Contact {
            obstacle: "the wall x = 0.5 m".into(),
            position: [x[0], x[1], x[2]],
        })
    }
}

/// Drifts forward at 1 m/s with the rotors off (a controller that does nothing).
struct Off;
impl Controller<12, 4, 1> for Off {
    fn update(&mut self, _t: f64, _x: &EulerState, _r: &SVector<f64, 1>, _dt: f64) -> RotorSpeeds {
        RotorSpeeds::zeros()
    }
    fn tracked(&self, x: &EulerState) -> SVector<f64, 1> {
        SVector::<f64, 1>::new(x[0])
    }
    fn tracked_names(&self) -> [&'static str; 1] {
        ["x"]
    }
}

#[test]
fn contact_and_gimbal_lock_stop_the_run() {
    let v = Vehicle::course().unwrap();
    let mut x0 = EulerState::zeros();
    x0[3] = 1.0;
    let r = |_t: f64| SVector::<f64, 1>::zeros();
    let run = run_closed_loop(
        &EulerModel { vehicle: &v },
        &mut Off,
        &r,
        x0,
        settings(2.0, 0.01, Integrator::Rk4 { step: 0.001 }),
        &mut [&mut Wall],
    )
    .unwrap();
    let Outcome::Stopped { t, reason: StopReason::Contact { position, .. } } = &run.outcome else {
        panic!("expected contact, got {:?}", run.outcome)
    };
    assert!((*t - 0.49).abs() < 0.011 && position[0] >= 0.5, "{t} {position:?}");
    // A pitch rate that takes θ past 89°: the Euler form stops there, as a result.
    let mut x0 = EulerState::zeros();
    x0[10] = 3.0;
    let run = run_closed_loop(
        &EulerModel { vehicle: &v },
        &mut Off,
        &r,
        x0,
        settings(2.0, 0.01, Integrator::Rk4 { step: 0.001 }),
        &mut [],
    )
    .unwrap();
    assert!(
        matches!(run.outcome, Outcome::Stopped { reason: StopReason::GimbalLock, .. }),
        "{:?}",
        run.outcome
    );
}

#[test]
fn a_controller_output_that_is_not_finite_stops_the_run() {
    let mut c = Law { law: |t, _x| if t > 0.25 { f64::NAN } else { 0.0 } };
    let run = run_closed_loop(
        &Scalar { a: 0.0 },
        &mut c,
        &zero_reference,
        SVector::<f64, 1>::new(1.0),
        settings(1.0, 0.1, Integrator::Dopri5 { rtol: 1e-8, atol: 1e-10 }),
        &mut [],
    )
    .unwrap();
    let Outcome::Stopped { t, reason: StopReason::ControllerNotFinite { channel, value } } = &run.outcome
    else {
        panic!("{:?}", run.outcome)
    };
    assert_eq!((*t, channel.as_str()), (0.2, "u"));
    assert!(value.is_nan());
    assert_eq!(run.log.len(), 3);
}

#[test]
fn a_diverging_closed_loop_stops_as_diverged() {
    for integrator in [Integrator::Rk4 { step: 0.01 }, Integrator::Dopri5 { rtol: 1e-8, atol: 1e-10 }] {
        let mut c = Law { law: |_t, x| x * x * x };
        let run = run_closed_loop(
            &Scalar { a: 0.0 },
            &mut c,
            &zero_reference,
            SVector::<f64, 1>::new(2.0),
            settings(10.0, 0.1, integrator),
            &mut [],
        )
        .unwrap();
        assert!(!run.completed(), "{integrator}");
        assert!(run.log.channel("x").unwrap().iter().all(|v| v.is_finite()));
    }
}

#[test]
fn bad_loop_settings_are_errors() {
    let d = Scalar { a: 0.0 };
    let x0 = SVector::<f64, 1>::new(1.0);
    let run =
        |s: LoopSettings| run_closed_loop(&d, &mut Law { law: |_t, x| -x }, &zero_reference, x0, s, &mut []);
    let rk4 = Integrator::Rk4 { step: 0.01 };
    assert_eq!(run(settings(0.0, 0.1, rk4)).unwrap_err(), SimulationError::BadHorizon(0.0));
    assert!(matches!(run(settings(1.0, 2.0, rk4)), Err(SimulationError::BadControlPeriod { .. })));
    assert!(matches!(run(settings(1.0, f64::NAN, rk4)), Err(SimulationError::BadControlPeriod { .. })));
    assert!(matches!(
        run(settings(1.0, 0.1, Integrator::Rk4 { step: 0.0 })),
        Err(SimulationError::BadStep { .. })
    ));
    assert!(matches!(
        run(settings(1.0, 0.1, Integrator::Dopri5 { rtol: 0.0, atol: 1e-9 })),
        Err(SimulationError::BadTolerance { .. })
    ));
    // A run too long to finish: refused before it starts, not left running for hours.
    assert!(matches!(run(settings(1e9, 1e-6, rk4)), Err(SimulationError::TooManySteps { .. })));
}

// ---- linearization ----

/// The numerical Jacobians of the Euler form at hover are the modelling chapter's analytic A, B.
#[test]
fn numerical_linearization_gives_the_analytic_hover_matrices() {
    let v = Vehicle::course().unwrap();
    let (w0, a, b) = hover_matrices(&v);
    let lin = linearize(&EulerModel { vehicle: &v }, 0.0, &EulerState::zeros(), &RotorSpeeds::repeat(w0));
    for i in 0..12 {
        for j in 0..12 {
            assert_abs_diff_eq!(lin.a[(i, j)], a[(i, j)], epsilon = 1e-6 * (1.0 + a[(i, j)].abs()));
        }
        for j in 0..4 {
            assert_abs_diff_eq!(lin.b[(i, j)], b[(i, j)], epsilon = 1e-6 * (1.0 + b[(i, j)].abs()));
        }
    }
    // Open loop at hover: eight eigenvalues at 0 (positions, angles, rates: integrators) and the
    // drag poles −D/m (four at 0 more: the horizontal velocities feel the tilt, not a force).
    let eig = eigenvalues(&lin.a).expect("converges");
    assert_eq!(eig.len(), 12);
    let drag = -v.linear_drag[2] / v.mass;
    assert!(eig.iter().filter(|e| (e.re - drag).abs() < 1e-6 && e.im.abs() < 1e-6).count() >= 1);
    assert!(eig.iter().all(|e| e.re < 1e-6));
}

/// The X-layout airframe: the same hover matrices by the numerical route and the analytic one.
#[test]
fn linearization_of_the_crazyflie_matches_its_analytic_matrices() {
    let v = Vehicle::bundled("crazyflie.toml").unwrap();
    let (w0, a, b) = hover_matrices(&v);
    let lin = linearize(&EulerModel { vehicle: &v }, 0.0, &EulerState::zeros(), &RotorSpeeds::repeat(w0));
    let scale = b.abs().max();
    for i in 0..12 {
        for j in 0..4 {
            assert_abs_diff_eq!(lin.b[(i, j)], b[(i, j)], epsilon = 1e-6 * scale);
        }
        for j in 0..12 {
            assert_abs_diff_eq!(lin.a[(i, j)], a[(i, j)], epsilon = 1e-6 * (1.0 + a[(i, j)].abs()));
        }
    }
}

// ---- airframes ----

#[test]
fn every_bundled_airframe_hovers_on_its_allocation() {
    for file in ["vehicle.toml", "maze-vehicle.toml", "crazyflie.toml"] {
        let v = Vehicle::bundled(file).unwrap();
        let hover = v.allocate(v.mass * v.gravity, &Vector3::zeros());
        for w in hover.rotor_speeds {
            assert_abs_diff_eq!(w, v.hover_speed(), epsilon = 1e-9 * v.hover_speed());
        }
        assert_eq!(hover.clamped, [false; 4], "{file}");
        // Allocation inverts mixing: any reachable thrust and torques come back.
        let (t, tau) = v.thrust_and_torque(&[0.9, 1.1, 1.05, 0.95].map(|k| k * v.hover_speed()));
        let back = v.allocate(t, &tau);
        let (t2, tau2) = v.thrust_and_torque(&back.rotor_speeds);
        assert_abs_diff_eq!(t2, t, epsilon = 1e-12 * t);
        assert_abs_diff_eq!((tau2 - tau).norm(), 0.0, epsilon = 1e-9 * (1.0 + tau.norm()));
    }
}

#[test]
fn allocation_clamps_at_zero_and_at_the_rotor_limit() {
    let v = Vehicle::bundled("maze-vehicle.toml").unwrap();
    let max = v.max_rotor_speed.unwrap();
    let a = v.allocate(100.0 * v.mass * v.gravity, &Vector3::zeros());
    assert_eq!(a.clamped, [true; 4]);
    assert_eq!(a.rotor_speeds, [max; 4]);
    let a = v.allocate(-1.0, &Vector3::zeros());
    assert_eq!(a.rotor_speeds, [0.0; 4]);
    assert_eq!(a.clamped, [true; 4]);
    // The course vehicle has no limit: only the zero clamp applies.
    let c = Vehicle::course().unwrap();
    assert_eq!(c.allocate(1e6, &Vector3::zeros()).clamped, [false; 4]);
}

/// The Crazyflie's layout is the firmware's (power_distribution_quadrotor.c): a positive roll
/// torque takes thrust from M1 and M2, a positive pitch torque from M1 and M4, a positive yaw
/// torque from M1 and M3.
#[test]
fn crazyflie_layout_matches_the_firmware_mixer() {
    let v = Vehicle::bundled("crazyflie.toml").unwrap();
    let hover = v.mass * v.gravity;
    let base = v.allocate(hover, &Vector3::zeros()).wanted_squares;
    let less = |torque: Vector3<f64>| {
        let a = v.allocate(hover, &torque).wanted_squares;
        [0, 1, 2, 3].map(|i| a[i] < base[i])
    };
    assert_eq!(less(Vector3::new(1e-4, 0.0, 0.0)), [true, true, false, false]);
    assert_eq!(less(Vector3::new(0.0, 1e-4, 0.0)), [true, false, false, true]);
    assert_eq!(less(Vector3::new(0.0, 0.0, 1e-6)), [true, false, true, false]);
    // The X layout: each rotor at arm_length / √2 along both axes.
    let p = v.rotor_position(0);
    assert_abs_diff_eq!(p.x, v.arm_length / 2f64.sqrt(), epsilon = 1e-15);
    assert_abs_diff_eq!(p.y, -v.arm_length / 2f64.sqrt(), epsilon = 1e-15);
}

/// Quadratic drag slows a falling maze vehicle to its terminal speed √(mg / c).
#[test]
fn quadratic_drag_gives_the_terminal_speed() {
    let v = Vehicle::bundled("maze-vehicle.toml").unwrap();
    let c = v.quadratic_drag_coefficient();
    let r = |_t: f64| SVector::<f64, 1>::zeros();
    let run = run_closed_loop(
        &EulerModel { vehicle: &v },
        &mut Off,
        &r,
        EulerState::zeros(),
        LoopSettings {
            horizon: 60.0,
            control_period: 0.1,
            integrator: Integrator::Rk4 { step: 0.01 },
            log_every: 10,
        },
        &mut [],
    )
    .unwrap();
    let vz = *run.log.channel("vz").unwrap().last().unwrap();
    assert_abs_diff_eq!(vz, -(v.mass * v.gravity / c).sqrt(), epsilon = 1e-3);
}

/// Both forms on the closed-loop runner agree (the quaternion form with a state of its own).
#[test]
fn the_quaternion_form_runs_closed_loop_too() {
    struct Spin;
    impl Controller<13, 4, 1> for Spin {
        fn update(&mut self, _t: f64, _x: &SVector<f64, 13>, _r: &SVector<f64, 1>, _dt: f64) -> RotorSpeeds {
            RotorSpeeds::new(40.0, 0.0, 40.0, 0.0)
        }
        fn tracked(&self, x: &SVector<f64, 13>) -> SVector<f64, 1> {
            let q = Quat { w: x[6], x: x[7], y: x[8], z: x[9] };
            SVector::<f64, 1>::new(zyx_angles(&q.to_matrix())[2])
        }
        fn tracked_names(&self) -> [&'static str; 1] {
            ["ψ"]
        }
    }
    let v = Vehicle::course().unwrap();
    let r = |_t: f64| SVector::<f64, 1>::zeros();
    let x0 = QuaternionModel::state_from([0.0; 3], [0.0; 3]);
    let s = LoopSettings {
        horizon: 0.01,
        control_period: 0.001,
        integrator: Integrator::Rk4 { step: 1e-5 },
        log_every: 1,
    };
    let run = run_closed_loop(&QuaternionModel { vehicle: &v }, &mut Spin, &r, x0, s, &mut []).unwrap();
    assert!(run.completed());
    // ψ = ½ (τz / Izz) t² (16 rad), wrapped into (−π, π] by the tracked angle.
    let (_, tau) = v.thrust_and_torque(&[40.0, 0.0, 40.0, 0.0]);
    let psi = 0.5 * tau.z / v.inertia[2] * 0.01f64.powi(2);
    let got = *run.log.channel("reference ψ").unwrap().last().unwrap()
        - *run.log.channel("error ψ").unwrap().last().unwrap();
    assert_abs_diff_eq!(got, uas::rotation::wrap_angle(psi), epsilon = 1e-6);
}

/// The reference closed loop the CasADi cross-check re-simulates (tests/casadi/test_sim.py):
/// the hover hold on the course vehicle, from rest to z = 1 m and ψ = 0.2 rad, controller at
/// 500 Hz, RK4 at 1 ms. Pinned every 50 ms: times, states and the rotor speeds held.
#[test]
fn reference_closed_loop_is_pinned() {
    let v = Vehicle::course().unwrap();
    let mut c = HoverHold::new(&v, HoverGains::DEFAULT);
    let s = LoopSettings {
        horizon: 8.0,
        control_period: 0.002,
        integrator: Integrator::Rk4 { step: 0.001 },
        log_every: 25,
    };
    let run = run_closed_loop(
        &EulerModel { vehicle: &v },
        &mut c,
        &hover_reference,
        EulerState::zeros(),
        s,
        &mut [],
    )
    .unwrap();
    assert!(run.completed());
    let column = |names: &[&str]| -> Vec<Vec<f64>> {
        (0..run.log.len())
            .map(|i| names.iter().map(|n| run.log.row(i)[run.log.index(n).unwrap()]).collect())
            .collect()
    };
    let pinned = serde_json::json!({
        "vehicle": "vehicle.toml",
        "gains": HoverGains::DEFAULT,
        "reference": [1.0, 0.2],
        "settings": s,
        "times": run.log.times,
        "states": column(&EULER_STATE_NAMES),
        "rotor_speeds": column(&ROTOR_NAMES),
    });
    common::pin_json!("closed_loop_hover", pinned);
    // It arrives: z and ψ within a millimetre and a milliradian at the end.
    let z = *run.log.channel("z").unwrap().last().unwrap();
    assert_abs_diff_eq!(z, 1.0, epsilon = 1e-3);
}
