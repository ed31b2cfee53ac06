//! Answer key for the Hardware chapter (report Part VII).

mod common;
use common::{pin_json, pin_text};

use uas::hardware::firmware::flight::{REACHED, Tamper};
use uas::hardware::firmware::{FirmwareGains, firmware_in_the_loop};
use uas::hardware::mocap::{MocapProblem, synthetic_pairs};
use uas::hardware::thrust_pwm::{ThrustPwmProblem, synthetic_rows};
use uas::hardware::wire::RpytPacket;
use uas::hardware::*;

/// The rows block of the bundled log as the generator writes it.
fn synthetic_block(problem: &ThrustPwmProblem) -> String {
    let spec = problem.synthetic.expect("the bundled log is synthetic");
    synthetic_rows(&spec, &problem.firmware, &problem.vehicle)
        .iter()
        .map(|[t, p, a]| format!("  [{t:.2}, {p:.0}, {a:.4}],\n"))
        .collect()
}

/// Replaces (with `UAS_WRITE_SYNTHETIC=1`) or checks the `rows = [ … ]` blocks of a bundled
/// file, in order, against what the generator makes.
fn check_rows_blocks(file_name: &str, blocks: &[String]) {
    let path = uas::cli::bundled_data(file_name);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut out = String::new();
    let mut rest = text.as_str();
    for block in blocks {
        let start = rest.find("rows = [\n").expect("a rows block") + "rows = [\n".len();
        let end = start + rest[start..].find("]\n").expect("rows block ends");
        assert!(
            std::env::var_os("UAS_WRITE_SYNTHETIC").is_some() || &rest[start..end] == block,
            "examples/data/{file_name}: a rows block is not what its [synthetic] table makes (UAS_WRITE_SYNTHETIC=1 rewrites it)"
        );
        out.push_str(&rest[..start]);
        out.push_str(block);
        rest = &rest[end..];
    }
    out.push_str(rest);
    if std::env::var_os("UAS_WRITE_SYNTHETIC").is_some() {
        std::fs::write(&path, out).unwrap();
    }
}

/// The bundled log is exactly what its [synthetic] table makes: the page's "synthetic, made
/// from Bitcraze's map with this noise" is checked, not claimed. `UAS_WRITE_SYNTHETIC=1`
/// rewrites the rows (after a change to [synthetic]).
#[test]
fn the_bundled_thrust_log_is_what_its_generator_makes() {
    let path = uas::cli::bundled_data("thrust_pwm.toml");
    let file = uas::data::DataFile::read(&path).unwrap();
    let problem: ThrustPwmProblem = file.parse().unwrap();
    if problem.synthetic.is_none() {
        return; // a real log, put in by an instructor: nothing to make again
    }
    check_rows_blocks("thrust_pwm.toml", &[synthetic_block(&problem)]);
}

/// The same for the calibration pairs: each sample from its own `made_with` transform.
#[test]
fn the_bundled_calibration_pairs_are_what_their_generator_makes() {
    let file = uas::data::DataFile::read(uas::cli::bundled_data("mocap_calibration.toml")).unwrap();
    let problem: MocapProblem = file.parse().unwrap();
    let Some(spec) = problem.synthetic else { return }; // measured pairs: nothing to make again
    let blocks: Vec<String> = problem
        .sample
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let Some(made_with) = s.made_with else { return None };
            Some(
                synthetic_pairs(&spec, &made_with, i as u64)
                    .iter()
                    .map(|(m, w)| {
                        format!(
                            "  [{:.0}, {:.0}, {:.0}, {:.3}, {:.3}, {:.3}],\n",
                            m[0], m[1], m[2], w[0], w[1], w[2]
                        )
                    })
                    .collect(),
            )
        })
        .collect::<Option<Vec<String>>>()
        .unwrap_or_default();
    if !blocks.is_empty() {
        check_rows_blocks("mocap_calibration.toml", &blocks);
    }
}

/// §7.2: the fits, the mappings at hover and the mass (10a) implies, pinned as the book shows
/// them and as JSON for the cross-check.
#[test]
fn thrust_pwm_answer_is_pinned() {
    let (problem, samples) = ThrustPwmProblem::bundled().unwrap();
    let study = thrust_pwm(&problem, &samples).unwrap();
    pin_text!("thrust_pwm", study.to_string());
    pin_json!(
        "thrust_pwm",
        serde_json::json!({
            "linear": &study.linear.coefficients, "linear_half_widths": &study.linear.half_widths,
            "quadratic": &study.quadratic.coefficients, "quadratic_half_widths": &study.quadratic.half_widths,
            "firmware_form": &study.firmware_form.coefficients, "firmware_form_half_widths": &study.firmware_form.half_widths,
            "hover": &study.hover, "implied_mass": study.implied_mass, "firmware_mass_at_anchor": study.firmware_mass_at_anchor,
            // What else the text shows: the fits' statistics, the derived values, and the inputs
            // it echoes (the problem without its log table; the log by its size).
            "fits": { "linear": &study.linear, "quadratic": &study.quadratic, "firmware_form": &study.firmware_form },
            "log": { "samples": study.samples.time.len(), "duration": study.log_duration },
            "hover_thrust": study.hover_thrust, "implied_weight": study.implied_weight, "simulated_pwm": study.simulated_pwm,
            "firmware_slope_at_hover": study.firmware_slope_at_hover, "firmware_full_thrust": study.firmware_full_thrust,
            // The text shows the two masses in grams.
            "masses_in_grams": { "implied": 1000.0 * study.implied_mass, "firmware_at_anchor": 1000.0 * study.firmware_mass_at_anchor },
            "problem": { "vehicle": &problem.vehicle, "firmware": &problem.firmware, "report": &problem.report, "synthetic": &problem.synthetic },
        })
    );
    // The fit recovers the map the synthetic log was made from, within its own intervals.
    let f = &study.firmware_form;
    assert!((f.coefficients[0] - problem.firmware.a).abs() < f.half_widths[0]);
    assert!((f.coefficients[1] - problem.firmware.b).abs() < f.half_widths[1]);
    // The log's mass is the one the firmware map holds up at the report's hover PWM (the file says so).
    assert!((study.firmware_mass_at_anchor - problem.vehicle.mass).abs() < 1e-4);
    // (10a) solved back gives the printed c1.
    let r = problem.report;
    assert!((r.anchor_pwm - study.implied_weight * r.anchor_constant - r.hover_anchored.c1).abs() < 1e-9);
    // The first mapping cannot lift the aircraft; Bitcraze's inverse hovers exactly.
    assert!(study.hover[0].thrust_to_weight < 0.7);
    let inverse = study.hover.last().unwrap();
    assert!((inverse.thrust_to_weight - 1.0).abs() < 1e-9);
}

