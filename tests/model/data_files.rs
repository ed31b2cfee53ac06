//! Vehicle, airframe and run files: each mistake names its file, line and field; airframe layouts.

use super::*;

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
        // Issue 30, class 5: b = 0 was blamed on the rotor layout (the mixing matrix is singular).
        (
            "drag_torque_coefficient = 0.001",
            "drag_torque_coefficient = 0.0",
            "drag_torque_coefficient",
            "the only yaw torque",
        ),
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

/// Issue 30, class 4: an inertia no rigid body has, or an arm shorter than a millimetre, was
/// flown as normal. The course's vehicle breaks the triangle inequality and says so in its file.
#[test]
fn an_impossible_inertia_or_arm_is_refused_unless_the_file_accepts_it() {
    let good = bundled_text("vehicle.toml");
    let line = |key: &str| good.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    assert!(Vehicle::load(uas::cli::bundled_data("vehicle.toml")).is_ok(), "the course's vehicle, accepted");
    let flag = good.lines().find(|l| l.starts_with("accept_impossible_inertia = true")).expect("the flag");
    let path = write_scratch("vehicle_impossible_inertia", "vehicle.toml", &good.replace(flag, ""));
    let e = Vehicle::load(&path).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("inertia"), "{e}");
    assert_eq!(e.line, Some(line("inertia")), "{e}");
    assert!(
        e.message.contains("J_z = 1e-5 kg m² is more than J_x + J_y = 6e-6 kg m²")
            && e.message.contains("accept_impossible_inertia = true"),
        "{e}"
    );
    // About x too, and a possible inertia passes with or without the flag.
    let path = write_scratch(
        "vehicle_impossible_x",
        "vehicle.toml",
        &good.replace(flag, "").replace("[3e-6, 3e-6, 1e-5]", "[2e-5, 3e-6, 1e-5]"),
    );
    let e = Vehicle::load(&path).unwrap_err();
    assert!(e.message.starts_with("J_x = 2e-5 kg m² is more than J_y + J_z = 1.3e-5 kg m²"), "{e}");
    let path = write_scratch(
        "vehicle_possible",
        "vehicle.toml",
        &good.replace("[3e-6, 3e-6, 1e-5]", "[6e-6, 6e-6, 1e-5]"),
    );
    assert!(Vehicle::load(&path).is_ok(), "J_z ≤ J_x + J_y: a possible inertia");
    let path = write_scratch(
        "vehicle_tiny_arm",
        "vehicle.toml",
        &good.replace("arm_length = 0.225", "arm_length = 1e-15"),
    );
    let e = Vehicle::load(&path).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("arm_length"), "{e}");
    assert!(e.message.contains("at least 0.001") && e.message.contains("found 1e-15"), "{e}");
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
    let plus =
        [(0.0, "clockwise"), (90.0, "counter-clockwise"), (180.0, "clockwise"), (270.0, "counter-clockwise")];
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
    let e =
        load("airframe_name", &airframe_text(&plus, "").replace("\"test airframe\"", "\"  \"")).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("name"), "{e}");
}

/// The X layout at 45° multiples is exactly symmetric (no sin/cos rounding between rotors).
#[test]
fn x_layout_positions_are_exact() {
    let x = [
        (45.0, "clockwise"),
        (135.0, "counter-clockwise"),
        (225.0, "clockwise"),
        (315.0, "counter-clockwise"),
    ];
    let v = Vehicle::load(write_scratch("airframe_x", "airframe.toml", &airframe_text(&x, ""))).unwrap();
    let p: Vec<_> = (0..4).map(|i| v.rotor_position(i)).collect();
    assert_eq!((p[0].x, p[0].y), (p[3].x, -p[3].y));
    assert_eq!((p[1].x, p[1].y), (-p[0].x, p[0].y));
    assert_eq!(p[2], -p[0]);
    assert_abs_diff_eq!(p[0].x, 0.2 / 2f64.sqrt(), epsilon = 1e-16);
}

/// Tiny numbers are refused where they are read (issue 16): a mass of 1e-308 made the Modelling
/// answers print NaN (1/m overflows); 1e-300 tolerances asked the integrator for steps it never
/// finishes.
#[test]
fn tiny_values_are_refused() {
    let vehicle = std::fs::read_to_string(uas::cli::bundled_data("vehicle.toml")).unwrap();
    let tiny_mass = vehicle.replacen("mass = 0.5 ", "mass = 1e-308 ", 1);
    assert_ne!(tiny_mass, vehicle, "the bundled vehicle states its mass as the test expects");
    common::assert_bad_input_with(
        "model_terms",
        "--vehicle",
        "vehicle.toml",
        &tiny_mass,
        &["vehicle.toml:", "field `mass`", "1e-15"],
    );
    let runs = std::fs::read_to_string(uas::cli::bundled_data("open_loop.toml")).unwrap();
    let tiny_tolerance = runs.replacen("rtol = 1e-10", "rtol = 1e-300", 1);
    assert_ne!(tiny_tolerance, runs);
    common::assert_bad_input_with(
        "open_loop",
        "--data",
        "open_loop.toml",
        &tiny_tolerance,
        &["open_loop.toml:", "field `dopri5.rtol`", "1e-15"],
    );
}

/// Two open-loop runs of one name: the second one's figure overwrote the first's (issue 16,
/// defect 5). Names are checked where the file is read, as in every chapter's data files.
#[test]
fn open_loop_run_names_are_unique_and_not_empty() {
    let runs = std::fs::read_to_string(uas::cli::bundled_data("open_loop.toml")).unwrap();
    let first = runs.find("[[run]]").expect("a [[run]]");
    let twice = format!(
        "{runs}\n{}",
        &runs[first..first + runs[first + 7..].find("[[run]]").map_or(runs.len() - first, |n| n + 7)]
    );
    common::assert_bad_input_with(
        "open_loop",
        "--data",
        "open_loop.toml",
        &twice,
        &["open_loop.toml:", "name`", "used once"],
    );
}

/// Issue 30, class 4: a Crazyflie of 27 kg (grams typed as kilograms) was flown and fell for
/// kilometres, reported as completed; a vehicle its rotors cannot hold up is refused at its mass.
#[test]
fn a_vehicle_its_rotors_cannot_hold_up_is_refused() {
    let good = bundled_text("crazyflie.toml");
    let line = good.lines().find(|l| l.starts_with("mass =")).expect("the mass line");
    let path = write_scratch("vehicle_too_heavy", "crazyflie.toml", &good.replacen(line, "mass = 27.0", 1));
    let e = Vehicle::load(&path).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("mass"), "{e}");
    assert!(e.message.contains("its rotors can hold up") && e.message.contains("m g = 264.87 N"), "{e}");
}
