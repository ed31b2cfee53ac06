//! Checks of the Control chapter's tasks.

mod pid_update {
    use crate::close;
    use uas::control::pid::{DerivativeOf, Pid, PidGains, PidSettings};

    fn pid(kp: f64, ki: f64, kd: f64) -> Pid {
        Pid::new(PidSettings::plain(PidGains::new(kp, ki, kd)))
    }

    #[test]
    fn proportional_term_is_kp_times_the_error() {
        let mut p = pid(2.0, 0.0, 0.0);
        close(p.update(0.5, 0.0, 0.1), 1.0, 1e-12, "K_p = 2, e = 0.5: the output must be K_p·e");
        close(p.update(-0.25, 0.0, 0.1), -0.5, 1e-12, "K_p = 2, e = −0.25: the output must be K_p·e");
    }

    #[test]
    fn integral_uses_the_errors_before_this_sample() {
        let mut p = pid(0.0, 1.0, 0.0);
        close(
            p.update(1.0, 0.0, 0.1),
            0.0,
            1e-12,
            "K_i = 1, first update: the integral is still 0 when the output is computed",
        );
        close(
            p.update(1.0, 0.0, 0.1),
            0.1,
            1e-12,
            "K_i = 1, second update after e = 1 for 0.1 s: the integral must be e·dt = 0.1",
        );
        close(
            p.update(2.0, 0.0, 0.5),
            0.2,
            1e-12,
            "K_i = 1, third update: the integral must be 0.1 + 0.1 = 0.2",
        );
        close(p.integral(), 1.2, 1e-12, "after e = 2 for 0.5 s more, integral()");
    }

    #[test]
    fn derivative_on_the_measurement_opposes_the_rate() {
        let mut p = pid(0.0, 0.0, 0.5);
        close(p.update(1.0, 2.0, 0.1), -1.0, 1e-12, "K_d = 0.5, measured rate 2: the D term must be −K_d·ẏ");
    }

    #[test]
    fn derivative_on_the_error_has_no_kick_at_the_first_update() {
        let mut p = Pid::new(PidSettings {
            derivative_of: DerivativeOf::Error,
            ..PidSettings::plain(PidGains::new(0.0, 0.0, 0.5))
        });
        close(
            p.update(1.0, 99.0, 0.1),
            0.0,
            1e-12,
            "derivative on the error, first update: no previous error, so the D term must be 0 (and the measured rate is not used)",
        );
        close(
            p.update(0.5, 99.0, 0.1),
            -2.5,
            1e-12,
            "derivative on the error, e from 1 to 0.5 in 0.1 s: the D term must be K_d·ė = 0.5·(−5)",
        );
    }

    #[test]
    fn the_filter_moves_the_rate_part_way() {
        let mut p = Pid::new(PidSettings {
            derivative_filter: 0.1,
            ..PidSettings::plain(PidGains::new(0.0, 0.0, 1.0))
        });
        close(p.update(0.0, 0.0, 0.1), 0.0, 1e-12, "filtered D term, first sample (rate 0): taken as it is");
        close(
            p.update(0.0, 2.0, 0.1),
            -1.0,
            1e-12,
            "T_f = dt = 0.1 s, rate from 0 to 2: the filtered rate must move half way, to 1",
        );
    }

    #[test]
    fn the_filter_holds_a_constant_rate() {
        let mut p = Pid::new(PidSettings {
            derivative_filter: 0.1,
            ..PidSettings::plain(PidGains::new(0.0, 0.0, 1.0))
        });
        close(p.update(0.0, 2.0, 0.1), -2.0, 1e-12, "filtered D term, first sample (rate 2): taken as it is");
        close(
            p.update(0.0, 2.0, 0.1),
            -2.0,
            1e-12,
            "T_f = dt = 0.1 s, the rate 2 again: the filtered rate moves by half of (2 − 2) and stays 2",
        );
    }

