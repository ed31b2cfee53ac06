//! Checks of the Hardware chapter's tasks.

mod least_squares {
    use crate::close;
    use nalgebra::{DMatrix, DVector};
    use uas::hardware::stats::{FitError, least_squares};

    /// The design [1, x] of a straight line.
    fn line(x: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(x.len(), 2, |i, j| if j == 0 { 1.0 } else { x[i] })
    }

    #[test]
    fn an_exact_line_is_found_with_no_residual() {
        let x = [0.0, 1.0, 2.0, 4.0];
        let y = DVector::from_iterator(4, x.iter().map(|x| 2.0 + 3.0 * x));
        let fit = least_squares(&line(&x), &y).expect("a fit");
        close(fit.coefficients[0], 2.0, 1e-9, "y = 2 + 3x exactly: the intercept β₀");
        close(fit.coefficients[1], 3.0, 1e-9, "y = 2 + 3x exactly: the slope β₁");
        close(fit.max_residual, 0.0, 1e-9, "an exact line: largest |residual|");
        close(fit.r_squared, 1.0, 1e-12, "an exact line: R²");
        assert_eq!(fit.dof, 2, "4 samples, 2 unknowns: n − k degrees of freedom");
    }

    #[test]
    fn a_noisy_line_has_the_hand_computed_statistics() {
        // x̄ = 1.5, ȳ = 2.75, Sxx = 5, Sxy = 5.5: β = (1.1, 1.1); residuals −0.1, 0.8, −1.3, 0.6.
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = DVector::from_vec(vec![1.0, 3.0, 2.0, 5.0]);
        let fit = least_squares(&line(&x), &y).expect("a fit");
        close(fit.coefficients[0], 1.1, 1e-9, "intercept β₀ = ȳ − β₁x̄");
        close(fit.coefficients[1], 1.1, 1e-9, "slope β₁ = Sxy / Sxx");
        for (got, want) in fit.residuals.iter().zip([-0.1, 0.8, -1.3, 0.6]) {
            close(*got, want, 1e-9, "residual y − Xβ, in row order");
        }
        close(
            fit.residual_std,
            1.35f64.sqrt(),
            1e-9,
            "residual standard deviation s = √(Σr² / (n − k)) = √(2.7 / 2)",
        );
        close(fit.standard_errors[1], 0.27f64.sqrt(), 1e-9, "standard error of the slope, √(s² / Sxx)");
        close(
            fit.standard_errors[0],
            0.945f64.sqrt(),
            1e-9,
            "standard error of the intercept, √(s² (1/n + x̄² / Sxx))",
        );
        close(fit.t_quantile, 4.302652729749464, 1e-6, "Student's t at 97.5 % with 2 degrees of freedom");
        close(
            fit.half_widths[1],
            4.302652729749464 * 0.27f64.sqrt(),
            1e-5,
            "half-width of the slope's 95 % interval: t · SE",
        );
        close(fit.r_squared, 1.0 - 2.7 / 8.75, 1e-9, "R² = 1 − Σr² / Σ(y − ȳ)²");
        close(fit.rms_residual, (2.7f64 / 4.0).sqrt(), 1e-9, "RMS residual √(Σr² / n)");
        close(fit.max_residual, 1.3, 1e-9, "largest |residual|");
    }

    #[test]
    fn a_constant_response_has_r_squared_one() {
        let y = DVector::from_vec(vec![4.0, 4.0, 4.0]);
        let fit = least_squares(&line(&[0.0, 1.0, 2.0]), &y).expect("a fit");
        close(fit.r_squared, 1.0, 0.0, "y constant (Σ(y − ȳ)² = 0): R² is defined as 1");
    }

    #[test]
    fn fits_that_cannot_be_made_get_their_error() {
        let y = DVector::from_vec(vec![1.0, 2.0]);
        assert_eq!(
            least_squares(&line(&[0.0, 1.0]), &y),
            Err(FitError::TooFewPoints { points: 2, unknowns: 2 }),
            "2 samples for 2 unknowns leave no residual: TooFewPoints"
        );
        let same = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, 2.0, 2.0, 3.0, 3.0]);
        assert_eq!(
            least_squares(&same, &DVector::from_vec(vec![1.0, 2.0, 3.0])),
            Err(FitError::RankDeficient),
            "two equal columns: RankDeficient"
        );
        assert_eq!(
            least_squares(&DMatrix::zeros(3, 1), &DVector::from_vec(vec![1.0, 2.0, 3.0])),
            Err(FitError::RankDeficient),
            "X all zero: RankDeficient"
        );
    }
}

mod judge_step {
    use crate::close;
    use uas::hardware::judge_step;