/// §7.1: Table 1's form from the aligned sample, the full fit finds the turned cage, and the route.
#[test]
fn mocap_calibration_answer_is_pinned() {
    let (problem, pairs, maze) = MocapProblem::bundled().unwrap();
    let study = mocap_calibration(&problem, &pairs, &maze).unwrap();
    pin_text!("mocap_calibration", study.to_string());
    let fits: Vec<_> = study
        .samples
        .iter()
        .map(|s| serde_json::json!({
            "name": s.name,
            "per_axis": s.per_axis.iter().map(|a| (&a.fit.coefficients, &a.fit.half_widths)).collect::<Vec<_>>(),
            "per_axis_rms": s.per_axis_rms, "affine": &s.affine, "rotation_needed": s.rotation_needed,
            // The transform a synthetic sample was made with, which the text prints beside the fit.
            "points": s.points, "made_with": &s.made_with,
        }))
        .collect();
    pin_json!(
        "mocap_calibration",
        serde_json::json!({
            "samples": fits, "route": &study.route,
            "route_spec": &study.problem.route, "synthetic": &study.problem.synthetic,
            "rotation_needed_ratio": uas::hardware::mocap::ROTATION_NEEDED_RATIO,
        })
    );
    // Each sample's fit lands on the transform it was made with, within its intervals (aligned)
    // or by the full fit (turned).
    let aligned = &study.samples[0];
    let truth = problem.sample[0].made_with.unwrap();
    for (a, fit) in aligned.per_axis.iter().enumerate() {
        assert!(
            (fit.fit.coefficients[0] - truth.offset[a]).abs() < fit.fit.half_widths[0] * 1.5,
            "{} offset",
            fit.axis
        );
        assert!(
            (fit.fit.coefficients[1] - truth.scale[a]).abs() < fit.fit.half_widths[1] * 1.5,
            "{} scale",
            fit.axis
        );
    }
    assert!(!aligned.rotation_needed && study.samples[1].rotation_needed);
    assert!((study.samples[1].affine.yaw - problem.sample[1].made_with.unwrap().yaw).abs() < 0.1);
    assert_eq!(study.route.first().unwrap().cell, [0, 0, 0]);
}

