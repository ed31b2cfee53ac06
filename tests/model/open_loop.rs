//! Open-loop runs (§2.1.4, §2.2.3): real values against closed forms, stops, bad settings.

use super::*;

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
        let run =
            simulate(&BlowUp, &hold([0.0; 4]), SVector::<f64, 1>::new(1.0), 2.0, 0.01, integrator).unwrap();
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