    fn times(n: usize) -> Vec<f64> {
        (0..n).map(|k| k as f64 * 0.1).collect()
    }
    /// A step from `start` to `target` that passes it by `peak` at 1 s and then settles.
    fn step(start: f64, target: f64, peak: f64) -> (Vec<f64>, Vec<f64>) {
        let t = times(101);
        let s = (target - start).signum();
        let v = t
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    start + (target + s * peak - start) * t
                } else {
                    target + s * peak * (-(t - 1.0) * 3.0).exp()
                }
            })
            .collect();
        (t, v)
    }

    #[test]
    fn the_overshoot_is_the_peak_past_the_target_up_and_down() {
        let (t, v) = step(0.0, 1.0, 0.2);
        let verdict = judge_step(&t, &v, 1.0, 0.3);
        close(verdict.overshoot, 0.2, 1e-9, "a step 0 → 1 m that peaks at 1.2 m: overshoot [m]");
        close(verdict.peak_time, 1.0, 1e-9, "the peak at t = 1 s: peak_time [s]");
        assert!(verdict.passed, "0.2 m under the 0.3 m allowed, settled: the step must pass");
        let (t, v) = step(1.0, 0.0, 0.2);
        let verdict = judge_step(&t, &v, 0.0, 0.3);
        close(
            verdict.overshoot,
            0.2,
            1e-9,
            "a step 1 → 0 m that dips to −0.2 m: overshoot (along the step's direction) [m]",
        );
    }

    #[test]
    fn too_much_overshoot_fails() {
        let (t, v) = step(0.0, 1.0, 0.4);
        let verdict = judge_step(&t, &v, 1.0, 0.3);
        close(verdict.overshoot, 0.4, 1e-9, "peaks at 1.4 m: overshoot [m]");
        assert!(!verdict.passed, "0.4 m of overshoot where 0.3 m is allowed must fail");
    }

    #[test]
    fn a_response_that_never_arrives_fails_though_it_never_overshoots() {
        let t = times(101);
        let still = vec![0.0; t.len()];
        let verdict = judge_step(&t, &still, 1.0, 0.3);
        close(verdict.overshoot, 0.0, 0.0, "a response that never moves: overshoot [m]");
        assert!(!verdict.passed, "it never reached the target: the step must fail (no settling time)");
        let halfway: Vec<f64> = t.iter().map(|t| 0.5 * (1.0 - (-t).exp())).collect();
        assert!(!judge_step(&t, &halfway, 1.0, 0.3).passed, "it stops half way: the step must fail");
    }
}

mod hover_window {
    use crate::close;
    use uas::hardware::judge_hover;

    const AT: [f64; 3] = [0.0, 0.0, 1.0];

    /// One sample a second from t = 0, hovering at `AT` with these errors in x, y and z [m].
    fn log(errors: &[[f64; 3]]) -> (Vec<f64>, [Vec<f64>; 3]) {
        let times = (0..errors.len()).map(|k| k as f64).collect();
        let column = |a: usize| errors.iter().map(|e| AT[a] + e[a]).collect();
        (times, [column(0), column(1), column(2)])
    }

    #[test]
    fn a_calm_hover_passes_from_its_first_sample() {
        let (t, p) = log(&[[0.0, 0.0, 0.05]; 13]);
        let v = judge_hover(&t, [&p[0], &p[1], &p[2]], AT, 0.1, 10.0);
        assert!(v.passed, "z 0.05 m off for 12 s, within a 0.1 m band held for 10 s: the hover must pass");
        assert_eq!(v.entered, Some(0.0), "inside from the first sample: entered at t = 0 s");
        close(v.worst_axis_error, 0.05, 1e-12, "the window's largest axis error [m]");
        close(v.worst_distance, 0.05, 1e-12, "the window's largest distance [m]");
        close(v.share_outside, 0.0, 0.0, "no sample of the window is farther than the radius: share_outside");
    }

    #[test]
    fn a_sample_outside_starts_the_window_again() {
        // Outside at t = 0, inside at 1, outside at 2, then inside from t = 3 on.
        let mut errors = vec![[0.0, 0.0, 0.5], [0.0, 0.0, 0.02], [0.0, 0.3, 0.0]];
        errors.extend([
            [0.0, 0.0, 0.01],
            [0.0, 0.0, 0.04],
            [0.0, 0.0, 0.03],
            [0.0, 0.0, 0.06],
            [0.0, 0.0, 0.09],
        ]);
        let (t, p) = log(&errors);
        let v = judge_hover(&t, [&p[0], &p[1], &p[2]], AT, 0.1, 3.0);
        assert_eq!(
            v.entered,
            Some(3.0),
            "y 0.3 m off at t = 2 s ends the run begun at t = 1 s: the 3 s window starts at t = 3 s"
        );
        close(
            v.worst_axis_error,
            0.06,
            1e-12,
            "the window is t = 3 … 6 s, both ends included (its first 3 s run): largest axis error [m], not the 0.09 m after it",
        );
        assert!(v.passed, "a 3 s run inside the band: the hover must pass");
    }

    #[test]
    fn the_band_is_per_axis_not_a_sphere() {
        let (t, p) = log(&[[0.08, -0.08, 0.0]; 4]);
        let v = judge_hover(&t, [&p[0], &p[1], &p[2]], AT, 0.1, 3.0);
        assert!(
            v.passed,
            "x and y each 0.08 m off for 3 s: the hover must pass, since a sample is inside when every axis is within 0.1 m (a box), though it is 0.113 m away"
        );
        close(v.worst_axis_error, 0.08, 1e-12, "largest axis error [m]: the largest |error| of one axis");
        close(v.worst_distance, 0.08 * 2f64.sqrt(), 1e-12, "largest distance [m]: √(0.08² + 0.08²)");
        close(v.share_outside, 1.0, 1e-12, "every sample is farther than 0.1 m in distance: share_outside 1");
    }