/// §7.2's tests on the simulated Crazyflie: both pass, with the numbers behind them.
#[test]
fn acceptance_answer_is_pinned() {
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let problem = AcceptanceProblem::load(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let study = acceptance_tests(&vehicle, &problem).unwrap();
    pin_text!("acceptance", study.to_string());
    assert!(study.hover_run.completed() && study.step_run.completed());
    assert!(study.hover.passed && study.step.passed);
    assert!(study.step.overshoot > 0.0, "the step does overshoot, as the report saw");
}

/// A flight that failed cannot pass (issue 30, class 3): zero gains never move the aircraft, huge
/// gains and a 1 s control period stop the runs early, a vanishing mass stops them at once. Each
/// printed PASS before; the stop is now a sentence in the answer.
#[test]
fn a_failed_flight_never_passes_acceptance() {
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let text = std::fs::read_to_string(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let load_edited = |edit: &dyn Fn(&mut toml::Table)| {
        let mut table: toml::Table = text.parse().unwrap();
        edit(&mut table);
        let path = common::scratch_dir("failed_acceptance").join("acceptance.toml");
        std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
        AcceptanceProblem::load(&path)
    };
    let edited = |edit: &dyn Fn(&mut toml::Table)| load_edited(edit).unwrap();
    let gains = |v: f64| {
        move |t: &mut toml::Table| {
            let g = t.get_mut("gains").unwrap().as_table_mut().unwrap();
            for k in ["kp", "kd", "ki"] {
                g.insert(k.into(), toml::Value::try_from([v, v, v]).unwrap());
            }
        }
    };
    let slow = |t: &mut toml::Table| {
        let l = t.get_mut("loop").unwrap().as_table_mut().unwrap();
        for k in ["control_period", "integrator_step", "log_step"] {
            l.insert(k.into(), toml::Value::Float(1.0));
        }
    };
    let cases: Vec<(&str, AcceptanceProblem, f64)> = vec![
        ("zero gains", edited(&gains(0.0)), vehicle.mass),
        ("gains 1000", edited(&gains(1000.0)), vehicle.mass),
        ("a mass of 1e-15 kg", edited(&|_| {}), 1e-15),
        // The step is flown from an exact hover: it passed beside a hover that failed.
        (
            "a hover radius of 1 mm",
            edited(&|t| {
                t.get_mut("hover")
                    .unwrap()
                    .as_table_mut()
                    .unwrap()
                    .insert("radius".into(), toml::Value::Float(0.001));
            }),
            vehicle.mass,
        ),
    ];
    // A 1 s control period logs a sample a second: too few for the judges, refused where it is read
    // (it stopped on gimbal lock and passed, before).
    let e = load_edited(&slow).err().expect("a 1 s log step is refused").to_string();
    assert!(e.contains("field `loop.log_step`") && e.contains("a coarse log hides an overshoot"), "{e}");
    for (name, problem, mass) in cases {
        let mut v = vehicle.clone();
        v.mass = mass;
        let study = acceptance_tests(&v, &problem).unwrap();
        assert!(!study.step.passed, "{name}: the step passes:\n{study}");
        let stopped = !study.hover_run.completed() || !study.step_run.completed();
        let text = study.to_string();
        assert!(
            !stopped || text.contains("the flight stopped at t = "),
            "{name}: the stop is not said:\n{text}"
        );
        assert!(!text.contains("Stopped {"), "{name}: Rust debug text in the answer:\n{text}");
        if !study.hover.passed {
            assert!(
                text.contains("cannot pass while the hover test fails"),
                "{name}: the reason is not said:\n{text}"
            );
        }
    }
}

/// Issue 30, class 3: a hover 1e-15 m above the start passed, the aircraft never off the floor:
/// the hover window must not reach it.
#[test]
fn a_hover_on_the_floor_is_refused() {
    let text = std::fs::read_to_string(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let from = "height = 1.0 ";
    assert!(text.contains(from));
    let path = common::scratch_dir("floor_hover").join("acceptance.toml");
    std::fs::write(&path, text.replacen(from, "height = 1e-15 ", 1)).unwrap();
    let e = AcceptanceProblem::load(&path).err().expect("refused").to_string();
    let line = text.lines().position(|l| l.starts_with(from)).unwrap() + 1;
    assert!(e.contains(&format!("acceptance.toml:{line}: field `hover.height`")), "{e}");
    assert!(e.contains("above the window's radius 0.1 m") && e.contains("found 1e-15 m"), "{e}");
}

/// Issue 30, class 3: a log step of 10 s passed both tests ("rise time 0.00 s"), and a step of
/// 1e-9 m passed the overshoot test; both are refused where they are read.
#[test]
fn a_coarse_log_or_a_step_smaller_than_its_overshoot_is_refused() {
    let text = std::fs::read_to_string(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let line = |prefix: &str| text.lines().position(|l| l.starts_with(prefix)).unwrap() + 1;
    for (from, to, field, expect) in [
        ("log_step = 0.01", "log_step = 10.0", "loop.log_step", "at most 0.1 s"),
        ("x = 1.0 ", "x = 1e-9 ", "step.x", "larger than the overshoot it may have (0.3 m)"),
    ] {
        assert!(text.contains(from), "{from}");
        let path = common::scratch_dir("coarse_acceptance").join("acceptance.toml");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        let e = AcceptanceProblem::load(&path).err().expect("refused").to_string();
        assert!(e.contains(&format!("acceptance.toml:{}: field `{field}`", line(from))), "{e}");
        assert!(e.contains(expect), "{e}");
    }
}

/// The judges on logs made by hand: a hover that leaves the band too often fails, a step that
/// overshoots by more than allowed fails, and the numbers say by how much.
#[test]
fn the_judges_fail_what_they_should() {
    let times: Vec<f64> = (0..=200).map(|k| k as f64 * 0.1).collect();
    let wobble: Vec<f64> = times.iter().map(|t| 1.0 + 0.12 * (t * 0.7).sin()).collect();
    let zeros = vec![0.0; times.len()];
    let v = judge_hover(&times, [&zeros, &zeros, &wobble], [0.0, 0.0, 1.0], 0.1, 10.0);
    assert!(!v.passed && v.entered.is_none() && (v.worst_axis_error - 0.12).abs() < 1e-3, "{v:?}");
    let calm: Vec<f64> = times.iter().map(|t| 1.0 + 0.05 * (t * 0.7).sin()).collect();
    let v = judge_hover(&times, [&zeros, &zeros, &calm], [0.0, 0.0, 1.0], 0.1, 10.0);
    assert!(v.passed && v.entered == Some(0.0) && v.share_outside == 0.0, "{v:?}");
    let step: Vec<f64> = times.iter().map(|&t| 1.0 - (-t).exp() * (3.0 * t).cos()).collect();
    let v = judge_step(&times, &step, 1.0, 0.3);
    let peak = step.iter().copied().fold(f64::MIN, f64::max) - 1.0;
    assert!(!v.passed && (v.overshoot - peak).abs() < 1e-12 && peak > 0.3, "{v:?}");
}

/// Bad logs are refused with their line and what was expected (issue 12's list).
#[test]
fn bad_thrust_logs_are_refused_with_their_line() {
    // The bundled file's layout, not its values: its log's second row is edited, whatever the
    // generator (or an instructor's real log) put there.
    let good = std::fs::read_to_string(uas::cli::bundled_data("thrust_pwm.toml")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let line_of = |needle: &str| lines.iter().position(|l| l.contains(needle)).unwrap() + 1;
    let second = line_of("rows = [") + 1; // the 0-based index of the log's second row
    let cells = |i: usize| -> Vec<&str> {
        lines[i]
            .trim()
            .trim_start_matches('[')
            .trim_end_matches(',')
            .trim_end_matches(']')
            .split(',')
            .map(str::trim)
            .collect()
    };
    let (first, row) = (cells(second - 1), cells(second));
    let with_row = |new_row: String| {
        let mut edited: Vec<&str> = lines.clone();
        edited[second] = &new_row;
        edited.join("\n") + "\n"
    };
    let cases = [
        (
            good.replace("columns = [\"time\", \"pwm\", \"acc_z\"]", "columns = [\"time\", \"pwm\"]"),
            line_of("columns ="),
            "column named `acc_z`",
        ),
        (
            with_row(format!("  [{}, {}, {}],", first[0], row[1], row[2])),
            second + 1,
            "expected time to increase",
        ),
        (with_row(format!("  [{}, {}, 19.0],", row[0], row[1])), second + 1, "full thrust"),
        (with_row(format!("  [{}, {}],", row[0], row[1])), second + 1, "expected 3 numbers"),
        // Issue 30, class 5: a mass of 1e-12 kg was blamed on the samples, with no file; one of
        // 100 kg on the first row.
        (good.replacen("mass = 0.0355", "mass = 1e-12", 1), line_of("mass ="), "field `vehicle.mass`"),
        (good.replacen("mass = 0.0355", "mass = 100.0", 1), line_of("mass ="), "check the mass is in kg"),
        // Every row at the first row's PWM and acceleration: nothing for a quadratic to fit.
        (
            lines
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    if l.starts_with("  [") && i > second - 1 {
                        let c = cells(i);
                        format!("  [{}, {}, {}],\n", c[0], first[1], first[2])
                    } else {
                        format!("{l}\n")
                    }
                })
                .collect(),
            line_of("rows = ["),
            "found 1 PWM values and 1 thrusts",
        ),
    ];
    for (text, line, expected) in cases {
        let file = uas::data::DataFile::from_text("bad.toml", text);
        let problem: ThrustPwmProblem = file.parse().unwrap();
        let path = common::scratch_dir("bad_thrust").join("bad.toml");
        std::fs::write(&path, file.text()).unwrap();
        let e = ThrustPwmProblem::load(&path).unwrap_err().to_string();
        assert!(e.contains(&format!("bad.toml:{line}:")) && e.contains(expected), "{e}");
        let _ = problem;
    }
    let few: String = good
        .lines()
        .filter(|l| !l.starts_with("  [") || l.starts_with("  [0.00") || l.starts_with("  [0.10"))
        .map(|l| format!("{l}\n"))
        .collect();
    let path = common::scratch_dir("few_thrust").join("few.toml");
    std::fs::write(&path, few).unwrap();
    let e = ThrustPwmProblem::load(&path).unwrap_err().to_string();
    assert!(e.contains("few.toml:") && e.contains("expected from 4"), "{e}");
}

/// The crazyflie example's dry run, through the library: the plan flown on the simulated
/// aircraft and the setpoints sent at 50 Hz, summarised (the example prints all of them). The
/// stream is read as the firmware would: it starts and ends on the floor, inside the cage, never
/// below the idle thrust in the air, and cuts the motors only on the ground.
#[test]
fn crazyflie_dry_run_is_pinned() {
    use uas::hardware::flight_plan::Phase;
    use uas::hardware::pilot::{AIRBORNE_MIN_THRUST, MOTORS_OFF};
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let gains = AcceptanceProblem::load(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let (thrust, _) = ThrustPwmProblem::bundled().unwrap();
    let (problem, pairs, maze) = MocapProblem::bundled().unwrap();
    let route = mocap_calibration(&problem, &pairs, &maze).unwrap().route;
    let plan = FlightPlan::from_route(&route, 3.0, &FlightPlanProblem::bundled().unwrap()).unwrap();
    let run = dry_run(&vehicle, &gains, thrust.firmware, &plan, 50.0).unwrap();
    let s = &run.setpoints;
    let f = |v: f64, d: usize| uas::fixed::fixed(v, d);
    let mut text = format!(
        "{} setpoints, 50 per second: {} waypoints, the landing ramp from t = {} s, touchdown at t = {} s\n",
        s.len(),
        plan.waypoints.len(),
        f(plan.landing_start(), 2),
        f(run.touchdown, 2)
    );
    if let Some(p) = plan.report_landing {
        text += &format!(
            "the report's landing point ({}, {}, {}) m, {} m above the floor: left out, the plan ramps down to the floor\n",
            f(p[0], 3),
            f(p[1], 3),
            f(p[2], 3),
            f(p[2] - plan.floor(), 3)
        );
    }
    text += "  t [s]    wp  z [m] roll [°] pitch [°] yaw [°/s] thrust\n";
    let line = |p: &uas::hardware::TimedSetpoint| {
        let c = p.setpoint;
        format!(
            "{:>7} {:>5} {:>6} {:>8} {:>8} {:>8} {:>6}\n",
            f(p.time, 2),
            p.phase.to_string(),
            f(p.position[2], 3),
            f(c.roll as f64, 3),
            f(c.pitch as f64, 3),
            f(c.yaw_rate as f64, 3),
            c.thrust
        )
    };
    for p in s.iter().step_by(150) {
        text += &line(p);
    }
    text += "...\n";
    for p in &s[s.len() - 3..] {
        text += &line(p);
    }
    let airborne = &s[..s.len() - 1];
    let max = |g: fn(&CrazyflieSetpoint) -> f32| {
        airborne.iter().map(|p| g(&p.setpoint).abs()).fold(0.0f32, f32::max)
    };
    let (lo, hi) = (
        airborne.iter().map(|p| p.setpoint.thrust).min().unwrap(),
        airborne.iter().map(|p| p.setpoint.thrust).max().unwrap(),
    );
    let (zlo, zhi) =
        s.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.position[2]), b.max(p.position[2])));
    text += &format!(
        "in the air: largest |roll| {}°, |pitch| {}°, thrust {lo}..{hi}; height {} to {} m\n",
        f(max(|c| c.roll) as f64, 3),
        f(max(|c| c.pitch) as f64, 3),
        f(zlo, 3),
        f(zhi, 3)
    );
    pin_text!("crazyflie_dry_run", text);

    let (first, last) = (s[0], s[s.len() - 1]);
    assert_eq!(
        (first.phase, first.position),
        (Phase::Waypoint(0), plan.take_off()),
        "starts on the floor under the first waypoint"
    );
    assert_eq!((last.phase, last.setpoint), (Phase::Landed, MOTORS_OFF), "ends with the motors cut");
    assert!(
        last.position[2] <= plan.floor() + plan.landing.touchdown_height,
        "cut on the ground, at z = {}",
        last.position[2]
    );
    for p in airborne {
        assert!(
            p.setpoint.thrust >= AIRBORNE_MIN_THRUST,
            "thrust {} in the air at t = {} s",
            p.setpoint.thrust,
            p.time
        );
        assert!(p.phase != Phase::Landed && plan.inside(p.position), "{p:?}");
    }
    assert!(s.windows(2).all(|w| (w[1].time - w[0].time - 0.02).abs() < 1e-9), "one setpoint every 20 ms");
    assert!(
        run.touchdown > plan.ramp_end() - 1.0 && run.touchdown < plan.deadline(),
        "touchdown at {} s",
        run.touchdown
    );
}

/// The report's aircraft (`crazyflie-with-markers.toml`, flown by acceptance, hoops and the dry
/// run) weighs what Bitcraze's map holds up at the report's measured hover PWM, the Thrust to
/// PWM page's answer; it is the bare airframe otherwise, its inertia scaled with the mass.
#[test]
fn the_report_aircraft_weighs_what_its_hover_pwm_holds_up() {
    let marked = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let bare = uas::model::Vehicle::bundled("crazyflie.toml").unwrap();
    let (problem, samples) = ThrustPwmProblem::bundled().unwrap();
    let held = thrust_pwm(&problem, &samples).unwrap().firmware_mass_at_anchor;
    assert!((marked.mass - held).abs() < 5e-5, "{} kg in the file, the map holds up {held} kg", marked.mass);
    assert!((problem.vehicle.mass - marked.mass).abs() < 1e-12, "the thrust log is read with the same mass");
    let ratio = marked.mass / bare.mass;
    for a in 0..3 {
        assert!(
            (marked.inertia[a] / bare.inertia[a] - ratio).abs() < 1e-4,
            "inertia {a}: {:?} vs {:?}",
            marked.inertia,
            bare.inertia
        );
    }
    assert_eq!(
        (marked.thrust_coefficient, marked.arm_length, marked.max_rotor_speed, marked.rotors, marked.gravity),
        (bare.thrust_coefficient, bare.arm_length, bare.max_rotor_speed, bare.rotors, bare.gravity)
    );
}

/// A plan that leaves the cage is refused before take-off, with its first point outside and the
/// line of `[cage]`: a cage 1 m lower than the route's top floor.
#[test]
fn a_plan_outside_the_cage_is_refused_before_take_off() {
    let text = std::fs::read_to_string(uas::cli::bundled_data("flight_plan.toml")).unwrap();
    let mut table: toml::Table = text.parse().unwrap();
    let cage = table.get_mut("cage").and_then(|c| c.as_table_mut()).unwrap();
    let top = cage["max"].as_array().unwrap()[2].as_float().unwrap();
    let max: Vec<toml::Value> =
        cage["max"].as_array().unwrap()[..2].iter().cloned().chain([toml::Value::Float(top - 1.0)]).collect();
    cage.insert("max".into(), toml::Value::Array(max));
    let path = common::scratch_dir("low_cage").join("flight_plan.toml");
    let written = toml::to_string(&table).unwrap();
    std::fs::write(&path, &written).unwrap();
    let cage_line = written.lines().position(|l| l.trim() == "[cage]").unwrap() + 1;
    let (problem, pairs, maze) = MocapProblem::bundled().unwrap();
    let route = mocap_calibration(&problem, &pairs, &maze).unwrap().route;
    let e = FlightPlan::from_route(&route, 3.0, &FlightPlanProblem::load(&path).unwrap())
        .unwrap_err()
        .to_string();
    let top_floor = route.iter().position(|w| w.position[2] > top - 1.0 - 0.2).unwrap();
    assert!(
        e.contains(&format!("flight_plan.toml:{cage_line}: field `cage`: the flight plan leaves the cage")),
        "{e}"
    );
    assert!(e.contains(&format!("waypoint {top_floor} at")) && e.contains("outside z ∈"), "{e}");
}

/// The hoops file's text with `edit` applied to its parsed table, in a scratch folder beside
/// the files it names (so a test does not depend on the bundled values it does not change).
fn hoops_file(test: &str, edit: impl FnOnce(&mut toml::Table)) -> std::path::PathBuf {
    let dir = common::scratch_dir(test);
    for name in ["min_snap_hoops.toml", "acceptance.toml"] {
        std::fs::copy(uas::cli::bundled_data(name), dir.join(name)).unwrap();
    }
    let mut table: toml::Table =
        std::fs::read_to_string(uas::cli::bundled_data("hoops.toml")).unwrap().parse().unwrap();
    edit(&mut table);
    let path = dir.join("hoops.toml");
    std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
    path
}

fn hoop_tables(table: &mut toml::Table) -> &mut Vec<toml::Value> {
    table.get_mut("hoop").and_then(|h| h.as_array_mut()).expect("[[hoop]] tables")
}

/// §7.3 through its entry point: the plan and both flights go through every hoop without
/// touching a rim; feed-forward keeps the aircraft on the trajectory, the position reference
/// alone (the report's model) lags it by far more.
#[test]
fn hoops_answer_is_pinned() {
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let mission = HoopsProblem::load(uas::cli::bundled_data("hoops.toml")).unwrap();
    let study = hoops_flight(&vehicle, &mission).unwrap();
    pin_text!("hoops", study.to_string());
    let records = |r: &[uas::world::HoopRecord]| -> Vec<serde_json::Value> {
        r.iter().map(|h| serde_json::json!({ "smallest": h.smallest, "crossings": h.crossings })).collect()
    };
    pin_json!(
        "hoops",
        serde_json::json!({
            "planned": records(&study.planned),
            "flights": study.flights.iter().map(|f| serde_json::json!({
                "feed_forward": f.feed_forward, "hoops": records(&f.hoops), "largest_error": f.largest_error,
                "contact": f.contact, "run": f.flight.run.summary(),
            })).collect::<Vec<_>>(),
            // The inputs the text echoes: the problem, the hoops placed (unit normals, as shown),
            // when the plan is at each centre, and the trajectory's time span.
            "problem": &study.problem,
            "hoops": study.hoops.iter().map(|h| { let n = h.unit_normal(); serde_json::json!({
                "name": h.name, "centre": h.centre, "unit_normal": [n.x, n.y, n.z], "radius": h.radius, "tube": h.tube,
            })}).collect::<Vec<_>>(),
            "hoop_times": &study.hoop_times,
            "trajectory_duration": study.trajectory.duration(),
        })
    );
    let radius = study.problem.vehicle_radius;
    for (hoop, (record, time)) in study.hoops.iter().zip(study.planned.iter().zip(&study.hoop_times)) {
        let pass = record.passed(hoop, radius).unwrap_or_else(|| panic!("the plan misses {}", hoop.name));
        assert!(
            pass.radial < 0.01 && (pass.time - time).abs() < 0.6,
            "the plan passes {} at t = {} s, {} m off centre",
            hoop.name,
            pass.time,
            pass.radial
        );
    }
    for f in &study.flights {
        assert!(f.flight.run.completed() && f.contact.is_none(), "{}: {:?}", f.name, f.flight.run.outcome);
        for (hoop, record) in study.hoops.iter().zip(&f.hoops) {
            assert!(record.passed(hoop, radius).is_some(), "{} misses {}", f.name, hoop.name);
        }
    }
    let (lagging, tracked) = (study.flights[0].largest_error.0, study.flights[1].largest_error.0);
    assert!(!study.flights[0].feed_forward && study.flights[1].feed_forward);
    assert!(
        tracked < 0.05 && lagging > 10.0 * tracked,
        "largest distances: position only {lagging} m, feed-forward {tracked} m"
    );
}

/// A hoop too small for the aircraft is hit: the watch reports the rim and the flight ends
/// there, a result the page explains rather than a crash of the program.
#[test]
fn a_rim_in_the_way_ends_the_flight_at_the_hoop() {
    let path = hoops_file("hoops_small", |t| {
        let hoop = hoop_tables(t)[1].as_table_mut().unwrap();
        hoop.insert("radius".into(), toml::Value::Float(0.08));
    });
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let study = hoops_flight(&vehicle, &HoopsProblem::load(&path).unwrap()).unwrap();
    for f in &study.flights {
        let (hoop, t, _) = f.contact.unwrap_or_else(|| panic!("{} flies through an 8 cm hoop", f.name));
        assert_eq!(study.hoops[hoop].name, "hoop 2", "{}", f.name);
        assert!(matches!(f.flight.run.outcome, uas::sim::Outcome::Stopped { .. }), "{}", f.name);
        assert!(t > study.hoop_times[0] && t < study.hoop_times[2], "{} hits hoop 2 at t = {t} s", f.name);
    }
    assert!(study.to_string().contains("contact with a rim: hoop 2 at t = "));
}

/// Hoop files that cannot be flown are refused with the field to change.
#[test]
fn bad_hoop_files_are_refused_with_their_field() {
    type Edit = Box<dyn FnOnce(&mut toml::Table)>;
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "waypoint",
            Box::new(|t| {
                hoop_tables(t)[0].as_table_mut().unwrap().insert("waypoint".into(), toml::Value::Integer(42));
            }),
            "expected the number (1 to 7) of a waypoint",
        ),
        (
            "normal",
            Box::new(|t| {
                hoop_tables(t)[2]
                    .as_table_mut()
                    .unwrap()
                    .insert("normal".into(), toml::Value::try_from([0.0, 0.0, 0.0]).unwrap());
            }),
            "found a zero vector",
        ),
        (
            "tube",
            Box::new(|t| {
                hoop_tables(t)[3].as_table_mut().unwrap().insert("tube".into(), toml::Value::Float(0.3));
            }),
            "expected a tube thinner than the rim's radius",
        ),
        (
            "degree",
            Box::new(|t| {
                t.insert("degree".into(), toml::Value::Integer(7));
            }),
            "no solution at degree 7",
        ),
        (
            "degree",
            Box::new(|t| {
                t.insert("degree".into(), toml::Value::Integer(1000));
            }),
            "expected 1 to 30 (the polynomial degree)",
        ),
        (
            "names",
            Box::new(|t| {
                let h = hoop_tables(t);
                let first = h[0].clone();
                h[1] = first;
            }),
            "hoop 1",
        ),
    ];
    for (i, (what, edit, expected)) in cases.into_iter().enumerate() {
        let path = hoops_file(&format!("bad_hoops_{i}"), edit);
        let e = HoopsProblem::load(&path).unwrap_err().to_string();
        assert!(e.starts_with(&path.display().to_string()) && e.contains(expected), "{what}: {e}");
    }
}