    #[test]
    fn the_output_is_clamped_and_stops_the_integral_winding_up() {
        let mut p = Pid::new(PidSettings {
            output_limit: Some(1.0),
            ..PidSettings::plain(PidGains::new(10.0, 1.0, 0.0))
        });
        close(
            p.update(1.0, 0.0, 0.1),
            1.0,
            1e-12,
            "K_p·e = 10 with a limit of 1: the output must be clamped to 1",
        );
        assert!(p.saturated(), "the clamp acted, so saturated() must be true");
        close(
            p.integral(),
            0.0,
            1e-12,
            "saturated with the error pushing further out: the integral must not advance",
        );
        close(
            p.update(-0.05, 0.0, 0.1),
            -0.5,
            1e-12,
            "e = −0.05 inside the limit: the output is K_p·e + K_i·I",
        );
        assert!(!p.saturated(), "the clamp did not act, so saturated() must be false");
        close(p.integral(), -0.005, 1e-12, "unsaturated: the integral advances by e·dt");
    }

    #[test]
    fn saturated_with_the_error_pulling_back_the_integral_advances() {
        let mut p = Pid::new(PidSettings {
            output_limit: Some(1.0),
            ..PidSettings::plain(PidGains::new(1.0, 10.0, 0.0))
        });
        close(p.update(0.5, 0.0, 1.0), 0.5, 1e-12, "K_p = 1, e = 0.5, no integral yet: inside the limit");
        close(
            p.update(-0.1, 0.0, 0.1),
            1.0,
            1e-12,
            "K_p·e + K_i·I = −0.1 + 10·0.5 = 4.9 with a limit of 1: the output must be clamped to 1",
        );
        assert!(p.saturated(), "the clamp acted, so saturated() must be true");
        close(
            p.integral(),
            0.49,
            1e-12,
            "saturated, but e = −0.1 pulls against the unclamped output 4.9: the integral must advance by e·dt to 0.5 − 0.01",
        );
    }
}

mod step_metrics {
    use crate::close;
    use uas::control::metrics::{MetricsError, step_metrics};

    #[test]
    fn a_first_order_response_has_the_textbook_metrics() {
        // y = 1 − e^(−t): rise ln 9, settles (2 %) at ln 50, never passes 1.
        let times: Vec<f64> = (0..=10_000).map(|i| i as f64 * 0.001).collect();
        let values: Vec<f64> = times.iter().map(|t| 1.0 - (-t).exp()).collect();
        let m = step_metrics(&times, &values, 1.0).expect("a valid response");
        close(
            m.rise_time.expect("rise time: the response reaches 90 %"),
            9f64.ln(),
            2e-3,
            "rise time of 1 − e^(−t): 10 % to 90 % is ln 9 s",
        );
        close(
            m.settling_time.expect("settling time: the response settles"),
            50f64.ln(),
            2e-3,
            "settling time of 1 − e^(−t): within 2 % from ln 50 s",
        );
        close(m.overshoot, 0.0, 0.0, "overshoot of a response that never passes r");
        close(m.steady_state_error, (-10f64).exp(), 1e-12, "steady-state error: r − y at the last sample");
    }

    #[test]
    fn overshoot_is_the_peak_past_the_reference_in_percent_of_the_step() {
        let times = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let m = step_metrics(&times, &[2.0, 2.6, 3.2, 2.95, 3.01, 3.0], 3.0).expect("a valid response");
        close(m.overshoot, 20.0, 1e-9, "a step from 2 to 3 peaking at 3.2: overshoot in % of the step");
        close(m.peak, 3.2, 0.0, "peak: the value of the sample of largest progress");
        close(m.peak_time, 2.0, 0.0, "peak time");
        assert_eq!(
            m.rise_time,
            Some(1.0),
            "rise time: first sample at 10 % (t = 1) to first at 90 % (t = 2) is 1 s"
        );
        assert_eq!(
            m.settling_time,
            Some(4.0),
            "settling time: 2.95 at t = 3 is outside the 2 % band, so the response settles at t = 4"
        );
    }

    #[test]
    fn a_step_of_two_is_measured_in_fractions_of_the_step() {
        let times = [0.0, 1.0, 2.0, 3.0];
        let m = step_metrics(&times, &[0.0, 1.0, 2.4, 2.0], 2.0).expect("a valid response");
        close(m.overshoot, 20.0, 1e-9, "a step from 0 to 2 peaking at 2.4: overshoot 0.4 / 2 = 20 %");
        assert_eq!(
            m.rise_time,
            Some(1.0),
            "a step from 0 to 2: 10 % is 0.2, first reached at t = 1 (y = 1), 90 % is 1.8, first at t = 2 (y = 2.4)"
        );
    }