    #[test]
    fn without_a_window_it_fails_and_judges_the_whole_log() {
        let (t, p) =
            log(&[[0.0, 0.0, 0.05], [0.0, 0.0, 0.2], [0.0, 0.0, 0.05], [0.3, 0.0, 0.0], [0.0, 0.0, 0.05]]);
        let v = judge_hover(&t, [&p[0], &p[1], &p[2]], AT, 0.1, 2.0);
        assert!(!v.passed, "no 2 s run inside the band: the hover must fail");
        assert_eq!(v.entered, None, "no window: entered is None");
        close(v.worst_axis_error, 0.3, 1e-12, "no window: the largest axis error over the whole log [m]");
        close(v.share_outside, 0.4, 1e-12, "no window: 2 of the log's 5 samples are outside, share_outside");
    }
}

mod pwm_for_thrust {
    use crate::close;
    use uas::hardware::{FirmwareMap, PWM_FULL};

    const BITCRAZE: FirmwareMap = FirmwareMap { a: 0.091492681, b: 0.067673604, rotors: 4 };

    #[test]
    fn the_root_of_the_quadratic_per_rotor() {
        // 4 rotors of 0.5 p² + 0.5 p: 1.5 N is 0.375 N each, p² + p − 0.75 = 0, p = 0.5.
        let map = FirmwareMap { a: 0.5, b: 0.5, rotors: 4 };
        let got = map.pwm_for(1.5).expect("1.5 N is within the map's 0 to 4 N: expected Some(PWM), got None");
        close(
            got,
            0.5 * PWM_FULL,
            1e-9,
            "4 rotors of 0.5 p² + 0.5 p [N], 1.5 N in all (0.375 N each): PWM at p = 0.5",
        );
        let got = map.pwm_for(4.0).expect("4 N is the map's full thrust: expected Some(PWM_FULL), got None");
        close(got, PWM_FULL, 1e-9, "the same map at its full thrust, 4 N: PWM_FULL");
        let got = map.pwm_for(0.0).expect("0 N is within the map: expected Some(0), got None");
        close(got, 0.0, 0.0, "no thrust: PWM 0");
    }

    #[test]
    fn it_inverts_the_bitcraze_map() {
        for pwm in [1000.0, 30000.0, 44132.0, 65000.0] {
            let thrust = BITCRAZE.thrust(pwm);
            let got = BITCRAZE.pwm_for(thrust).expect("a thrust the map gives: expected Some(PWM), got None");
            close(got, pwm, 1e-6, &format!("Bitcraze's map gives {thrust:.6} N at PWM {pwm}: the PWM back"));
        }
    }

    #[test]
    fn no_pwm_outside_the_maps_range() {
        assert_eq!(
            BITCRAZE.pwm_for(-0.1),
            None,
            "a negative thrust (−0.1 N): no PWM gives it, expected None"
        );
        let above = BITCRAZE.full_thrust() * 1.01;
        assert_eq!(BITCRAZE.pwm_for(above), None, "1 % above full thrust: no PWM gives it, expected None");
    }

    #[test]
    fn a_map_without_its_square_term() {
        let linear = FirmwareMap { a: 0.0, b: 0.2, rotors: 4 };
        let got = linear.pwm_for(0.4).expect("0.4 N is within the linear map: expected Some(PWM), got None");
        close(
            got,
            0.5 * PWM_FULL,
            1e-9,
            "a map without its p² term (a = 0), 0.2 p per rotor, 0.4 N in all: p = 0.5, not a division by a = 0",
        );
    }

    #[test]
    fn a_tiny_thrust_keeps_its_digits() {
        // 1 nN per rotor: p = (T / b)(1 − a T / b²) to 16 digits.
        let (a, b, t) = (BITCRAZE.a, BITCRAZE.b, 1e-9);
        let want = t / b * (1.0 - a * t / (b * b)) * PWM_FULL;
        let got = BITCRAZE.pwm_for(4.0 * t).expect("4 nN is within the map: expected Some(PWM), got None");
        assert!(
            ((got - want) / want).abs() < 1e-12,
            "4 nN on Bitcraze's map: PWM {got:e}, expected {want:e} to 12 digits (relative error {:e}): \
             −b + √(b² + 4aT) subtracts two nearly equal numbers, write the root as 2T / (b + √(b² + 4aT))",
            ((got - want) / want).abs()
        );
    }
}

mod polar_decomposition {
    use nalgebra::{Matrix3, Rotation3, Vector3};
    use uas::hardware::mocap::polar_decomposition;

    #[track_caller]
    fn near(got: &Matrix3<f64>, want: &Matrix3<f64>, what: &str) {
        let worst = (got - want).abs().max();
        assert!(
            worst <= 1e-9,
            "{what}: off by {worst:e} in its largest entry; got {got:.6}expected {want:.6}"
        );
    }

    /// r a rotation, s symmetric, r s = a: what every answer must be, whatever a is.
    #[track_caller]
    fn a_rotation_times_a_stretch(a: &Matrix3<f64>, what: &str) -> (Matrix3<f64>, Matrix3<f64>) {
        let (r, s) = polar_decomposition(a);
        near(&(r.transpose() * r), &Matrix3::identity(), &format!("{what}: rᵀ r (r must be orthonormal)"));
        let det = r.determinant();
        assert!(
            (det - 1.0).abs() < 1e-9,
            "{what}: det r = {det:.6}, expected +1 (a rotation, never a reflection)"
        );
        near(&s, &s.transpose(), &format!("{what}: s against sᵀ (the stretch must be symmetric)"));
        near(&(r * s), a, &format!("{what}: r · s (it must give a back)"));
        (r, s)
    }