/// The dry run's plan with the firmware in the loop: our pilot's setpoints through the wire
/// conventions into the ported firmware controller, flying the simulated report aircraft.
fn firmware_flight(
    tamper: Tamper,
    motor_time_constant: Option<f32>,
) -> uas::hardware::firmware::FirmwareFlight {
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let gains = AcceptanceProblem::load(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let (thrust, _) = ThrustPwmProblem::bundled().unwrap();
    let (problem, pairs, maze) = MocapProblem::bundled().unwrap();
    let route = mocap_calibration(&problem, &pairs, &maze).unwrap().route;
    let plan = FlightPlan::from_route(&route, 3.0, &FlightPlanProblem::bundled().unwrap()).unwrap();
    let mut firmware = FirmwareGains::bundled().unwrap();
    if let Some(tau) = motor_time_constant {
        firmware.motors.time_constant = tau;
    }
    firmware_in_the_loop(&vehicle, &gains, thrust.firmware, &firmware, &plan, 50.0, tamper).unwrap()
}

fn flew_the_route(f: &uas::hardware::firmware::FirmwareFlight) -> bool {
    f.touchdown.is_some()
        && f.end_of_hold.len() == 17
        && f.reached(REACHED) == 17
        && f.final_yaw.abs() < 0.5
        && f.largest_yaw <= f.initial_yaw + 0.5
}

#[test]
fn the_firmware_in_the_loop_flies_the_route() {
    let f = firmware_flight(Tamper::NONE, None);
    pin_text!("crazyflie_firmware_in_the_loop", f.to_string());
    assert!(flew_the_route(&f), "{f}");
}

/// One step of the ported firmware, for the independent re-simulation of
/// tests/casadi/test_firmware.py: the hovering report aircraft given a roll, a (legacy) pitch
/// and a yaw rate at its hover thrust, held for a second.
#[test]
fn a_step_of_the_firmware_is_pinned_for_the_cross_check() {
    use uas::hardware::firmware::step::firmware_step;
    use uas::hardware::wire::FirmwareSetpoint;
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let (thrust, _) = ThrustPwmProblem::bundled().unwrap();
    let hover = thrust.firmware.pwm_for(vehicle.mass * vehicle.gravity).unwrap().round() as f32;
    let setpoint = FirmwareSetpoint { roll: 10.0, pitch: -5.0, yaw_rate: 30.0, thrust: hover };
    let step = firmware_step(
        &vehicle,
        thrust.firmware,
        &FirmwareGains::bundled().unwrap(),
        setpoint,
        [0.0, 0.0, 1.0],
        1.0,
    )
    .unwrap();
    let log = &step.run.log;
    let deg = |n: &str| log.channel(n).unwrap().iter().map(|v| v.to_degrees()).collect::<Vec<f64>>();
    pin_json!(
        "crazyflie_firmware_step",
        serde_json::json!({
            "vehicle": "crazyflie-with-markers.toml", "firmware": "crazyflie_firmware.toml", "thrust_map": "thrust_pwm.toml",
            "setpoint": step.setpoint, "duration": step.duration, "start": step.start, "times": log.times,
            "roll": deg("φ"), "pitch": deg("θ"), "yaw": deg("ψ"),
            "rate_x": deg("ωx"), "rate_y": deg("ωy"), "rate_z": deg("ωz"), "z": log.channel("z").unwrap(),
        })
    );
    // The position controller: from rest at 1 m, a setpoint 0.5 m ahead, 0.3 m left, 0.2 m up.
    let run = uas::hardware::firmware::step::firmware_position_step(
        &vehicle,
        thrust.firmware,
        &FirmwareGains::bundled().unwrap(),
        [0.5, 0.3, 1.2],
        [0.0, 0.0, 1.0],
        3.0,
    )
    .unwrap();
    let l = &run.log;
    let ch = |n: &str| l.channel(n).unwrap();
    let degs = |n: &str| ch(n).iter().map(|v| v.to_degrees()).collect::<Vec<f64>>();
    pin_json!(
        "crazyflie_firmware_position_step",
        serde_json::json!({
            "vehicle": "crazyflie-with-markers.toml", "firmware": "crazyflie_firmware.toml", "thrust_map": "thrust_pwm.toml",
            "target": [0.5, 0.3, 1.2], "yaw": 0.0, "start": [0.0, 0.0, 1.0], "duration": 3.0, "times": l.times,
            "x": ch("x"), "y": ch("y"), "z": ch("z"), "vx": ch("vx"), "vy": ch("vy"), "vz": ch("vz"),
            "roll": degs("φ"), "pitch": degs("θ"), "yaw_angle": degs("ψ"),
        })
    );
    let last = l.times.len() - 1;
    assert!(ch("x")[last] > 0.3 && ch("y")[last] > 0.15 && ch("z")[last] > 1.05, "moves toward the setpoint");
    // What the firmware is asked for, in our terms: φ = roll, θ = −(legacy pitch), ψ̇ = yaw rate.
    let (roll, pitch, yaw) = (deg("φ"), deg("θ"), deg("ψ"));
    let end = roll.len() - 1;
    assert!(
        (roll[end] - 10.0).abs() < 1.0 && (pitch[end] - 5.0).abs() < 1.0,
        "ends at φ {} θ {}",
        roll[end],
        pitch[end]
    );
    assert!(yaw[end] > 15.0 && yaw[end] < 30.0, "yaw after a second of 30°/s: {}", yaw[end]);
}

/// Either sign error of earlier editions, put back on our side of the wire, and one on the
/// library's side, spoil the flight: the route is not flown, or the aircraft turns away.
#[test]
fn a_sign_error_anywhere_in_the_chain_spoils_the_flight() {
    let old_pitch = firmware_flight(
        Tamper { arguments: |s| CrazyflieSetpoint { pitch: -s.pitch, ..s }, packet: |p| p },
        None,
    );
    assert!(
        !flew_the_route(&old_pitch) && old_pitch.touchdown.is_none(),
        "pitch negated twice still flies: {old_pitch}"
    );
    let old_yaw = firmware_flight(
        Tamper { arguments: |s| CrazyflieSetpoint { yaw_rate: -s.yaw_rate, ..s }, packet: |p| p },
        None,
    );
    assert!(
        !flew_the_route(&old_yaw) && old_yaw.largest_yaw > 90.0,
        "yaw rate not inverted still faces +x: {old_yaw}"
    );
    // A library that stopped negating the pitch.
    let library =
        firmware_flight(Tamper { arguments: |s| s, packet: |p| RpytPacket { pitch: -p.pitch, ..p } }, None);
    assert!(!flew_the_route(&library), "{library}");
}

/// The firmware's rate PIDs need the motors' lag: with instant rotors the rate loop's derivative
/// at 500 Hz is unstable and the flight stops; from 5 ms to 20 ms the route is flown alike.
#[test]
fn the_firmware_needs_the_motors_lag() {
    let instant = firmware_flight(Tamper::NONE, Some(0.0));
    assert!(instant.touchdown.is_none() && instant.end_of_hold.len() < 3, "{instant}");
    for tau in [0.005, 0.01] {
        let f = firmware_flight(Tamper::NONE, Some(tau));
        assert!(flew_the_route(&f), "τ = {tau} s: {f}");
    }
}

/// Report §7.1 as the report flew it, through its entry point: the onboard position controller
/// against our cascade, both with the ported firmware on the simulated report aircraft.
#[test]
fn onboard_vs_cascade_is_pinned() {
    let vehicle = uas::model::Vehicle::bundled("crazyflie-with-markers.toml").unwrap();
    let gains = AcceptanceProblem::load(uas::cli::bundled_data("acceptance.toml")).unwrap();
    let (thrust, _) = ThrustPwmProblem::bundled().unwrap();
    let (problem, pairs, maze) = MocapProblem::bundled().unwrap();
    let mocap = mocap_calibration(&problem, &pairs, &maze).unwrap();
    let plan = FlightPlan::from_route(&mocap.route, 3.0, &FlightPlanProblem::bundled().unwrap()).unwrap();
    let study = onboard_vs_cascade(
        &vehicle,
        &gains,
        thrust.firmware,
        &FirmwareGains::bundled().unwrap(),
        &plan,
        50.0,
        &maze,
        &mocap,
    )
    .unwrap();
    pin_text!("onboard_vs_cascade", study.to_string());
    let (onboard, cascade) = (&study.runs[0], &study.runs[1]);
    // Both land; ours settles at every waypoint within its hold, the onboard controller, capped
    // at its velocity limit, not on the long legs; ours stays farther from the walls.
    assert!(onboard.flight.touchdown.is_some() && cascade.flight.touchdown.is_some());
    assert!(cascade.settling.iter().all(Option::is_some) && onboard.settling.iter().any(Option::is_none));
    assert!(cascade.smallest_clearance.0 > onboard.smallest_clearance.0);
    assert!(cascade.largest_deviation.0 < onboard.largest_deviation.0);
    // The cascade run is the firmware-in-the-loop flight pinned above, measured again.
    assert_eq!(cascade.flight.end_of_hold, firmware_flight(Tamper::NONE, None).end_of_hold);
}

/// Issue 30, class 5: map points all in one plane reached the fit, whose error ("the data
/// cannot separate the coefficients") named no file or line; they are refused at their rows.
#[test]
fn map_points_in_one_plane_are_refused_at_their_rows() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("mocap_calibration.toml")).unwrap();
    // Every map point moved to the layer z = 2: a plane.
    let flat: String = good
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l
                .trim()
                .trim_start_matches('[')
                .trim_end_matches(',')
                .trim_end_matches(']')
                .split(',')
                .collect();
            if l.starts_with("  [") && cells.len() == 6 {
                format!("  [{}, {}, 2, {}],\n", cells[0].trim(), cells[1].trim(), cells[3..].join(",").trim())
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    assert_ne!(flat, good, "the bundled rows were found");
    let path = common::scratch_dir("mocap_plane").join("plane.toml");
    std::fs::write(&path, &flat).unwrap();
    let e = MocapProblem::load(&path).err().expect("refused").to_string();
    let line = good.lines().position(|l| l.starts_with("rows = [")).unwrap() + 1;
    assert!(e.contains(&format!("plane.toml:{line}: field `sample[0].log.rows`")), "{e}");
    assert!(e.contains("do not all lie in one plane"), "{e}");
}

