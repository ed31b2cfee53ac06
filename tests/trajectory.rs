//! Answer key for the Trajectories chapter (report Part V).

mod common;
use common::{assert_close, pin_json, pin_text};

// §5.2, §5.3 and minimum snap, one file each under tests/trajectory/.
#[path = "trajectory/bspline.rs"]
mod bspline;
#[path = "trajectory/bspline_explorer.rs"]
mod bspline_explorer;
#[path = "trajectory/flatness.rs"]
mod flatness;
#[path = "trajectory/min_snap.rs"]
mod min_snap;

use approx::assert_abs_diff_eq;
use proptest::prelude::*;
use uas::data::DataFile;
use uas::trajectory::{PolynomialProblem, boundary_value_polynomial};

fn bundled_quintic() -> PolynomialProblem {
    PolynomialProblem::load(uas::cli::bundled_data("quintic.toml")).expect("bundled data is valid")
}

/// §5.1: the printed answer the book shows, and the JSON the CasADi check reads.
#[test]
fn quintic_answer_is_pinned() {
    let solution = bundled_quintic().solve().unwrap();
    pin_text!("quintic", solution.to_string());
    pin_json!("quintic", solution);
}

/// §5.1 by hand: a3 = 10, a4 = −15, a5 = 6, the rest 0 (x = 10t³ − 15t⁴ + 6t⁵).
#[test]
fn quintic_rest_to_rest_coefficients() {
    let p = boundary_value_polynomial(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0).unwrap();
    let expected = [0.0, 0.0, 0.0, 10.0, -15.0, 6.0];
    assert_eq!(p.coefficients.len(), expected.len(), "a quintic has six coefficients a0 … a5");
    for (i, (a, e)) in p.coefficients.iter().zip(expected).enumerate() {
        assert_close(&format!("coefficient a{i} of the rest-to-rest quintic"), *a, e, 1e-12);
    }
    // Peak velocity 15/8 at mid-move; peak acceleration 10/√3 at t = 1/2 − √3/6.
    let (t, v) = p.derivative(1).max_abs_on(0.0, 1.0);
    assert_abs_diff_eq!(v, 1.875, epsilon = 1e-12);
    assert_abs_diff_eq!(t, 0.5, epsilon = 1e-9);
    let (t, a) = p.derivative(2).max_abs_on(0.0, 1.0);
    assert_abs_diff_eq!(a, 10.0 / 3f64.sqrt(), epsilon = 1e-9);
    assert_abs_diff_eq!(t, 0.5 - 3f64.sqrt() / 6.0, epsilon = 1e-9);
}

/// A move over 1000 s has a3 = 10/T³ = 1e-8: the printed coefficients keep their digits (six
/// fixed decimals printed all six as 0, issue 16), and so does a 1 ms move's huge a5.
#[test]
fn long_and_short_quintics_print_their_coefficients() {
    let dir = common::scratch_dir("quintic_scales");
    for (duration, a3, a5) in [("1000.0", "1.00000e-8", "6.00000e-15"), ("0.001", "1.00000e10", "6.00000e15")] {
        let path = dir.join(format!("quintic_{duration}.toml"));
        let text = format!(
            "duration = {duration}\n[start]\nposition = 0.0\nvelocity = 0.0\nacceleration = 0.0\n\
             [end]\nposition = 1.0\nvelocity = 0.0\nacceleration = 0.0\n"
        );
        std::fs::write(&path, text).unwrap();
        let printed = PolynomialProblem::load(&path).unwrap().solve().unwrap().to_string();
        let line = |name: &str| printed.lines().find(|l| l.trim_start().starts_with(name)).unwrap().to_string();
        assert!(line("a3 =").ends_with(a3), "T = {duration} s: {}", line("a3 ="));
        assert!(line("a5 =").ends_with(a5), "T = {duration} s: {}", line("a5 ="));
    }
}

/// A cubic (position and velocity only): x = 3t² − 2t³ on [0, 1].
#[test]
fn cubic_from_two_conditions_per_end() {
    let p = boundary_value_polynomial(&[0.0, 0.0], &[1.0, 0.0], 1.0).unwrap();
    assert_eq!(p.degree(), 3);
    for (i, (a, e)) in p.coefficients.iter().zip([0.0, 0.0, 3.0, -2.0]).enumerate() {
        assert_close(&format!("coefficient a{i} of the cubic"), *a, e, 1e-12);
    }
}

