//! Answer key for the Control chapter (report Part III).

mod common;
use common::{assert_bad_input_with, pin_json, pin_text};

use uas::control::attitude_step::AttitudeStepStudy;
use uas::control::poles::POLE_RESOLUTION;
use uas::control::position_step::PositionStepStudy;
use uas::control::ziegler_nichols::{LoopUnderTest, TunedLoop, fly_with, oscillation};
use uas::control::*;
use uas::model::Vehicle;
use uas::sim::Eigenvalue;

use std::sync::OnceLock;

fn vehicle() -> Vehicle {
    Vehicle::course().expect("bundled vehicle is valid")
}

/// Flown once per test binary, shared by the tests that read it.
fn attitude_study() -> &'static AttitudeStepStudy {
    static STUDY: OnceLock<AttitudeStepStudy> = OnceLock::new();
    STUDY.get_or_init(|| attitude_steps(&vehicle(), &AttitudeStepProblem::bundled().unwrap()).unwrap())
}

/// Roots of the monic cubic s³ + a s² + b s + c, as the eigenvalues of its companion matrix.
fn cubic_roots(a: f64, b: f64, c: f64) -> Vec<Eigenvalue> {
    let m = nalgebra::DMatrix::from_row_slice(3, 3, &[-a, -b, -c, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    uas::sim::eigenvalues(&m).expect("a cubic's companion matrix converges")
}

fn contains_pole(poles: &[Eigenvalue], p: &Eigenvalue, tolerance: f64) -> bool {
    poles.iter().any(|q| (q.re - p.re).hypot(q.im - p.im) < tolerance)
}

/// §3.1 and §3.2: every step on both models, pinned as the book shows it and as JSON.
#[test]
fn attitude_step_answer_is_pinned() {
    let study = attitude_study();
    pin_text!("attitude_step", study.to_string());
    pin_json!("attitude_step", study);
    for r in &study.runs {
        assert!(r.run.completed(), "{} ({}): {:?}", r.step.name, r.model, r.run.outcome);
        let m = r.metrics[0].metrics.expect("a step has metrics");
        assert!(m.settling_time.is_some(), "{} ({}) settles within the run", r.step.name, r.model);
    }
}

/// The roll loop on paper: φ̈ = a_φ = K_p e + K_i ∫e − K_d φ̇, so the closed loop's poles are the
/// roots of s³ + K_d s² + K_p s + K_i; the altitude loop adds the drag D/m to K_d.
#[test]
fn the_poles_are_the_loops_on_paper() {
    let study = attitude_study();
    let (a, z) = (study.problem.attitude, study.problem.altitude);
    let v = vehicle();
    let angle_poles = cubic_roots(a.kd, a.kp, a.ki);
    let altitude_poles = cubic_roots(z.kd + v.linear_drag[2] / v.mass, z.kp, z.ki);
    for poles in &study.poles {
        assert_eq!(poles.poles.len(), 12, "3 per loop, 4 loops");
        for p in angle_poles.iter().chain(&altitude_poles) {
            assert!(
                contains_pole(&poles.poles, p, 1e-4),
                "{} model lacks the pole {p:?}: {:?}",
                poles.model,
                poles.poles
            );
        }
    }
}

/// Issue 30, class 4: at K_p = 1e12 the poles were printed wrong (imaginary parts of 4.8e5 to
/// 7.7e5 where the cubic on paper gives 1e6), the two models disagreeing. Poles the finite
/// differences do not resolve to the table's last digit are now said to be so; at K_p = 1e6
/// they are still printed, and still the paper's.
#[test]
fn poles_the_differences_cannot_resolve_are_not_printed() {
    let mut problem = AttitudeStepProblem::bundled().unwrap();
    problem.step.truncate(1);
    problem.flight.horizon = 0.1;
    for (kp, resolved) in [(1e6, true), (1e12, false)] {
        problem.attitude.kp = kp;
        let study = attitude_steps(&vehicle(), &problem).unwrap();
        let text = study.to_string();
        let a = problem.attitude;
        for poles in &study.poles {
            let said = format!("{} model: not resolved at these gains", poles.model);
            assert_eq!(
                text.contains(&said),
                !resolved,
                "K_p = {kp}: {said:?} expected {}:\n{text}",
                !resolved
            );
            if resolved {
                for p in cubic_roots(a.kd, a.kp, a.ki) {
                    assert!(
                        contains_pole(&poles.poles, &p, 1e-3),
                        "K_p = {kp}, {} model lacks {p:?}",
                        poles.model
                    );
                }
            }
        }
        assert_eq!(
            text.contains("999.9999i"),
            resolved,
            "K_p = {kp}: the table is printed only when resolved"
        );
    }
}

/// Issue 30, class 2: with a realistic inertia, [3e-3, 3e-3, 1e-2] kg m², attitude_step never
/// finished: nalgebra's eigenvalue iteration has no bound, and looped on the Jacobian at ten times
/// the difference step. The iteration is bounded now and a second step is tried; the poles are the
/// cubic's on paper.
#[test]
fn poles_of_a_realistic_inertia_are_found() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("vehicle.toml")).unwrap();
    let line = good.lines().find(|l| l.starts_with("inertia =")).expect("the inertia line");
    let path = common::scratch_dir("realistic_inertia").join("vehicle.toml");
    std::fs::write(&path, good.replace(line, "inertia = [3e-3, 3e-3, 1e-2]")).unwrap();
    let mut problem = AttitudeStepProblem::bundled().unwrap();
    problem.step.truncate(1);
    problem.flight.horizon = 0.1;
    let study = attitude_steps(&Vehicle::load(&path).unwrap(), &problem).unwrap();
    let a = problem.attitude;
    for poles in &study.poles {
        assert!(poles.disagreement <= POLE_RESOLUTION, "{} model: {}", poles.model, poles.disagreement);
        for p in cubic_roots(a.kd, a.kp, a.ki) {
            assert!(contains_pole(&poles.poles, &p, 1e-4), "{} model lacks {p:?}", poles.model);
        }
    }
}