/// Issue 30, class 6: a horizon shorter than the plan flew no hoop and said only "not through";
/// it is refused at `loop.horizon`, as aggressive_maze does.
#[test]
fn a_hoops_plan_past_the_horizon_is_refused() {
    let data = uas::cli::bundled_data("hoops.toml");
    let folder = data.parent().unwrap();
    let mut text = std::fs::read_to_string(&data).unwrap();
    for name in ["min_snap_hoops.toml", "acceptance.toml"] {
        let quoted = format!("{name:?}");
        assert!(text.contains(&quoted), "hoops.toml names {name}");
        text = text.replace(&quoted, &format!("{:?}", folder.join(name)));
    }
    let from = text.lines().find(|l| l.starts_with("horizon =")).expect("a horizon").to_string();
    let line = text.lines().position(|l| l == from).unwrap() + 1;
    let path = common::scratch_dir("hoops_short_horizon").join("hoops.toml");
    std::fs::write(&path, text.replace(&from, "horizon = 10.0")).unwrap();
    let e = HoopsProblem::load(&path).err().expect("refused").to_string();
    assert!(e.contains(&format!("hoops.toml:{line}: field `loop.horizon`")), "{e}");
    assert!(e.contains("found 10 s while the trajectory of") && e.contains("to 29.5 s"), "{e}");
}