    #[test]
    fn a_downward_step_is_measured_the_same_way() {
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let m = step_metrics(&times, &[1.0, 0.5, -0.2, 0.01, 0.0], 0.0).expect("a valid response");
        close(
            m.overshoot,
            20.0,
            1e-9,
            "a step from 1 down to 0 reaching −0.2: overshoot 20 % (measured in the step's direction)",
        );
        assert_eq!((m.peak, m.peak_time), (-0.2, 2.0), "peak of a downward step: its lowest sample");
        assert_eq!(m.rise_time, Some(1.0), "rise time of a downward step");
    }

    #[test]
    fn times_count_from_the_first_sample() {
        let times = [10.0, 11.0, 12.0, 13.0];
        let m = step_metrics(&times, &[0.0, 0.5, 1.0, 1.0], 1.0).expect("a valid response");
        assert_eq!(m.peak_time, 2.0, "peak time counts from times[0] = 10 s");
        assert_eq!(m.settling_time, Some(2.0), "settling time counts from times[0] = 10 s");
    }

    #[test]
    fn settling_is_zero_when_always_inside_and_none_when_the_end_is_outside() {
        let times = [0.0, 1.0, 2.0];
        let m = step_metrics(&times, &[0.0, 0.5, 0.8], 1.0).expect("a valid response");
        assert_eq!(m.rise_time, None, "never at 90 %: no rise time");
        assert_eq!(m.settling_time, None, "last sample outside the band: no settling time");
        let m = step_metrics(&times, &[0.0, 1.0, 1.0], 1.0).expect("a valid response");
        assert_eq!(m.settling_time, Some(1.0), "inside the band from t = 1 on");
    }

    #[test]
    fn bad_responses_get_their_error() {
        assert_eq!(
            step_metrics(&[0.0], &[0.0], 1.0),
            Err(MetricsError::TooFewSamples),
            "one sample: TooFewSamples"
        );
        assert_eq!(
            step_metrics(&[0.0, 1.0, 2.0], &[0.0, 1.0], 1.0),
            Err(MetricsError::TooFewSamples),
            "3 times but 2 values: TooFewSamples"
        );
        assert_eq!(
            step_metrics(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 1.0], 1.0),
            Err(MetricsError::NotFinite { index: 1 }),
            "value 1 is NaN: NotFinite at index 1"
        );
        assert_eq!(
            step_metrics(&[0.0, f64::INFINITY, 2.0], &[0.0, 0.5, 1.0], 1.0),
            Err(MetricsError::NotFinite { index: 1 }),
            "time 1 is infinite: NotFinite at index 1"
        );
        assert_eq!(step_metrics(&[0.0, 1.0], &[1.0, 2.0], 1.0), Err(MetricsError::NoStep), "r = y0: NoStep");
    }
}

mod tilt_references {
    use crate::close;
    use uas::control::position::{HeadingRotation, tilt_references};

    const G: f64 = 9.81;

    #[track_caller]
    fn tilts(ax: f64, ay: f64, psi_deg: f64, rotation: HeadingRotation, roll: f64, pitch: f64, what: &str) {
        let (phi, theta) = tilt_references(ax, ay, psi_deg.to_radians(), G, rotation);
        close(phi, roll, 1e-12, &format!("{what}: the roll reference φ* [rad]"));
        close(theta, pitch, 1e-12, &format!("{what}: the pitch reference θ* [rad]"));
    }

    #[test]
    fn at_zero_heading_forward_is_pitch_and_left_is_negative_roll() {
        tilts(0.1 * G, 0.0, 0.0, HeadingRotation::Transposed, 0.0, 0.1, "a = (0.1 g, 0), ψ = 0: ẍ = g θ");
        tilts(0.0, 0.1 * G, 0.0, HeadingRotation::Transposed, -0.1, 0.0, "a = (0, 0.1 g), ψ = 0: ÿ = −g φ");
        tilts(-0.2 * G, 0.3 * G, 0.0, HeadingRotation::Transposed, -0.3, -0.2, "a = (−0.2 g, 0.3 g), ψ = 0");
    }

    #[test]
    fn the_demand_is_turned_into_the_heading_frame() {
        // Facing +y, world +x is to the vehicle's right: a roll to the right.
        tilts(
            0.1 * G,
            0.0,
            90.0,
            HeadingRotation::Transposed,
            0.1,
            0.0,
            "a = (0.1 g, 0), ψ = 90°: +x is to the right",
        );
        // Facing +y, world +y is forward.
        tilts(
            0.0,
            0.1 * G,
            90.0,
            HeadingRotation::Transposed,
            0.0,
            0.1,
            "a = (0, 0.1 g), ψ = 90°: +y is forward",
        );
    }