/// Scaling time: the rest-to-rest move over T is x(t) = d·s(t/T) with s the unit quintic.
#[test]
fn quintic_scales_with_duration_and_distance() {
    let (d, big_t) = (2.5, 4.0);
    let p = boundary_value_polynomial(&[0.0, 0.0, 0.0], &[d, 0.0, 0.0], big_t).unwrap();
    let unit = boundary_value_polynomial(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0).unwrap();
    for i in 0..=20 {
        let t = big_t * i as f64 / 20.0;
        assert_abs_diff_eq!(p.eval(t), d * unit.eval(t / big_t), epsilon = 1e-10);
    }
}

proptest! {
    #![proptest_config(common::property_config(256))]
    /// Any boundary conditions and duration: the solved polynomial meets every one of them.
    #[test]
    fn solution_meets_every_condition(
        start in prop::collection::vec(-5.0f64..5.0, 3),
        end in prop::collection::vec(-5.0f64..5.0, 3),
        duration in 0.2f64..10.0,
    ) {
        let p = boundary_value_polynomial(&start, &end, duration).unwrap();
        for k in 0..3 {
            let scale = 1.0 + start[k].abs().max(end[k].abs());
            let (at_start, at_end) = (p.derivative(k).eval(0.0), p.derivative(k).eval(duration));
            prop_assert!(
                (at_start - start[k]).abs() < 1e-9 * scale,
                "derivative {} at t = 0: wanted {}, the polynomial gives {}", k, start[k], at_start
            );
            prop_assert!(
                (at_end - end[k]).abs() < 1e-8 * scale,
                "derivative {} at t = T = {}: wanted {}, the polynomial gives {}", k, duration, end[k], at_end
            );
        }
    }
}

// ---- bad input: each mistake names its file, line and field ----

fn load_text(text: &str) -> Result<PolynomialProblem, uas::data::DataError> {
    let file = DataFile::from_text("bad.toml", text);
    let dir = common::scratch_dir(&format!(
        "traj_{:x}",
        text.len() * 31 + text.bytes().map(usize::from).sum::<usize>()
    ));
    let path = dir.join("bad.toml");
    std::fs::write(&path, file.text()).unwrap();
    PolynomialProblem::load(&path)
}

const GOOD: &str = "duration = 1.0\n[start]\nposition = 0.0\nvelocity = 0.0\nacceleration = 0.0\n[end]\nposition = 1.0\nvelocity = 0.0\nacceleration = 0.0\n";

#[test]
fn good_text_loads() {
    assert!(load_text(GOOD).is_ok());
}

#[test]
fn negative_duration_is_reported_at_its_line() {
    let e = load_text(&GOOD.replace("duration = 1.0", "duration = -1.0")).unwrap_err();
    assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("duration")));
    assert!(e.message.contains("greater than 0"), "{e}");
}

#[test]
fn missing_condition_at_one_end_is_reported() {
    let e = load_text(&GOOD.replace("acceleration = 0.0\n[end]", "[end]")).unwrap_err();
    assert_eq!((e.line, e.field.as_deref()), (Some(8), Some("end.acceleration")), "{e}");
}

#[test]
fn skipped_derivative_is_reported() {
    let e =
        load_text(&GOOD.replace("velocity = 0.0\nacceleration = 0.0\n[end]", "acceleration = 0.0\n[end]"))
            .unwrap_err();
    assert_eq!((e.line, e.field.as_deref()), (Some(4), Some("start.acceleration")), "{e}");
}

#[test]
fn misspelled_key_and_wrong_type_are_reported() {
    let e = load_text(
        &GOOD
            .replace("velocity = 0.0\nacceleration = 0.0\n[end]", "velocty = 0.0\nacceleration = 0.0\n[end]"),
    )
    .unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    assert!(e.message.contains("velocty"), "{e}");
    let e = load_text(&GOOD.replace("position = 1.0", "position = \"one\"")).unwrap_err();
    assert_eq!((e.line, e.field.as_deref()), (Some(7), Some("end.position")), "{e}");
}

#[test]
fn nan_is_rejected() {
    let e = load_text(&GOOD.replace("position = 1.0", "position = nan")).unwrap_err();
    assert_eq!((e.line, e.field.as_deref()), (Some(7), Some("end.position")), "{e}");
}