    #[test]
    fn a_rotation_is_all_rotation() {
        let a = *Rotation3::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians()).matrix();
        let (r, s) = a_rotation_times_a_stretch(&a, "a = R_z(30°)");
        near(&r, &a, "a = R_z(30°): r is a itself");
        near(&s, &Matrix3::identity(), "a = R_z(30°): no stretch, s = I");
    }

    #[test]
    fn a_turned_cage_gives_its_turn_and_its_scales() {
        let turn = *Rotation3::from_axis_angle(&Vector3::z_axis(), 4f64.to_radians()).matrix();
        let scales = Matrix3::from_diagonal(&Vector3::new(0.5, 0.4, 0.3));
        let (r, s) = a_rotation_times_a_stretch(&(turn * scales), "a = R_z(4°) · diag(0.5, 0.4, 0.3)");
        near(&r, &turn, "a = R_z(4°) · diag(0.5, 0.4, 0.3): r = R_z(4°)");
        near(&s, &scales, "a = R_z(4°) · diag(0.5, 0.4, 0.3): s = diag(0.5, 0.4, 0.3)");
    }

    #[test]
    fn a_stretch_off_the_axes_is_found_too() {
        let axis = Vector3::new(1.0, 1.0, 1.0).normalize();
        let turn =
            *Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), 50f64.to_radians()).matrix();
        let stretch = Matrix3::new(2.0, 0.3, 0.0, 0.3, 1.0, 0.1, 0.0, 0.1, 1.5);
        let (r, s) =
            a_rotation_times_a_stretch(&(turn * stretch), "a = R(50° about (1, 1, 1)) · S, S symmetric");
        near(&r, &turn, "a = R · S with S symmetric positive definite: r = R");
        near(&s, &stretch, "a = R · S with S symmetric positive definite: s = S");
    }

    #[test]
    fn a_mirror_or_a_flat_map_still_gives_a_rotation() {
        let turn = *Rotation3::from_axis_angle(&Vector3::z_axis(), 10f64.to_radians()).matrix();
        let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)) * turn;
        let (_, s) =
            a_rotation_times_a_stretch(&mirror, "a = diag(1, 1, −1) · R_z(10°), a mirror (det a < 0)");
        let det = s.determinant();
        assert!(det < 0.0, "a mirror: the reflection must go into s (det s = {det:.6}, expected below 0)");
        a_rotation_times_a_stretch(
            &Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 0.0)),
            "a = diag(1, 2, 0), singular",
        );
    }
}

mod affine_calibration {
    use crate::close;
    use uas::hardware::FitError;
    use uas::hardware::mocap::{Pairs, affine_fit};

    /// Six map points, two on each axis either side of the origin: no three in a line, not all in a plane.
    const MAP: [[f64; 3]; 6] = [
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];

    /// A = R_z(90°) diag(2, 3, 4), t = (1, −1, 0.5): mocap = A map + t exactly.
    const A: [[f64; 3]; 3] = [[0.0, -3.0, 0.0], [2.0, 0.0, 0.0], [0.0, 0.0, 4.0]];
    const T: [f64; 3] = [1.0, -1.0, 0.5];

    fn exact() -> Pairs {
        MAP.iter()
            .map(|m| (*m, [0, 1, 2].map(|k| (0..3).map(|j| A[k][j] * m[j]).sum::<f64>() + T[k])))
            .collect()
    }

    #[test]
    fn an_exact_map_gives_back_its_matrix_and_translation() {
        let fit = affine_fit(&exact()).expect("six points off one plane: expected Ok, got an error");
        for k in 0..3 {
            for j in 0..3 {
                close(
                    fit.matrix[k][j],
                    A[k][j],
                    1e-9,
                    &format!(
                        "mocap = A map + t with A = R_z(90°) diag(2, 3, 4): A[{k}][{j}] (row k: mocap axis k's slopes)"
                    ),
                );
            }
            close(fit.translation[k], T[k], 1e-9, &format!("t = (1, −1, 0.5): t[{k}] [m]"));
        }
        close(fit.rms_residual, 0.0, 1e-9, "an exact map: rms residual [m]");
    }

    #[test]
    fn the_rotation_and_the_stretch_of_a() {
        let fit = affine_fit(&exact()).expect("six points off one plane: expected Ok, got an error");
        close(fit.rotation_angle, 90.0, 1e-9, "A = R_z(90°) diag(2, 3, 4): the angle of R [deg]");
        close(fit.yaw, 90.0, 1e-9, "the heading of R's x axis, atan2(R₁₀, R₀₀) [deg]");
        for (k, want) in [2.0, 3.0, 4.0].into_iter().enumerate() {
            close(fit.stretch[k], want, 1e-9, &format!("the stretch S = diag(2, 3, 4): S[{k}][{k}]"));
        }
        close(fit.rotation[1][0], 1.0, 1e-9, "R = R_z(90°): R[1][0] (row 1, column 0)");
    }

    #[test]
    fn the_rms_counts_every_axis_over_the_number_of_pairs() {
        // 0.03 m added to mocap z of the two points on the map's x axis: the z fit moves t_z up by
        // 0.01 and leaves residuals 0.02, 0.02 there and −0.01 at the four others.
        let mut pairs = exact();
        pairs[0].1[2] += 0.03;
        pairs[1].1[2] += 0.03;
        let fit = affine_fit(&pairs).expect("six points off one plane: expected Ok, got an error");
        close(fit.translation[2], 0.51, 1e-9, "t_z after 0.03 m on two of six points [m]");
        close(
            fit.rms_residual,
            (0.0012f64 / 6.0).sqrt(),
            1e-12,
            "rms = √(Σ r² / pairs) = √((2 · 0.02² + 4 · 0.01²) / 6) [m]: the squares of all three axes summed, over 6 pairs",
        );
    }