/// The slow tail is a near pole–zero cancellation: the slow pole lies within 5 % of the PI zero
/// −K_i/K_p, so its term is a few % of the step, and what it leaves at the end of the run is the
/// error the flown steps end with (within 3e-4 of the step: the sampling and the allocation).
#[test]
fn the_slow_tail_is_a_near_pole_zero_cancellation() {
    let study = attitude_study();
    for t in &study.tails {
        assert!(
            (t.slow_pole / t.zero - 1.0).abs() < 0.05,
            "{}: pole {} zero {}",
            t.name,
            t.slow_pole,
            t.zero
        );
        assert!(t.residue > 0.01 && t.residue < 0.05, "{}: residue {}", t.name, t.residue);
    }
    for p in &study.tail_predictions {
        for r in study.runs.iter().filter(|r| r.step.name == p.step) {
            let m = r.metrics.iter().find(|c| c.channel == p.channel).and_then(|c| c.metrics).unwrap();
            let size = r.metrics[0].reference.abs();
            assert!(
                (m.steady_state_error - p.error).abs() < 3e-4 * size,
                "{} ({}): flown {}, tail {}",
                p.step,
                r.model,
                m.steady_state_error,
                p.error
            );
        }
    }
}

/// Signs: a positive roll tilts the thrust towards −y, a positive pitch towards +x (ÿ = −g φ,
/// ẍ = g θ at hover), and neither moves the heading; the yaw step moves nothing else. "Nothing"
/// is round-off: the four rotor speeds come out of a square root, so a rotor pair meant to be equal
/// can differ in the last bit (x reaches about 1e-8 m in 30 s).
#[test]
fn tilting_steps_drift_the_right_way() {
    let study = attitude_study();
    for r in &study.runs {
        match r.step.name.as_str() {
            "roll 10°" => assert!(
                r.last("y") < -100.0 && r.last("x").abs() < 1e-6,
                "{} {}: x = {}",
                r.step.name,
                r.model,
                r.last("x")
            ),
            "pitch 10°" => assert!(r.last("x") > 100.0 && r.last("y").abs() < 1e-6),
            "yaw 10°" => assert!(r.largest("x") < 1e-6 && r.largest("y") < 1e-6 && r.largest("φ") < 1e-9),
            _ => {}
        }
        if r.step.yaw == 0.0 {
            // The linear model's yaw torque is linear in Ω, the allocation's Ω² = ... is not, so a
            // roll or pitch torque leaves a second-order yaw torque the yaw PID then removes.
            assert!(r.largest("ψ") < 1e-7, "{}: ψ moved by {}", r.step.name, r.largest("ψ"));
        }
    }
}