/// Issue 30, class 6: the calibration's maze was read from examples/data/ whatever folder its
/// file was in, so a maze edited beside a copy was silently ignored; it is read beside the file.
#[test]
fn the_calibration_reads_the_maze_beside_its_file() {
    let dir = common::scratch_dir("mocap_own_maze");
    let text = std::fs::read_to_string(uas::cli::bundled_data("mocap_calibration.toml")).unwrap();
    std::fs::write(dir.join("mocap_calibration.toml"), &text).unwrap();
    // No maze beside the copy: the error names the field and the file it looked for.
    let e = MocapProblem::load(dir.join("mocap_calibration.toml")).err().expect("no maze here").to_string();
    let line = text.lines().position(|l| l.starts_with("maze =")).unwrap() + 1;
    assert!(e.contains(&format!("mocap_calibration.toml:{line}: field `route.maze`")), "{e}");
    assert!(e.contains(&dir.join("maze-3d.txt").display().to_string()), "{e}");
    // A maze of its own beside it is the one read.
    std::fs::write(dir.join("maze-3d.txt"), "S.G\n").unwrap();
    let (_, _, grid) = MocapProblem::load(dir.join("mocap_calibration.toml")).unwrap();
    let bundled = uas::search::Grid::load(uas::cli::bundled_data("maze-3d.txt")).unwrap();
    assert_ne!(grid.walls.len(), bundled.walls.len(), "the copy's own maze (3 cells), not the bundled one");
}