    #[test]
    fn points_in_one_plane_are_refused() {
        let flat: Pairs = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
            [2.0, 1.0, 0.0],
            [1.0, 2.0, 0.0],
        ]
        .iter()
        .map(|m| (*m, *m))
        .collect();
        assert_eq!(
            affine_fit(&flat).err(),
            Some(FitError::RankDeficient),
            "every map point at z = 0: the fit cannot separate the z slope from the offset, least_squares's RankDeficient"
        );
    }
}

mod distance_to_route {
    use crate::close;
    use nalgebra::Vector3;
    use uas::world::distance_to_route;

    const L: [[f64; 3]; 3] = [[0.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 2.0, 1.0]];

    fn at(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn beside_a_leg_it_is_the_distance_square_to_the_leg() {
        close(
            distance_to_route(&at(1.0, 0.0, 1.0), &L),
            0.0,
            1e-12,
            "p on the first leg, halfway: distance [m]",
        );
        close(
            distance_to_route(&at(1.0, -0.3, 1.4), &L),
            0.5,
            1e-12,
            "p = (1, −0.3, 1.4) beside the leg (0, 0, 1) → (2, 0, 1): distance to the leg, √(0.3² + 0.4²) [m]",
        );
        close(
            distance_to_route(&at(2.5, 1.0, 1.0), &L),
            0.5,
            1e-12,
            "p = (2.5, 1, 1) beside the second leg: 0.5 m from it, not the 1.1 m to its nearest corner",
        );
    }

    #[test]
    fn past_the_end_of_a_leg_its_end_is_nearest() {
        close(
            distance_to_route(&at(-3.0, 4.0, 1.0), &L),
            5.0,
            1e-12,
            "p = (−3, 4, 1) before the start: the start corner is nearest, 5 m (s held at 0, not the line's 4 m)",
        );
        close(
            distance_to_route(&at(2.0, 5.0, 1.0), &L),
            3.0,
            1e-12,
            "p = (2, 5, 1) past the last corner (2, 2, 1): 3 m (s held at 1)",
        );
    }

    #[test]
    fn the_nearest_leg_wins() {
        // Inside the corner: 0.5 from the first leg, 0.25 from the second.
        close(
            distance_to_route(&at(1.75, 0.5, 1.0), &L),
            0.25,
            1e-12,
            "p = (1.75, 0.5, 1) inside the corner: the smaller of its distances to the two legs [m]",
        );
    }

    #[test]
    fn short_routes_and_repeated_corners() {
        let twice = [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0], [2.0, 0.0, 1.0]];
        let d = distance_to_route(&at(0.0, 3.0, 5.0), &twice);
        close(d, 5.0, 1e-12, "a corner given twice (a leg of length 0) is its point: distance [m], not NaN");
        close(
            distance_to_route(&at(1.0, 2.0, 3.0), &[[1.0, 2.0, 1.0]]),
            2.0,
            1e-12,
            "a route of one point: the distance to that point [m]",
        );
        assert_eq!(
            distance_to_route(&at(1.0, 2.0, 3.0), &[]),
            f64::INFINITY,
            "no points: no route, f64::INFINITY"
        );
    }
}

mod hoop_gap {
    use crate::close;
    use nalgebra::Vector3;
    use uas::world::Hoop;

    /// A hoop facing +y, its normal given at length 2 (the task normalises it).
    fn hoop() -> Hoop {
        Hoop { name: "h".into(), centre: [1.0, 2.0, 1.5], normal: [0.0, 2.0, 0.0], radius: 0.3, tube: 0.02 }
    }

    #[test]
    fn at_the_centre_the_gap_is_the_opening() {
        let c = hoop().clearance(&Vector3::new(1.0, 2.0, 1.5), 0.05);
        close(c.along, 0.0, 1e-12, "p at the hoop's centre: d, the distance from its plane [m]");
        close(c.radial, 0.0, 1e-12, "p at the hoop's centre: ρ, the distance from its axis [m]");
        close(c.gap, 0.3 - 0.02 - 0.05, 1e-12, "p at the centre: gap = R − r − vehicle radius [m]");
    }

    #[test]
    fn in_front_and_behind_on_the_axis() {
        let front = hoop().clearance(&Vector3::new(1.0, 2.4, 1.5), 0.05);
        close(
            front.along,
            0.4,
            1e-12,
            "p 0.4 m past the plane on the normal's side (normal given as (0, 2, 0)): d [m], with the unit normal",
        );
        close(
            front.gap,
            0.5 - 0.02 - 0.05,
            1e-12,
            "p on the axis 0.4 m out: gap = √(R² + d²) − r − vehicle radius [m]",
        );
        let behind = hoop().clearance(&Vector3::new(1.0, 1.6, 1.5), 0.05);
        close(behind.along, -0.4, 1e-12, "p 0.4 m before the plane (against the normal): d is negative [m]");
        close(behind.gap, front.gap, 1e-12, "behind the hoop as far as in front: the same gap [m]");
    }