    #[test]
    fn the_rotation_is_passed_on() {
        tilts(
            0.1 * G,
            0.0,
            90.0,
            HeadingRotation::AsGiven,
            -0.1,
            0.0,
            "a = (0.1 g, 0), ψ = 90°, HeadingRotation::AsGiven (to_heading_frame turns it the other way)",
        );
    }
}

mod pid_loop {
    use crate::close;
    use nalgebra::Complex;
    use uas::control::transfer::TransferFunction;
    use uas::control::{DerivativeOf, PidGains};

    #[track_caller]
    fn coefficients(got: &[f64], want: &[f64], what: &str) {
        assert!(
            got.len() == want.len(),
            "{what}: got {} coefficients {got:?}, expected {} ({want:?}, highest power first, zeros kept)",
            got.len(),
            want.len()
        );
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            close(*g, *w, 1e-15, &format!("{what}: the coefficient of s^{}", want.len() - 1 - i));
        }
    }

    #[test]
    fn the_coefficients_by_hand() {
        // (s³ + c s²) Y = U; U = (K_d s² + K_p s + K_i)(R − Y) on the error.
        let gains = PidGains::new(2.0, 3.0, 4.0);
        let t = TransferFunction::pid_loop(gains, 0.5, DerivativeOf::Error);
        let what = "K_p = 2, K_i = 3, K_d = 4, drag c = 0.5, derivative on the error";
        coefficients(
            &t.denominator,
            &[1.0, 4.5, 2.0, 3.0],
            &format!("{what}: D(s) = s³ + (K_d + c) s² + K_p s + K_i"),
        );
        coefficients(&t.numerator, &[4.0, 2.0, 3.0], &format!("{what}: N(s) = K_d s² + K_p s + K_i"));
        let t = TransferFunction::pid_loop(gains, 0.5, DerivativeOf::Measurement);
        let what = "the same, derivative on the measured rate (−K_d ẏ: the reference's rate unseen)";
        coefficients(&t.denominator, &[1.0, 4.5, 2.0, 3.0], &format!("{what}: D(s), the same poles"));
        coefficients(&t.numerator, &[2.0, 3.0], &format!("{what}: N(s) = K_p s + K_i"));
    }

    #[test]
    fn zeros_are_kept_without_integral_or_drag() {
        let t = TransferFunction::pid_loop(PidGains::new(5.0, 0.0, 1.0), 0.0, DerivativeOf::Measurement);
        let what = "K_p = 5, K_i = 0, K_d = 1, no drag, derivative on the measured rate";
        coefficients(&t.denominator, &[1.0, 1.0, 5.0, 0.0], &format!("{what}: D(s)"));
        coefficients(&t.numerator, &[5.0, 0.0], &format!("{what}: N(s)"));
    }

    #[test]
    fn with_an_integral_the_loop_follows_a_step_exactly() {
        for (of, name) in [(DerivativeOf::Measurement, "measured rate"), (DerivativeOf::Error, "error")] {
            let t = TransferFunction::pid_loop(PidGains::new(1.5, 0.1, 0.8), 0.02, of);
            let dc = t.at(Complex::new(0.0, 0.0));
            close(
                dc.re,
                1.0,
                1e-12,
                &format!(
                    "K_p = 1.5, K_i = 0.1, K_d = 0.8, drag 0.02, derivative on the {name}: T(0) (K_i > 0: no steady-state error)"
                ),
            );
        }
    }
}

mod error_oscillation {
    use crate::close;
    use uas::control::ziegler_nichols::error_oscillation;

    /// e(t) = exp(rate · t) sin(2π t / period), sampled every 10 ms for `seconds`.
    fn wave(rate: f64, period: f64, seconds: f64) -> (Vec<f64>, Vec<f64>) {
        let n = (seconds / 0.01).round() as usize + 1;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let e = t.iter().map(|&t| (rate * t).exp() * (std::f64::consts::TAU * t / period).sin()).collect();
        (t, e)
    }