fn tuning() -> &'static TuningStudy {
    static STUDY: OnceLock<TuningStudy> = OnceLock::new();
    STUDY.get_or_init(|| ziegler_nichols_tuning(&vehicle(), &TuningProblem::bundled().unwrap()).unwrap())
}

/// §3.1, §3.3: the automated search, both rules, and the report's values flown.
#[test]
fn ziegler_nichols_answer_is_pinned() {
    let study = tuning();
    pin_text!("ziegler_nichols", study.to_string());
    pin_json!("ziegler_nichols", study);
}

/// What the search found is marginal: a little below K_u the oscillation decays, a little above it
/// grows; and the roll loop (a double integrator under a held input) grows at every gain.
#[test]
fn the_ultimate_gain_is_marginal() {
    let problem = TuningProblem::bundled().unwrap();
    let study = tuning();
    let v = vehicle();
    for s in &study.searches {
        let test = LoopUnderTest {
            tuned: s.spec.tuned,
            step: if s.spec.tuned == TunedLoop::Roll { s.spec.step.to_radians() } else { s.spec.step },
            attitude: problem.attitude_settings(),
            settings: LoopSpec { horizon: s.spec.horizon, ..problem.flight }.settings(),
        };
        let ratio = |kp: f64| {
            oscillation(&fly_with(&v, &test, PidGains::proportional(kp)).unwrap(), s.spec.tuned.channel())
                .unwrap()
                .ratio_per_cycle
        };
        match s.found {
            UltimateGain::Found { gain, .. } => {
                assert!(ratio(0.95 * gain) < 1.0, "{}: decays below K_u", s.spec.name);
                assert!(ratio(1.05 * gain) > 1.0, "{}: grows above K_u", s.spec.name);
            }
            UltimateGain::GrowsAtEveryGain { lowest, .. } => {
                assert_eq!(s.spec.tuned, TunedLoop::Roll, "only the roll loop has no K_u");
                assert!(ratio(lowest) > 1.0 && ratio(0.5 * lowest) > 1.0);
            }
            UltimateGain::DecaysAtEveryGain { .. } => {
                panic!("{}: no search of the bundled file should decay everywhere", s.spec.name)
            }
            UltimateGain::HorizonTooShort { horizon, .. } => {
                panic!("{}: the bundled horizon of {horizon} s holds the oscillation", s.spec.name)
            }
        }
    }
}

/// The altitude loop under P control is z̈ = K_p e − (D/m) ż: stable at every gain in continuous
/// time. Sampled with period h and held, it loses about ω h / 2 of phase, which the drag's
/// (D/m) / ω makes up until K_u ≈ 2 (D/m) / h: the search finds the sample-and-hold.
#[test]
fn the_altitude_ultimate_gain_is_the_sample_and_hold() {
    let problem = TuningProblem::bundled().unwrap();
    let study = tuning();
    let v = vehicle();
    let altitude = study.searches.iter().find(|s| s.spec.tuned == TunedLoop::Altitude).unwrap();
    let UltimateGain::Found { gain, period, .. } = altitude.found else { panic!("{:?}", altitude.found) };
    let predicted = 2.0 * v.linear_drag[2] / v.mass / problem.flight.control_period;
    assert!((gain / predicted - 1.0).abs() < 0.02, "K_u = {gain}, predicted {predicted}");
    let omega = gain.sqrt();
    assert!((period - 2.0 * std::f64::consts::PI / omega).abs() < 0.02, "T_u = {period}");
}

#[test]
fn the_rules_are_the_textbook_ones() {
    assert_eq!(classic_rule(2.0, 4.0), PidGains::new(1.2, 0.6, 0.6));
    // The report's K_i = 2/T_c and K_d = T_c/8 are the classic rule's gains divided by K_p.
    let (classic, report) = (classic_rule(3.0, 5.0), report_rule(3.0, 5.0));
    assert!((classic.ki / classic.kp - report.ki).abs() < 1e-12);
    assert!((classic.kd / classic.kp - report.kd).abs() < 1e-12);
}

// ---- bad input ----