    #[test]
    fn on_the_rim_it_touches() {
        let on_rim = hoop().clearance(&Vector3::new(1.3, 2.0, 1.5), 0.05);
        close(on_rim.radial, 0.3, 1e-12, "p on the rim circle: ρ = R [m]");
        close(on_rim.gap, -0.07, 1e-12, "p on the rim circle: gap = −r − vehicle radius [m], a touch");
        let beside = hoop().clearance(&Vector3::new(1.0, 2.3, 2.2), 0.05);
        close(beside.radial, 0.7, 1e-12, "p = (1, 2.3, 2.2): ρ, measured in the hoop's plane [m]");
        close(beside.along, 0.3, 1e-12, "p = (1, 2.3, 2.2): d [m]");
        close(beside.gap, 0.5 - 0.07, 1e-12, "p = (1, 2.3, 2.2): √((0.7 − 0.3)² + 0.3²) − 0.07 [m]");
    }
}

mod plane_crossing {
    use crate::close;
    use uas::world::{Crossing, Hoop};

    /// A hoop of rim radius 0.3 m (its centre and normal play no part: (d, ρ) are given).
    fn hoop() -> Hoop {
        Hoop { name: "h".into(), centre: [0.0, 0.0, 1.0], normal: [1.0, 0.0, 0.0], radius: 0.3, tube: 0.02 }
    }

    #[track_caller]
    fn crossed(before: (f64, f64), after: (f64, f64), what: &str) -> Crossing {
        hoop().plane_crossing(before, after, 2.5).unwrap_or_else(|| {
            panic!("{what}: (d, ρ) went from {before:?} to {after:?} m: expected a crossing, got None")
        })
    }

    #[test]
    fn a_crossing_is_timed_at_the_later_instant_with_rho_interpolated() {
        let c = crossed((-0.1, 0.0), (0.3, 0.2), "d from −0.1 to 0.3 m, within the rim");
        close(c.time, 2.5, 0.0, "the crossing's time: the later instant's t [s]");
        close(
            c.radial,
            0.05,
            1e-12,
            "the plane is met a quarter of the way (s = 0.1 / 0.4): ρ = 0 + 0.25 · 0.2 [m]",
        );
        assert!(c.forward, "d from below 0 to above 0: forward, in the hoop's direction");
        let c = crossed((0.2, 0.1), (-0.2, 0.3), "d from 0.2 to −0.2 m");
        close(c.radial, 0.2, 1e-12, "met halfway: ρ = (0.1 + 0.3) / 2 [m]");
        assert!(!c.forward, "d from above 0 to below 0: backward, against the normal");
    }

    #[test]
    fn no_crossing_when_d_keeps_its_side() {
        assert_eq!(
            hoop().plane_crossing((-0.2, 0.0), (-0.1, 0.0), 2.5),
            None,
            "d from −0.2 to −0.1 m: still in front, None"
        );
        assert_eq!(
            hoop().plane_crossing((0.1, 0.0), (0.3, 0.0), 2.5),
            None,
            "d from 0.1 to 0.3 m: still behind, None"
        );
    }

    #[test]
    fn d_of_zero_is_on_the_positive_side() {
        let c = crossed((-0.1, 0.1), (0.0, 0.1), "d from −0.1 m to exactly 0");
        assert!(c.forward, "d from −0.1 m to 0: a forward crossing (0 counts as the positive side)");
        assert_eq!(
            hoop().plane_crossing((0.0, 0.1), (0.2, 0.1), 2.5),
            None,
            "d from 0 to 0.2 m: no crossing, 0 is on the positive side already"
        );
    }

    #[test]
    fn a_crossing_outside_the_rim_is_not_a_crossing_of_the_hoop() {
        assert_eq!(
            hoop().plane_crossing((-0.1, 0.2), (0.1, 0.6), 2.5),
            None,
            "d from −0.1 to 0.1 m with ρ from 0.2 to 0.6 m: the plane is met at ρ = 0.4 m, outside the 0.3 m rim: None"
        );
        let c = crossed((-0.1, 0.5), (0.1, 0.0), "ρ from 0.5 to 0 m, the plane met halfway at ρ = 0.25 m");
        close(
            c.radial,
            0.25,
            1e-12,
            "outside the rim before, inside after: ρ where the plane is met [m], within 0.3 m",
        );
    }
}

mod wire_signs {
    use crate::close;
    use uas::hardware::wire::{FirmwareSetpoint, RpytPacket, firmware_velocity_loop_tilt, library_arguments};

    /// What the firmware's attitude controller is asked for when our code passes these arguments:
    /// through the library's packet and the firmware's decode (the thrust lock open). The decode
    /// is written here as crtp_commander_rpyt.c has it (roll and pitch as they are, the yaw rate
    /// negated), so that these checks hold whatever the task `firmware_decode` is doing.
    fn at_the_firmware(roll: f64, pitch: f64, yaw_rate: f64, thrust: u16) -> FirmwareSetpoint {
        let p = RpytPacket::from_library(&library_arguments(roll, pitch, yaw_rate, thrust));
        FirmwareSetpoint { roll: p.roll, pitch: p.pitch, yaw_rate: -p.yaw, thrust: p.thrust as f32 }
    }