    #[test]
    fn a_decaying_wave_has_its_ratio_and_period() {
        let (t, e) = wave(-0.1, 2.0, 20.0);
        let o = error_oscillation(&t, &e).expect("a wave with ten maxima: an oscillation");
        assert_eq!(o.peaks, 10, "e = exp(−0.1 t) sin(π t) over 20 s has a maximum every 2 s: peaks");
        close(o.period, 2.0, 1e-9, "e = exp(−0.1 t) sin(π t): the mean time between maxima, period [s]");
        close(
            o.ratio_per_cycle,
            (-0.2f64).exp(),
            1e-9,
            "e = exp(−0.1 t) sin(π t): each maximum exp(−0.1 · 2) of the one before, ratio_per_cycle",
        );
    }

    #[test]
    fn a_growing_wave_has_a_ratio_above_one() {
        let (t, e) = wave(0.05, 4.0, 40.0);
        let o = error_oscillation(&t, &e).expect("a wave with ten maxima: an oscillation");
        close(
            o.ratio_per_cycle,
            0.2f64.exp(),
            1e-9,
            "e = exp(0.05 t) sin(π t / 2): ratio_per_cycle exp(0.05 · 4)",
        );
        close(o.period, 4.0, 1e-9, "e = exp(0.05 t) sin(π t / 2): period [s]");
    }

    #[test]
    fn a_flat_top_counts_once_and_the_ends_never() {
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let e = [0.0, 1.0, 1.0, 0.0, 2.0, 2.0, 0.0, 4.0, 4.0, 0.0];
        let o = error_oscillation(&t, &e).expect("three flat tops: an oscillation");
        assert_eq!(o.peaks, 3, "e = 0 1 1 0 2 2 0 4 4 0: a flat top of two equal samples is one maximum");
        close(o.period, 3.0, 1e-12, "maxima at t = 1, 4, 7 s (each top's first sample): period [s]");
        close(o.ratio_per_cycle, 2.0, 1e-12, "maxima 1, 2, 4: ratio_per_cycle (4 / 1)^(1/2)");
        let ends = [5.0, 1.0, 2.0, 1.0, 2.0, 1.0, 2.0];
        assert_eq!(
            error_oscillation(&t[..7], &ends),
            None,
            "e = 5 1 2 1 2 1 2: the first and last samples are no maxima (not interior), which leaves two: None"
        );
    }

    #[test]
    fn maxima_below_zero_do_not_count() {
        let t: Vec<f64> = (0..9).map(|k| k as f64).collect();
        let below = [-1.0, -0.5, -1.0, -0.5, -1.0, -0.5, -1.0, -0.5, -1.0];
        assert_eq!(
            error_oscillation(&t, &below),
            None,
            "e below 0 everywhere (the response never reaches its reference): maxima must be above 0, None"
        );
        let mixed = [0.0, 1.0, -1.0, -0.5, -1.0, 2.0, 0.0, 4.0, 0.0];
        let o = error_oscillation(&t, &mixed).expect("three positive maxima: an oscillation");
        assert_eq!(
            o.peaks, 3,
            "e = 0 1 −1 −0.5 −1 2 0 4 0: the maximum at −0.5 is below 0 and does not count"
        );
    }

    #[test]
    fn maxima_at_zero_do_not_count() {
        let t: Vec<f64> = (0..7).map(|k| k as f64).collect();
        assert_eq!(
            error_oscillation(&t, &[-1.0, 0.0, -1.0, 0.0, -1.0, 0.0, -1.0]),
            None,
            "e = −1 0 −1 0 −1 0 −1 (the response touching its reference three times): a maximum must be above 0, so None"
        );
    }

    #[test]
    fn too_few_maxima_or_samples_give_none() {
        let t: Vec<f64> = (0..5).map(|k| k as f64).collect();
        assert_eq!(
            error_oscillation(&t, &[0.0, 1.0, 0.0, 1.0, 0.0]),
            None,
            "two maxima: fewer than three, None"
        );
        assert_eq!(
            error_oscillation(&t, &[1.0, 0.8, 0.6, 0.4, 0.2]),
            None,
            "a monotone error: no maximum, None"
        );
        assert_eq!(error_oscillation(&[], &[]), None, "no samples: None (not a panic)");
        assert_eq!(error_oscillation(&[0.0, 1.0], &[1.0, 0.0]), None, "two samples: nothing interior, None");
    }
}