const STEPS: &str = "[loop]\nhorizon = 2.0\ncontrol_period = 0.01\nintegrator_step = 0.01\nlog_step = 0.01\n\n[attitude]\nkp = 1.5\nki = 0.1\nkd = 0.8\n\n[altitude]\nkp = 1.5\nki = 0.1\nkd = 0.8\n\n[[step]]\nname = \"roll\"\nroll = 10.0\n";

fn broken_steps(from: &str, to: &str) -> String {
    assert!(STEPS.contains(from), "the test's own file has {from:?}");
    STEPS.replacen(from, to, 1)
}

#[test]
fn a_minimal_step_file_runs() {
    let dir = common::scratch_dir("minimal_attitude_step");
    let path = dir.join("steps.toml");
    std::fs::write(&path, STEPS).unwrap();
    let out = common::run_example(
        "attitude_step",
        &["--data", path.to_str().unwrap(), "--figures", dir.to_str().unwrap()],
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn nonsense_gains_and_loops_are_refused() {
    let cases: [(&str, &str, &[&str]); 10] = [
        (
            "kp = 1.5\nki = 0.1\nkd = 0.8\n\n[altitude]",
            "kp = -1.5\nki = 0.1\nkd = 0.8\n\n[altitude]",
            &[":8: field `attitude.kp`", "a gain of at least 0"],
        ),
        (
            "ki = 0.1\nkd = 0.8\n\n[altitude]",
            "ki = nan\nkd = 0.8\n\n[altitude]",
            &[":9: field `attitude.ki`", "finite number"],
        ),
        (
            "kd = 0.8\n\n[[step]]",
            "kd = 0.8\noutput_limit = 0.0\n\n[[step]]",
            &["field `altitude.output_limit`", "greater than 0"],
        ),
        (
            "control_period = 0.01",
            "control_period = 5.0",
            &[":3: field `loop.control_period`", "at most the horizon"],
        ),
        (
            "integrator_step = 0.01",
            "integrator_step = 0.02",
            &["field `loop.integrator_step`", "at most the control period"],
        ),
        (
            "log_step = 0.01",
            "log_step = 0.015",
            &["field `loop.log_step`", "whole number of control periods"],
        ),
        ("horizon = 2.0", "horizon = 1e9", &["field `loop.control_period`", "controller updates"]),
        ("roll = 10.0", "roll = 90.0", &["field `step[0].roll`", "within ±45"]),
        // Issue 30, class 4: a step of 1e-15 measured rounding (an overshoot of 19.5 % of nothing).
        ("roll = 10.0", "roll = 1e-15", &["field `step[0].roll`", "at least 1e-6 °", "found 1e-15"]),
        ("name = \"roll\"", "name = \"\"", &["field `step[0].name`", "empty"]),
    ];
    for (from, to, expect) in cases {
        assert_bad_input_with("attitude_step", "--data", "steps.toml", &broken_steps(from, to), expect);
    }
    let twice = format!("{STEPS}\n[[step]]\nname = \"roll\"\npitch = 5.0\n");
    assert_bad_input_with(
        "attitude_step",
        "--data",
        "steps.toml",
        &twice,
        &["field `step[1].name`", "used once"],
    );
    assert_bad_input_with(
        "attitude_step",
        "--data",
        "steps.toml",
        &broken_steps("roll = 10.0", "roll = 0.0"),
        &["field `step[0]`", "at least one of"],
    );
}

/// Issue 30, class 3: with a horizon of a few periods the verdict flipped with the horizon, and
/// T_u came out as about horizon / 3 (x at 40 s: T_u = 13.06 s, where 30.46 s is right). A
/// horizon that holds fewer than MIN_PERIODS periods of T_u is said to be too short, not a result.
#[test]
fn a_search_whose_horizon_holds_few_periods_is_not_a_result() {
    let base = std::fs::read_to_string(uas::cli::bundled_data("ziegler_nichols.toml")).unwrap();
    let head = &base[..base.find("[[search]]").unwrap()];
    let search = "[[search]]\nname = \"x\"\nloop = \"x\"\nstep = 2.0\nlowest_gain = 0.0001\nhighest_gain = 1.0\nhorizon = 40.0\n";
    let path = common::scratch_dir("zn_short_horizon").join("tuning.toml");
    std::fs::write(&path, format!("{head}{search}")).unwrap();
    let study = ziegler_nichols_tuning(&vehicle(), &TuningProblem::load(&path).unwrap()).unwrap();
    let text = study.to_string();
    assert!(
        matches!(
            study.searches[0].found,
            uas::control::ziegler_nichols::UltimateGain::HorizonTooShort { .. }
        ),
        "{text}"
    );
    assert!(text.contains("not resolved: near K_p = ") && text.contains("holds only 3.1 periods"), "{text}");
    assert!(study.searches[0].flights.is_empty(), "no gains are made from an unresolved search");
}

#[test]
fn nonsense_searches_are_refused() {
    let base = std::fs::read_to_string(uas::cli::bundled_data("ziegler_nichols.toml")).unwrap();
    let first_search = base.find("[[search]]").unwrap();
    let head = &base[..first_search];
    let search = "[[search]]\nname = \"roll\"\nloop = \"roll\"\nstep = 10.0\nlowest_gain = 0.1\nhighest_gain = 100.0\nhorizon = 20.0\n";
    let cases: [(&str, &str, &[&str]); 5] = [
        ("step = 10.0", "step = 1e-12", &["field `search[0].step`", "at least 1e-6 in the step's unit"]),
        (
            "highest_gain = 100.0",
            "highest_gain = 0.01",
            &["field `search[0].highest_gain`", "above lowest_gain"],
        ),
        ("loop = \"roll\"", "loop = \"pitch\"", &["field `search[0].loop`", "unknown variant"]),
        ("horizon = 20.0", "horizon = -1.0", &["field `search[0].horizon`", "greater than 0"]),
        ("lowest_gain = 0.1", "lowest_gain = inf", &["field `search[0].lowest_gain`", "finite"]),
    ];
    for (from, to, expect) in cases {
        let text = format!("{head}{}", search.replacen(from, to, 1));
        assert_bad_input_with("ziegler_nichols", "--data", "tuning.toml", &text, expect);
    }
}

// ---- §3.3 position steps ----

fn position_study(file: &str) -> PositionStepStudy {
    position_steps(&vehicle(), &PositionStepProblem::load(uas::cli::bundled_data(file)).unwrap()).unwrap()
}

/// §3.3 with the attitude derivative on the error (Simulink's PID block), pinned, and the same
/// gains with it on the measured rate, pinned beside it.
#[test]
fn position_step_answer_is_pinned() {
    let study = position_study("position_step.toml");
    pin_text!("position_step", study.to_string());
    for r in &study.runs {
        assert!(r.run.completed(), "{} ({}, {}): {:?}", r.step.name, r.model, r.start, r.run.outcome);
        for c in &r.metrics {
            let m = c.metrics.expect("metrics");
            assert!(m.settling_time.is_some() && m.overshoot < 5.0, "{} {}: {m:?}", r.step.name, c.channel);
        }
    }
    let measured = position_study("position_step_measured_rate.toml");
    pin_text!("position_step_measured_rate", measured.to_string());
    // On the measured rate the same gains give a growing oscillation: no run settles, and most
    // leave the ±60° tilt bound within the 40 s.
    for r in &measured.runs {
        let settled = r.metrics.iter().any(|c| c.metrics.is_some_and(|m| m.settling_time.is_some()));
        assert!(!settled, "{} ({}, {}) settled on the measured rate", r.step.name, r.model, r.start);
    }
    assert!(measured.runs.iter().filter(|r| !r.run.completed()).count() > measured.runs.len() / 2);
}

/// The start rule: with every PID new at the step (the chapter's rule) the attitude derivative on
/// the error never sees the step, and x overshoots a little; with the PIDs already running it sees
/// the step, brakes at once, and x rises later without overshoot. On the measured rate the rule
/// changes nothing, so that file flies no second set.
#[test]
fn the_start_rule_changes_the_step_on_the_error_only() {
    let study = position_study("position_step.toml");
    assert_eq!(study.running_start.len(), study.problem.step.len() * 2);
    for running in &study.running_start {
        let new = study
            .runs
            .iter()
            .find(|r| {
                r.step == running.step && r.model == running.model && r.start == position_step::Start::Hover
            })
            .unwrap();
        for (a, b) in new.metrics.iter().zip(&running.metrics) {
            let (a, b) = (a.metrics.unwrap(), b.metrics.unwrap());
            assert!(
                a.overshoot > 0.5 && b.overshoot == 0.0,
                "{}: {} then {}",
                running.step.name,
                a.overshoot,
                b.overshoot
            );
            assert!(
                b.rise_time.unwrap() > a.rise_time.unwrap() + 1.0
                    && b.settling_time.unwrap() > a.settling_time.unwrap() + 3.0
            );
        }
    }
    assert!(position_study("position_step_measured_rate.toml").running_start.is_empty());
}

/// The inner loop on paper: the same poles whichever the derivative, one zero (−K_i/K_p) on the
/// measured rate and two on the error, whose bandwidth is wider.
#[test]
fn the_derivative_on_the_error_widens_the_inner_loop() {
    let study = position_study("position_step.toml");
    let [measured, error] = &study.inner_loops[..] else { panic!("two variants") };
    assert_eq!(measured.poles, error.poles);
    assert!(error.flown && !measured.flown);
    let a = study.problem.attitude;
    assert!(measured.zeros.len() == 1 && (measured.zeros[0].re + a.ki / a.kp).abs() < 1e-12);
    assert_eq!(error.zeros.len(), 2);
    assert!(
        error.bandwidth.unwrap() > 1.5 * measured.bandwidth.unwrap(),
        "{:?} vs {:?}",
        error.bandwidth,
        measured.bandwidth
    );
}

/// The dip the report attributes to not starting from hover: from hover the altitude hardly
/// moves (the tilt is compensated); dropped, it falls by metres before the loop catches it.
#[test]
fn the_dip_in_z_comes_from_the_drop() {
    use uas::control::position_step::Start;
    let study = position_study("position_step.toml");
    for r in &study.runs {
        match (r.start, r.model) {
            (Start::Hover, _) => assert!(r.lowest_z() > -0.01, "{}: {}", r.step.name, r.lowest_z()),
            (Start::Dropped, _) => assert!(r.lowest_z() < -1.0, "{}: {}", r.step.name, r.lowest_z()),
            (Start::HoverRunning, _) => panic!("{}: the running start is not among the runs", r.step.name),
        }
    }
}

#[test]
fn nonsense_position_steps_are_refused() {
    let base = std::fs::read_to_string(uas::cli::bundled_data("position_step.toml")).unwrap();
    let head = &base[..base.find("[dropped]").unwrap()];
    let tail = "[dropped]\nfree_fall = 0.5\n\n[[step]]\nname = \"x\"\nx = 2.0\n";
    let cases: [(&str, &str, &[&str]); 5] = [
        ("x = 2.0", "x = -1e-9", &["field `step[0].x`", "at least 1e-6 m", "found -1e-9"]),
        ("free_fall = 0.5", "free_fall = -0.5", &["field `dropped.free_fall`", "from 0 s"]),
        ("free_fall = 0.5", "free_fall = 1e6", &["field `dropped.free_fall`", "below the horizon"]),
        ("x = 2.0", "x = 0.0", &["field `step[0]`", "x or y not 0"]),
        ("x = 2.0", "x = 1e5", &["field `step[0].x`", "within ±100"]),
    ];
    for (from, to, expect) in cases {
        let text = format!("{head}{}", tail.replacen(from, to, 1));
        assert_bad_input_with("position_step", "--data", "steps.toml", &text, expect);
    }
    let wrong_mode =
        format!("{}{tail}", head.replacen("derivative_of = \"error\"", "derivative_of = \"setpoint\"", 1));
    assert_bad_input_with(
        "position_step",
        "--data",
        "steps.toml",
        &wrong_mode,
        &["field `attitude.derivative_of`", "unknown variant"],
    );
}

/// Issue 30, class 5: `--responses` at a folder or a device failed only after the whole answer
/// was printed; it is refused before any work, exit code 2, nothing on stdout.
#[test]
fn an_unwritable_responses_file_is_refused_first() {
    let dir = common::scratch_dir("responses_unwritable");
    for (target, expect) in [
        (dir.to_str().unwrap().to_string(), "is a folder"),
        ("/dev/full".to_string(), "is not a regular file"),
        (dir.join("missing").join("runs.json").to_str().unwrap().to_string(), "does not exist"),
    ] {
        let out = common::run_example(
            "attitude_step",
            &["--responses", &target, "--figures", dir.to_str().unwrap()],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{target}: {stderr}");
        assert!(out.stdout.is_empty(), "{target}: the answer was printed before the refusal");
        assert!(stderr.contains(expect), "{target}: {stderr}");
    }
}