    #[test]
    fn forward_arrives_as_the_firmware_forward_pitch() {
        let s = at_the_firmware(0.0, 5.0, 0.0, 30_000);
        let firmware_forward = firmware_velocity_loop_tilt(1.0, 0.0, 1.0).1.signum();
        assert!(
            s.pitch != 0.0 && s.pitch.signum() as f64 == firmware_forward.signum(),
            "θ = +5° (nose down, to fly forward) reached the firmware as pitch {}°: its own velocity loop asks for \
             a pitch of sign {firmware_forward} (nose down in its legacy convention) to go forward",
            s.pitch
        );
        close(s.pitch as f64, -5.0, 1e-6, "θ = +5°: the firmware's legacy pitch [deg], −θ");
        close(s.roll as f64, 0.0, 0.0, "θ = +5° alone: the firmware's roll [deg]");
    }

    #[test]
    fn left_arrives_as_the_firmware_left_roll() {
        let s = at_the_firmware(-4.0, 0.0, 0.0, 30_000);
        let firmware_left = firmware_velocity_loop_tilt(0.0, 1.0, 1.0).0.signum();
        assert!(
            s.roll != 0.0 && s.roll.signum() as f64 == firmware_left.signum(),
            "φ = −4° (left side down, to fly left) reached the firmware as roll {}°: its own velocity loop asks for \
             a roll of sign {firmware_left} to go left",
            s.roll
        );
        close(s.roll as f64, -4.0, 1e-6, "φ = −4°: the firmware's roll [deg], φ as it is");
    }

    #[test]
    fn counter_clockwise_arrives_counter_clockwise() {
        let s = at_the_firmware(0.0, 0.0, 30.0, 30_000);
        close(
            s.yaw_rate as f64,
            30.0,
            1e-6,
            "ψ̇ = +30°/s (counter-clockwise): the firmware's attitudeRate.yaw [deg/s], counter-clockwise positive",
        );
        close(s.pitch as f64, 0.0, 0.0, "ψ̇ alone: the firmware's pitch [deg]");
    }

    #[test]
    fn every_command_arrives_as_itself_with_its_thrust() {
        let s = at_the_firmware(3.0, -2.0, -45.0, 41_000);
        close(s.roll as f64, 3.0, 1e-6, "(φ, θ, ψ̇) = (3°, −2°, −45°/s): roll [deg]");
        close(s.pitch as f64, 2.0, 1e-6, "(φ, θ, ψ̇) = (3°, −2°, −45°/s): the firmware's pitch −θ [deg]");
        close(s.yaw_rate as f64, -45.0, 1e-6, "(φ, θ, ψ̇) = (3°, −2°, −45°/s): yaw rate [deg/s]");
        close(s.thrust as f64, 41_000.0, 0.0, "thrust 41000: the thrust passes as it is");
    }
}

mod firmware_decode {
    use crate::close;
    use uas::hardware::wire::{FirmwareSetpoint, RpytPacket, firmware_decode};

    fn packet(roll: f32, pitch: f32, yaw: f32, thrust: u16) -> RpytPacket {
        RpytPacket { roll, pitch, yaw, thrust }
    }

    #[track_caller]
    fn thrust_is(thrust: u16, locked: bool, want: f32, what: &str) {
        let got = firmware_decode(&packet(0.0, 0.0, 0.0, thrust), locked).thrust;
        close(
            got as f64,
            want as f64,
            0.0,
            &format!("packet thrust {thrust}, {what}: the firmware's thrust [PWM]"),
        );
    }

    #[test]
    fn roll_and_pitch_pass_and_the_yaw_rate_is_inverted() {
        let got = firmware_decode(&packet(3.0, -2.0, 45.0, 30_000), false);
        let want = FirmwareSetpoint { roll: 3.0, pitch: -2.0, yaw_rate: -45.0, thrust: 30_000.0 };
        let what = "packet (roll 3°, pitch −2°, yaw 45°/s, thrust 30000), lock open";
        close(got.roll as f64, want.roll as f64, 0.0, &format!("{what}: attitude.roll [deg], as it is"));
        close(got.pitch as f64, want.pitch as f64, 0.0, &format!("{what}: attitude.pitch [deg], as it is"));
        close(
            got.yaw_rate as f64,
            want.yaw_rate as f64,
            0.0,
            &format!(
                "{what}: attitudeRate.yaw [deg/s], the packet's negated (legacy rate input is inverted)"
            ),
        );
        close(got.thrust as f64, want.thrust as f64, 0.0, &format!("{what}: thrust [PWM], as it is"));
    }

    #[test]
    fn a_clockwise_packet_yaw_asks_for_a_counter_clockwise_turn() {
        // The packet our wire sends for ψ̇ = +30°/s (counter-clockwise) carries −30.
        let got = firmware_decode(&packet(0.0, 0.0, -30.0, 30_000), false);
        close(
            got.yaw_rate as f64,
            30.0,
            0.0,
            "packet yaw −30°/s: attitudeRate.yaw [deg/s], +30 (counter-clockwise positive)",
        );
    }

    #[test]
    fn below_the_idle_thrust_the_motors_stay_off() {
        thrust_is(0, false, 0.0, "lock open: motors off");
        thrust_is(999, false, 0.0, "lock open, below MIN_THRUST 1000: motors off");
        thrust_is(1_000, false, 1_000.0, "lock open, exactly MIN_THRUST 1000: it flies");
    }

    #[test]
    fn above_the_cap_the_thrust_is_capped() {
        thrust_is(60_000, false, 60_000.0, "lock open, exactly MAX_THRUST 60000");
        thrust_is(60_001, false, 60_000.0, "lock open, above MAX_THRUST 60000: capped");
        thrust_is(65_535, false, 60_000.0, "lock open, the largest u16: capped at MAX_THRUST 60000");
    }

    #[test]
    fn a_closed_lock_keeps_the_motors_off_but_decodes_the_attitude() {
        thrust_is(30_000, true, 0.0, "lock closed: motors off whatever the packet asks");
        let got = firmware_decode(&packet(1.5, 2.5, 10.0, 30_000), true);
        close(got.roll as f64, 1.5, 0.0, "lock closed, packet roll 1.5°: attitude.roll [deg], decoded still");
        close(
            got.pitch as f64,
            2.5,
            0.0,
            "lock closed, packet pitch 2.5°: attitude.pitch [deg], decoded still",
        );
        close(
            got.yaw_rate as f64,
            -10.0,
            0.0,
            "lock closed, packet yaw 10°/s: attitudeRate.yaw [deg/s], decoded (negated) still",
        );
    }
}

mod firmware_pid {
    use crate::close;
    use uas::hardware::firmware::pid::{FirmwarePid, FirmwarePidGains};

    fn pid(kp: f32, ki: f32, kd: f32, integration_limit: f32, dt: f32) -> FirmwarePid {
        FirmwarePid::new(FirmwarePidGains { kp, ki, kd, integration_limit }, dt)
    }

    #[track_caller]
    fn output_is(got: f32, want: f32, what: &str) {
        close(got as f64, want as f64, 1e-5, &format!("{what}: the PID's output"));
    }

    #[test]
    fn the_proportional_term_is_kp_times_the_error() {
        let mut p = pid(2.0, 0.0, 0.0, 0.0, 0.5);
        p.reset(1.0);
        p.set_desired(3.0);
        output_is(p.update(1.0, false), 4.0, "K_p = 2, desired 3, measured 1 (unchanged): 2 · (3 − 1)");
    }

    #[test]
    fn the_integral_counts_this_sample_and_is_held_to_its_limit() {
        let mut p = pid(0.0, 1.0, 0.0, 0.8, 0.5);
        p.set_desired(1.0);
        output_is(
            p.update(0.0, false),
            0.5,
            "K_i = 1, dt = 0.5 s, error 1, first sample: the integral 1 · 0.5 is in it already",
        );
        output_is(
            p.update(0.0, false),
            0.8,
            "K_i = 1, dt = 0.5 s, error 1, second sample: integral 1.0 held to its limit 0.8",
        );
        let mut free = pid(0.0, 1.0, 0.0, 0.0, 0.5);
        free.set_desired(1.0);
        for (k, want) in [(1, 0.5), (2, 1.0), (3, 1.5)] {
            output_is(
                free.update(0.0, false),
                want,
                &format!("K_i = 1, dt = 0.5 s, error 1, integration limit 0 (none), sample {k}"),
            );
        }
    }

    #[test]
    fn the_derivative_is_of_the_measurement_not_of_the_error() {
        let mut p = pid(0.0, 0.0, 1.0, 0.0, 0.5);
        p.reset(1.0);
        p.set_desired(5.0);
        output_is(p.update(2.0, false), -2.0, "K_d = 1, dt = 0.5 s, measured 1 → 2: −(2 − 1) / 0.5");
        p.set_desired(100.0);
        output_is(
            p.update(2.0, false),
            0.0,
            "K_d = 1, the desired value jumps 5 → 100, measured 2 again: no derivative kick",
        );
        let mut zero_dt = pid(1.0, 0.0, 1.0, 0.0, 0.0);
        zero_dt.reset(2.0);
        zero_dt.set_desired(3.0);
        output_is(
            zero_dt.update(2.0, false),
            1.0,
            "K_p = K_d = 1, dt = 0, measured 2 unchanged: the derivative 0/0 is NaN and counts 0, K_p · 1 remains",
        );
    }

    #[test]
    fn the_output_is_held_to_its_limit_and_zero_means_none() {
        let mut p = pid(10.0, 0.0, 0.0, 0.0, 0.5);
        p.set_output_limit(3.0);
        p.set_desired(1.0);
        output_is(p.update(0.0, false), 3.0, "K_p = 10, error 1, output limit 3: 10 held to 3");
        output_is(p.update(2.0, false), -3.0, "K_p = 10, error −1, output limit 3: −10 held to −3");
        p.set_output_limit(0.0);
        output_is(p.update(2.0, false), -10.0, "K_p = 10, error −1, output limit 0 (none)");
    }

    #[test]
    fn a_yaw_angle_wraps_its_error_and_its_change() {
        // From 179° to −178°: the heading moved +3° across ±180°; the error −179 − (−178) = −1°.
        let mut p = pid(1.0, 0.0, 0.5, 0.0, 0.5);
        p.reset(179.0);
        p.set_desired(-179.0);
        output_is(
            p.update(-178.0, true),
            -4.0,
            "yaw angle 179° → −178°, desired −179°, K_p = 1, K_d = 0.5, dt = 0.5 s: −1 + 0.5 · (−3 / 0.5)",
        );
        let mut plain = pid(1.0, 0.0, 0.5, 0.0, 0.5);
        plain.reset(179.0);
        plain.set_desired(-179.0);
        output_is(
            plain.update(-178.0, false),
            356.0,
            "the same numbers, not a yaw angle (nothing wrapped): −1 + 0.5 · (357 / 0.5)",
        );
    }
}
