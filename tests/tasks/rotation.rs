//! Checks of the Rotations chapter's tasks.

mod hamilton_product {
    use crate::close;
    use nalgebra::Vector3;
    use uas::rotation::Quat;
    use uas::rotation::kernels::hamilton;

    fn q(w: f64, x: f64, y: f64, z: f64) -> Quat {
        Quat { w, x, y, z }
    }

    #[track_caller]
    fn same(got: Quat, want: Quat, what: &str) {
        let (g, w) = ([got.w, got.x, got.y, got.z], [want.w, want.x, want.y, want.z]);
        assert!(
            g.iter().zip(&w).all(|(a, b)| (a - b).abs() < 1e-12),
            "{what}: got (w, x, y, z) = {g:?}, expected {w:?}"
        );
    }

    #[test]
    fn the_units_multiply_as_hamilton_wrote() {
        let (one, i, j, k) =
            (q(1.0, 0.0, 0.0, 0.0), q(0.0, 1.0, 0.0, 0.0), q(0.0, 0.0, 1.0, 0.0), q(0.0, 0.0, 0.0, 1.0));
        same(hamilton(&i, &j), k, "i ⊗ j must be k");
        same(hamilton(&j, &i), q(0.0, 0.0, 0.0, -1.0), "j ⊗ i must be −k (the product does not commute)");
        same(hamilton(&j, &k), i, "j ⊗ k must be i");
        same(hamilton(&k, &i), j, "k ⊗ i must be j");
        same(hamilton(&i, &i), q(-1.0, 0.0, 0.0, 0.0), "i ⊗ i must be −1");
        same(hamilton(&one, &q(0.5, -1.0, 2.0, 3.0)), q(0.5, -1.0, 2.0, 3.0), "1 ⊗ q must be q");
    }

    #[test]
    fn a_worked_product() {
        // (1 + 2i + 3j + 4k)(5 + 6i + 7j + 8k), multiplied out by hand.
        same(
            hamilton(&q(1.0, 2.0, 3.0, 4.0), &q(5.0, 6.0, 7.0, 8.0)),
            q(-60.0, 12.0, 30.0, 24.0),
            "(1, 2, 3, 4) ⊗ (5, 6, 7, 8)",
        );
    }

    #[test]
    fn the_product_rotates_by_q_first_then_p() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let about_z = q(h, 0.0, 0.0, h); // 90° about z
        let about_x = q(h, h, 0.0, 0.0); // 90° about x
        let v = Vector3::new(1.0, 0.0, 0.0);
        // x → y (about z), then y → z (about x).
        let r = hamilton(&about_x, &about_z).rotate(&v);
        for (got, want, axis) in [(r.x, 0.0, "x"), (r.y, 0.0, "y"), (r.z, 1.0, "z")] {
            close(
                got,
                want,
                1e-12,
                &format!(
                    "(90° about x) ⊗ (90° about z) applied to +x: its {axis} component (about z first takes +x to +y, then about x to +z)"
                ),
            );
        }
    }
}

/// The largest entry of |a − b|.
fn gap(a: &nalgebra::Matrix3<f64>, b: &nalgebra::Matrix3<f64>) -> f64 {
    (a - b).abs().max()
}

/// A matrix as rows, for a failure message.
fn rows(m: &nalgebra::Matrix3<f64>) -> String {
    let r = |i: usize| {
        format!("[{}, {}, {}]", crate::short(m[(i, 0)]), crate::short(m[(i, 1)]), crate::short(m[(i, 2)]))
    };
    format!("[{}, {}, {}]", r(0), r(1), r(2))
}

mod elementary_rotation {
    use super::{gap, rows};
    use nalgebra::{Matrix3, Vector3};
    use std::f64::consts::FRAC_PI_2;
    use uas::rotation::euler::{Axis, elementary};

    #[track_caller]
    fn takes(axis: Axis, angle: f64, from: Vector3<f64>, to: Vector3<f64>, what: &str) {
        let got = elementary(axis, angle) * from;
        assert!(
            (got - to).abs().max() < 1e-12,
            "{what}: R{}({angle:.4} rad) took {:?} to {:?}, expected {:?} (counter-clockwise seen from the axis's tip)",
            axis.name(),
            from.as_slice(),
            got.as_slice(),
            to.as_slice(),
        );
    }

    #[test]
    fn a_quarter_turn_about_each_axis_follows_the_right_hand_rule() {
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        takes(Axis::Z, FRAC_PI_2, x, y, "a quarter turn about z must take +x to +y");
        takes(Axis::Z, FRAC_PI_2, y, -x, "a quarter turn about z must take +y to −x");
        takes(Axis::X, FRAC_PI_2, y, z, "a quarter turn about x must take +y to +z");
        takes(Axis::X, FRAC_PI_2, z, -y, "a quarter turn about x must take +z to −y");
        takes(Axis::Y, FRAC_PI_2, z, x, "a quarter turn about y must take +z to +x");
        takes(Axis::Y, FRAC_PI_2, x, -z, "a quarter turn about y must take +x to −z");
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            takes(axis, 0.7, axis.unit(), axis.unit(), "the axis itself must not move");
            takes(
                axis,
                -FRAC_PI_2,
                Vector3::new(0.3, -0.2, 0.5),
                elementary(axis, FRAC_PI_2).transpose() * Vector3::new(0.3, -0.2, 0.5),
                "a negative angle must turn the other way (the transpose)",
            );
        }
    }

    #[test]
    fn a_worked_angle_about_each_axis() {
        // 30°: cos = √3/2, sin = 1/2, entries by hand.
        let (c, s) = (3f64.sqrt() / 2.0, 0.5);
        let a = std::f64::consts::FRAC_PI_6;
        for (axis, want) in [
            (Axis::X, Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)),
            (Axis::Y, Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)),
            (Axis::Z, Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)),
        ] {
            let got = elementary(axis, a);
            assert!(
                gap(&got, &want) < 1e-12,
                "R{}(30°) row by row: got {}, expected {}",
                axis.name(),
                rows(&got),
                rows(&want)
            );
        }
    }
}

mod angle_about_axis {
    use crate::close;
    use nalgebra::Vector3;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    use uas::rotation::euler::angle_about;

    #[track_caller]
    fn angle(axis: [f64; 3], from: [f64; 3], to: [f64; 3], want: f64, tol: f64, what: &str) {
        let got = angle_about(&Vector3::from(axis), &Vector3::from(from), &Vector3::from(to));
        close(got, want, tol, &format!("{what} [rad]"));
    }

    #[test]
    fn quarter_turns_and_their_signs() {
        angle(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            FRAC_PI_2,
            1e-15,
            "about +z, from +x to +y: +90°",
        );
        angle(
            [0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            -FRAC_PI_2,
            1e-15,
            "about +z, from +y to +x: −90° (clockwise seen from +z)",
        );
        angle(
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            -FRAC_PI_2,
            1e-15,
            "about −z, from +x to +y: −90°",
        );
        angle(
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            FRAC_PI_2,
            1e-15,
            "about +x, from +y to +z: +90°",
        );
        angle(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
            -3.0 * FRAC_PI_4,
            1e-15,
            "about +z, from +x to (−1, −1, 0): −135°",
        );
    }

    #[test]
    fn lengths_and_components_along_the_axis_do_not_count() {
        angle(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [3.0, 3.0, 0.0],
            FRAC_PI_4,
            1e-15,
            "about +z, from +x to (3, 3, 0): +45°, whatever the length",
        );
        angle(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 5.0],
            [0.0, 2.0, -3.0],
            FRAC_PI_2,
            1e-15,
            "about +z, from (1, 0, 5) to (0, 2, −3): +90°, the z parts do not turn",
        );
    }

    #[test]
    fn a_tiny_angle_is_accurate() {
        angle(
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [1.0, 1e-9, 0.0],
            1e-9,
            1e-20,
            "about +z, from +x to (1, 1e-9, 0): 1e-9 (acos of the cosine loses it; atan2 does not)",
        );
    }
}

mod quaternion_axis_angle {
    use crate::close;
    use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};
    use uas::rotation::{AxisAngleCase, Quat};

    fn q(w: f64, x: f64, y: f64, z: f64) -> Quat {
        Quat { w, x, y, z }
    }

    #[track_caller]
    fn case_is(got: AxisAngleCase, want: AxisAngleCase, what: &str) {
        assert!(got == want, "{what}: got the case {got:?}, expected {want:?}");
    }

    #[track_caller]
    fn axis_is(got: Option<[f64; 3]>, want: [f64; 3], what: &str) {
        let a = got.unwrap_or_else(|| {
            panic!("{what}: the axis is None, expected {want:?} (None only for the identity)")
        });
        assert!(
            a.iter().zip(&want).all(|(g, w)| (g - w).abs() < 1e-12),
            "{what}: the axis is {a:?}, expected the unit vector {want:?}"
        );
    }

    #[test]
    fn a_quarter_turn_and_a_turn_read_the_other_way() {
        let h = FRAC_1_SQRT_2;
        let a = q(h, 0.0, 0.0, h).axis_angle();
        close(a.angle, FRAC_PI_2, 1e-12, "the angle of (cos 45°, 0, 0, sin 45°), 90° about z [rad]");
        axis_is(a.axis, [0.0, 0.0, 1.0], "the axis of 90° about z");
        case_is(a.case, AxisAngleCase::General, "90° about z is neither the identity nor a half turn");
        // −q: the same orientation, read as it stands: 270° about z.
        let b = q(-h, 0.0, 0.0, -h).axis_angle();
        close(
            b.angle,
            3.0 * FRAC_PI_2,
            1e-12,
            "the angle of −(cos 45°, 0, 0, sin 45°), read as it stands, in [0, 2π] [rad]",
        );
        axis_is(
            b.axis,
            [0.0, 0.0, -1.0],
            "the axis of −(cos 45°, 0, 0, sin 45°): (x, y, z) / sin(angle/2) with sin(angle/2) ≥ 0",
        );
    }

    #[test]
    fn the_axis_is_a_unit_vector() {
        // 120° about (1, 1, 1)/√3: q = (1/2, 1/2, 1/2, 1/2).
        let a = q(0.5, 0.5, 0.5, 0.5).axis_angle();
        close(a.angle, 2.0 * PI / 3.0, 1e-12, "the angle of (1/2, 1/2, 1/2, 1/2) [rad]");
        let n = 1.0 / 3f64.sqrt();
        axis_is(a.axis, [n, n, n], "the axis of (1/2, 1/2, 1/2, 1/2): (x, y, z) divided by its length");
    }

    #[test]
    fn a_small_angle_is_accurate() {
        // 2e-7 rad about x: cos(1e-7) is 1 − 5e-15, where acos has lost about half its digits.
        let (s, c) = 1e-7f64.sin_cos();
        let a = q(c, s, 0.0, 0.0).axis_angle();
        close(
            a.angle / 2e-7,
            1.0,
            1e-12,
            "the angle of (cos 1e-7, sin 1e-7, 0, 0), divided by its true value 2e-7 rad (2 atan2(s, w) keeps every digit; 2 acos(w) does not)",
        );
    }

    #[test]
    fn the_identity_and_the_half_turn() {
        let a = Quat::IDENTITY.axis_angle();
        case_is(a.case, AxisAngleCase::Identity, "1 + 0i + 0j + 0k is the identity");
        assert!(
            a.axis.is_none(),
            "the identity has no axis (every axis is an answer): got {:?}, expected None",
            a.axis
        );
        close(a.angle, 0.0, 0.0, "the angle of the identity [rad]");
        let tiny = q(1.0, 1e-14, 0.0, 0.0).axis_angle();
        case_is(
            tiny.case,
            AxisAngleCase::Identity,
            "(1, 1e-14, 0, 0): |(x, y, z)| below HALF_ANGLE_EPS counts as the identity",
        );
        let half = q(0.0, 0.0, 1.0, 0.0).axis_angle();
        case_is(half.case, AxisAngleCase::HalfTurn, "(0, 0, 1, 0), w = 0, is a half turn");
        close(half.angle, PI, 1e-12, "the angle of the half turn (0, 0, 1, 0) [rad]");
        axis_is(half.axis, [0.0, 1.0, 0.0], "the axis of the half turn (0, 0, 1, 0)");
        let near = q(1e-13, 1.0, 0.0, 0.0).axis_angle();
        case_is(
            near.case,
            AxisAngleCase::HalfTurn,
            "(1e-13, 1, 0, 0): |w| below HALF_ANGLE_EPS counts as a half turn",
        );
    }
}

mod trace_formula {
    use crate::close;
    use nalgebra::Matrix3;
    use std::f64::consts::{FRAC_PI_2, PI};
    use uas::rotation::{RotationError, TraceFormula};

    #[track_caller]
    fn formula(m: &Matrix3<f64>, what: &str) -> TraceFormula {
        TraceFormula::of(m)
            .unwrap_or_else(|e| panic!("{what}: expected the formula's answer, got the error \"{e}\""))
    }

    #[track_caller]
    fn axis_is(t: &TraceFormula, want: [f64; 3], what: &str) {
        let Some(axis) = t.axis else { panic!("{what}: got no axis, expected {want:?}") };
        for (i, name) in ["x", "y", "z"].iter().enumerate() {
            close(axis[i], want[i], 1e-12, &format!("{what}: the axis's {name}"));
        }
    }

    #[test]
    fn a_quarter_turn_about_z_and_a_third_of_a_turn_about_the_diagonal() {
        let quarter = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let t = formula(&quarter, "Rz(90°)");
        close(t.trace, 1.0, 1e-15, "Rz(90°): tr R");
        close(t.cos_angle, 0.0, 1e-15, "Rz(90°): cos a = (tr R − 1)/2");
        close(t.angle, FRAC_PI_2, 1e-15, "Rz(90°): the angle a [rad]");
        axis_is(&t, [0.0, 0.0, 1.0], "Rz(90°): (R32 − R23, R13 − R31, R21 − R12) / (2 sin a)");
        // x → y → z → x: 120° about (1, 1, 1)/√3; the skew part is (1, 1, 1), 2 sin 120° = √3.
        let third = Matrix3::new(0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let t = formula(&third, "the matrix taking x to y, y to z, z to x");
        close(t.cos_angle, -0.5, 1e-15, "x → y → z → x: cos a = (tr R − 1)/2 with tr R = 0");
        close(t.angle, 2.0 * PI / 3.0, 1e-15, "x → y → z → x: the angle a [rad], 120°");
        let n = 1.0 / 3f64.sqrt();
        axis_is(&t, [n, n, n], "x → y → z → x: the axis, (1, 1, 1)/√3");
    }

    #[test]
    fn no_axis_at_the_identity_nor_at_a_half_turn() {
        let t = formula(&Matrix3::identity(), "the identity");
        close(t.angle, 0.0, 0.0, "the identity: the angle a");
        assert!(t.axis.is_none(), "the identity: 2 sin a = 0, expected no axis, got {:?}", t.axis);
        let half = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        let t = formula(&half, "a half turn about x, diag(1, −1, −1)");
        close(t.cos_angle, -1.0, 0.0, "a half turn about x: cos a = (tr R − 1)/2 with tr R = −1");
        close(t.angle, PI, 1e-15, "a half turn about x: the angle a [rad]");
        assert!(
            t.axis.is_none(),
            "a half turn about x: R − Rᵀ = 0 and 2 sin a = 0, expected no axis (the formula fails there), got {:?}",
            t.axis
        );
        // Rounding above 3 in the trace: (tr R − 1)/2 just over 1 must clamp to 1, not give acos = NaN.
        let t = formula(&(Matrix3::identity() * (1.0 + 1e-9)), "the identity times 1 + 1e-9 (rounding)");
        close(t.cos_angle, 1.0, 0.0, "the identity times 1 + 1e-9: cos a clamped to [−1, 1]");
        close(t.angle, 0.0, 0.0, "the identity times 1 + 1e-9: the angle a");
    }

    #[test]
    fn a_matrix_that_is_not_a_rotation_is_an_error() {
        let got = TraceFormula::of(&(Matrix3::identity() * 2.0));
        assert!(
            matches!(got, Err(RotationError::NotOrthonormal { .. })),
            "2 I: not orthonormal, expected Err(RotationError::NotOrthonormal), got {got:?}"
        );
        let got = TraceFormula::of(&Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0));
        assert!(
            matches!(got, Err(RotationError::Reflection { .. })),
            "diag(1, 1, −1): a reflection, expected Err(RotationError::Reflection), got {got:?}"
        );
    }
}

mod matrix_to_quaternion {
    use crate::close;
    use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
    use std::f64::consts::FRAC_1_SQRT_2;
    use uas::rotation::quaternion::quat_from_matrix_unchecked;

    #[track_caller]
    fn quaternion_is(m: &Matrix3<f64>, want: [f64; 4], tol: f64, what: &str) {
        let q = quat_from_matrix_unchecked(m);
        for (i, (got, name)) in [q.w, q.x, q.y, q.z].into_iter().zip(["w", "x", "y", "z"]).enumerate() {
            close(got, want[i], tol, &format!("{what}: the quaternion's {name}"));
        }
    }

    #[test]
    fn the_identity_and_quarter_turns() {
        quaternion_is(&Matrix3::identity(), [1.0, 0.0, 0.0, 0.0], 1e-15, "the identity");
        let h = FRAC_1_SQRT_2;
        quaternion_is(
            &Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            [h, 0.0, 0.0, h],
            1e-15,
            "Rz(90°), taking +x to +y: (cos 45°, 0, 0, sin 45°)",
        );
        quaternion_is(
            &Matrix3::new(0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            [h, 0.0, 0.0, -h],
            1e-15,
            "Rz(−90°) (or 270°): (cos 45°, 0, 0, −sin 45°), the sign with w ≥ 0",
        );
    }

    #[test]
    fn half_turns_where_w_is_zero() {
        quaternion_is(
            &Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0),
            [0.0, 1.0, 0.0, 0.0],
            1e-15,
            "the half turn about x, diag(1, −1, −1) (tr R = −1)",
        );
        quaternion_is(
            &Matrix3::new(-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0),
            [0.0, 0.0, 1.0, 0.0],
            1e-15,
            "the half turn about y, diag(−1, 1, −1)",
        );
        quaternion_is(
            &Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0),
            [0.0, 0.0, 0.0, 1.0],
            1e-15,
            "the half turn about z, diag(−1, −1, 1)",
        );
        // R = 2 n nᵀ − I with n = (1, 1, 0)/√2: x and y swapped, z reversed.
        let h = FRAC_1_SQRT_2;
        quaternion_is(
            &Matrix3::new(0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, -1.0),
            [0.0, h, h, 0.0],
            1e-15,
            "the half turn about (1, 1, 0)/√2",
        );
    }

    #[test]
    fn back_from_the_matrix_of_a_quaternion() {
        // Matrices made by nalgebra from known unit quaternions (w ≥ 0), each square the largest once.
        for q in [[0.9, 0.3, -0.2, 0.1], [0.2, 0.9, 0.3, -0.1], [0.1, -0.3, 0.9, 0.2], [0.3, 0.1, -0.2, -0.9]]
        {
            let unit = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
            let m = unit.to_rotation_matrix().into_inner();
            let want = [unit.w, unit.i, unit.j, unit.k];
            quaternion_is(&m, want, 1e-12, &format!("the matrix of the unit quaternion {want:.3?}"));
        }
        // Near a half turn: 179.9999° about (1, 2, 3)/√14.
        let axis = nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0));
        let unit = UnitQuaternion::from_axis_angle(&axis, std::f64::consts::PI - 1e-6);
        let want = [unit.w, unit.i, unit.j, unit.k];
        let q = quat_from_matrix_unchecked(&unit.to_rotation_matrix().into_inner());
        let got = [q.w, q.x, q.y, q.z];
        let worst = got.iter().zip(want).map(|(g, w)| (g - w).abs()).fold(0.0, f64::max);
        assert!(
            worst < 1e-12,
            "179.9999° about (1, 2, 3)/√14: got q = {got:?}, expected {want:?}, a difference of {worst:e} (near a half turn w is small: divide by the largest square's root, not by w's)"
        );
    }
}

mod shortest_arc {
    use crate::close;
    use nalgebra::Vector3;
    use uas::rotation::RotationError;
    use uas::rotation::quaternion::VectorPairCase;
    use uas::rotation::quaternion::quaternion_between;

    #[track_caller]
    fn turns(v: Vector3<f64>, w: Vector3<f64>, case: VectorPairCase) {
        let (q, got_case) = quaternion_between(&v, &w).expect("two unit vectors must give a quaternion");
        let what = format!("v = {:?}, w = {:?}", v.as_slice(), w.as_slice());
        close(q.norm(), 1.0, 1e-12, &format!("{what}: |q| (the quaternion must be a unit quaternion)"));
        let r = q.rotate(&v);
        let why = if v.dot(&w) < -0.5 {
            "opposite vectors: a half turn about an axis ⟂ v"
        } else {
            "the quaternion must turn v onto w, not w onto v"
        };
        assert!((r - w).abs().max() < 1e-12, "{what}: q turned v to {:?}, expected w ({why})", r.as_slice());
        close(
            q.angle(),
            v.dot(&w).clamp(-1.0, 1.0).acos(),
            1e-9,
            &format!("{what}: the rotation angle of q (the shortest arc is the angle between v and w) [rad]"),
        );
        assert!(got_case == case, "{what}: got the case {got_case:?}, expected {case:?}");
    }

    #[test]
    fn general_pairs() {
        turns(Vector3::x(), Vector3::y(), VectorPairCase::General);
        turns(Vector3::new(0.6, 0.8, 0.0), Vector3::new(0.0, 0.6, -0.8), VectorPairCase::General);
        turns(Vector3::z(), Vector3::new(0.0, 0.6, -0.8), VectorPairCase::General);
        // 90° about z from +x to +y is (cos 45°, 0, 0, sin 45°) exactly.
        let (q, _) = quaternion_between(&Vector3::x(), &Vector3::y()).unwrap();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        for (got, want, c) in [(q.w, h, "w"), (q.x, 0.0, "x"), (q.y, 0.0, "y"), (q.z, h, "z")] {
            close(got, want, 1e-12, &format!("the quaternion from +x to +y, its {c} (90° about +z, w ≥ 0)"));
        }
    }

    #[test]
    fn parallel_and_antiparallel() {
        turns(Vector3::y(), Vector3::y(), VectorPairCase::Parallel);
        let (q, _) = quaternion_between(&Vector3::y(), &Vector3::y()).unwrap();
        close(q.w, 1.0, 0.0, "v = w: the identity's w");
        turns(Vector3::x(), -Vector3::x(), VectorPairCase::Antiparallel);
        turns(Vector3::new(0.6, 0.0, 0.8), Vector3::new(-0.6, 0.0, -0.8), VectorPairCase::Antiparallel);
        // v = +x: its smallest component is y (the first of y and z), so the axis is x × y = +z.
        let (q, _) = quaternion_between(&Vector3::x(), &-Vector3::x()).unwrap();
        for (got, want, c) in [(q.w, 0.0, "w"), (q.x, 0.0, "x"), (q.y, 0.0, "y"), (q.z, 1.0, "z")] {
            close(got, want, 1e-12, &format!("v = +x, w = −x: a half turn about v × e_y = +z, its {c}"));
        }
    }

    #[test]
    fn not_a_unit_vector_is_an_error() {
        let got = quaternion_between(&Vector3::new(2.0, 0.0, 0.0), &Vector3::y());
        assert!(
            matches!(got, Err(RotationError::NotUnit { .. })),
            "v = (2, 0, 0) is not a unit vector: got {got:?}, expected Err(NotUnit)"
        );
        let got = quaternion_between(&Vector3::x(), &Vector3::zeros());
        assert!(
            matches!(got, Err(RotationError::NotUnit { .. })),
            "w = 0 is not a unit vector: got {got:?}, expected Err(NotUnit)"
        );
    }
}

mod antiparallel_axis {
    use crate::close;
    use nalgebra::Vector3;
    use uas::rotation::quaternion::perpendicular_axis;

    #[track_caller]
    fn axis(v: Vector3<f64>, want: Vector3<f64>, what: &str) {
        let got = perpendicular_axis(&v);
        for (i, c) in ["x", "y", "z"].iter().enumerate() {
            close(got[i], want[i], 1e-12, &format!("v = {:?}: the axis's {c} ({what})", v.as_slice()));
        }
    }

    #[test]
    fn on_the_coordinate_axes_the_first_tie_wins() {
        axis(Vector3::x(), Vector3::z(), "y and z tie at 0, take e_y: x × y = +z");
        axis(-Vector3::x(), -Vector3::z(), "e_y again: (−x) × y = −z");
        axis(Vector3::y(), -Vector3::z(), "x and z tie, take e_x: y × x = −z");
        axis(Vector3::z(), Vector3::y(), "x and y tie, take e_x: z × x = +y");
    }

    #[test]
    fn the_smallest_component_in_size_not_in_value() {
        // |0.28| is the smallest size; −0.768 is only the smallest value.
        axis(
            Vector3::new(0.576, -0.768, 0.28),
            Vector3::new(-0.8, -0.6, 0.0),
            "e = e_z: v × e_z = (v_y, −v_x, 0) = (−0.768, −0.576, 0), over its length 0.96",
        );
        axis(
            Vector3::new(0.6, 0.8, 0.0),
            Vector3::new(0.8, -0.6, 0.0),
            "the data file's antiparallel pair: e = e_z, v × e_z = (0.8, −0.6, 0)",
        );
    }

    #[test]
    fn any_length_gives_a_unit_axis_perpendicular_to_v() {
        axis(Vector3::new(0.0, 0.0, 2.0), Vector3::y(), "e = e_x: (0, 0, 2) × x = (0, 2, 0), normalised");
        for v in [Vector3::new(3.0, -4.0, 12.0), Vector3::new(-1.0, 1.0, 1.0), Vector3::new(1e-3, 0.0, -1e-3)]
        {
            let n = perpendicular_axis(&v);
            close(
                n.norm(),
                1.0,
                1e-12,
                &format!("v = {:?}: |axis| (it must be a unit vector)", v.as_slice()),
            );
            close(n.dot(&v), 0.0, 1e-12, &format!("v = {:?}: axis · v (the axis must be ⟂ v)", v.as_slice()));
        }
    }
}

mod rotate_two_cross {
    use crate::close;
    use std::f64::consts::FRAC_1_SQRT_2;
    use uas::rotation::Quat;
    use uas::rotation::kernels::{rotate_sandwich, rotate_two_cross};
    use uas::rotation::scalar::{Counted, count_ops};

    #[track_caller]
    fn rotated(q: &Quat<f64>, v: [f64; 3], want: [f64; 3], what: &str) {
        let got = rotate_two_cross(q, &v);
        for (i, name) in ["x", "y", "z"].iter().enumerate() {
            close(got[i], want[i], 1e-12, &format!("{what}: the rotated vector's {name}"));
        }
    }

    #[test]
    fn a_quarter_turn_about_z_by_hand() {
        let q = Quat { w: FRAC_1_SQRT_2, x: 0.0, y: 0.0, z: FRAC_1_SQRT_2 };
        rotated(
            &q,
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            "90° about z, q = (cos 45°, 0, 0, sin 45°), v = +x: +y",
        );
        rotated(&q, [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], "90° about z, v = +y: −x");
        rotated(&q, [0.0, 0.0, 2.0], [0.0, 0.0, 2.0], "90° about z, v = (0, 0, 2) along the axis: unchanged");
        rotated(&Quat::IDENTITY, [1.0, 2.0, 3.0], [1.0, 2.0, 3.0], "q = 1, v = (1, 2, 3): unchanged");
    }

    #[test]
    fn the_same_as_the_sandwich() {
        // 120° about (1, −1, 1)/√3 (the quaternion §1.6 counts with), and a general unit one.
        let n = (0.9f64 * 0.9 + 0.3 * 0.3 + 0.2 * 0.2 + 0.1 * 0.1).sqrt();
        for q in [
            Quat { w: 0.5, x: 0.5, y: -0.5, z: 0.5 },
            Quat { w: 0.9 / n, x: 0.3 / n, y: -0.2 / n, z: 0.1 / n },
        ] {
            let v = [1.0, 2.0, 3.0];
            let want = rotate_sandwich(&q, &v);
            rotated(
                &q,
                v,
                want,
                &format!("q = {:?}, v = (1, 2, 3): the vector part of q ⊗ (0, v) ⊗ q*", q.components()),
            );
        }
    }

    #[test]
    fn eighteen_multiplications_and_twelve_additions() {
        let c = Counted;
        let q = Quat { w: c(0.5), x: c(0.5), y: c(-0.5), z: c(0.5) };
        let (_, ops) = count_ops(|| rotate_two_cross(&q, &[c(1.0), c(2.0), c(3.0)]));
        let got = (ops.multiplications, ops.additions, ops.negations, ops.divisions, ops.square_roots);
        assert!(
            got == (18, 12, 0, 0, 0),
            "operations of one call (what §1.6 counts): got {} multiplications, {} additions, {} negations, {} divisions, {} square roots, expected 18, 12, 0, 0, 0 (two cross products at 6M + 3A, t = 2 (u × v) and w t at 3M each, six additions)",
            got.0,
            got.1,
            got.2,
            got.3,
            got.4
        );
    }
}

mod quaternion_to_matrix {
    use super::{gap, rows};
    use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
    use uas::rotation::{Quat, kernels::quat_to_matrix, to_matrix};

    fn matrix(w: f64, x: f64, y: f64, z: f64) -> Matrix3<f64> {
        to_matrix(&quat_to_matrix(&Quat { w, x, y, z }))
    }

    #[test]
    fn the_identity_and_a_quarter_turn() {
        let got = matrix(1.0, 0.0, 0.0, 0.0);
        assert!(
            gap(&got, &Matrix3::identity()) < 1e-15,
            "the matrix of 1 + 0i + 0j + 0k: got {}, expected the identity",
            rows(&got)
        );
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let got = matrix(h, 0.0, 0.0, h);
        let want = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        assert!(
            gap(&got, &want) < 1e-12,
            "90° about z, (cos 45°, 0, 0, sin 45°), takes +x to +y: got {}, expected {}",
            rows(&got),
            rows(&want)
        );
    }

    #[test]
    fn a_general_quaternion_and_its_negative() {
        let n = 30f64.sqrt();
        let (w, x, y, z) = (1.0 / n, 2.0 / n, 3.0 / n, 4.0 / n);
        // nalgebra's own conversion, for reference.
        let want =
            UnitQuaternion::new_normalize(Quaternion::new(w, x, y, z)).to_rotation_matrix().into_inner();
        let got = matrix(w, x, y, z);
        assert!(
            gap(&got, &want) < 1e-12,
            "the matrix of (1, 2, 3, 4)/√30: got {}, expected {}",
            rows(&got),
            rows(&want)
        );
        let neg = matrix(-w, -x, -y, -z);
        assert!(
            gap(&neg, &want) < 1e-12,
            "q and −q are one rotation, so one matrix: −(1, 2, 3, 4)/√30 gave {}",
            rows(&neg)
        );
    }
}

mod euler_rate_matrix {
    use super::{gap, rows};
    use nalgebra::{Matrix3, Vector3};
    use std::f64::consts::FRAC_PI_2;
    use uas::rotation::RotationError;
    use uas::rotation::euler::{euler_rate_matrix, euler_rate_matrix_inverse, zyx_matrix};

    #[test]
    fn level_and_rolled_by_a_quarter_turn() {
        let w = euler_rate_matrix(0.0, 0.0).unwrap();
        assert!(
            gap(&w, &Matrix3::identity()) < 1e-15,
            "W(0, 0): level, each rate is about its own body axis: got {}, expected the identity",
            rows(&w)
        );
        // Rolled 90°: pitching turns about body −z... by hand: columns e_x, (0, cos φ, −sin φ), (−sin θ, sin φ cos θ, cos φ cos θ).
        let w = euler_rate_matrix(FRAC_PI_2, 0.0).unwrap();
        let want = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
        assert!(
            gap(&w, &want) < 1e-12,
            "W(φ = 90°, θ = 0): θ̇ turns about body −z, ψ̇ about body +y: got {}, expected {}",
            rows(&w),
            rows(&want)
        );
        let w = euler_rate_matrix(0.0, FRAC_PI_2).unwrap();
        let want = Matrix3::new(1.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        assert!(
            gap(&w, &want) < 1e-12,
            "W(φ = 0, θ = 90°): ψ̇ turns about body −x, like φ̇ (gimbal lock, W singular): got {}, expected {}",
            rows(&w),
            rows(&want)
        );
    }

    #[test]
    fn w_agrees_with_the_rotation_it_differentiates() {
        // ω_B = (Rᵀ Ṙ)^∨, Ṙ by central differences of R = Rz(ψ) Ry(θ) Rx(φ).
        let (angles, rates) = ([0.4, -0.3, 1.1], [0.3, -0.2, 0.5]);
        let r = |t: f64| {
            zyx_matrix(angles[0] + rates[0] * t, angles[1] + rates[1] * t, angles[2] + rates[2] * t).unwrap()
        };
        let h = 1e-6;
        let s = r(0.0).transpose() * (r(h) - r(-h)) / (2.0 * h);
        let omega = Vector3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)]);
        let got = euler_rate_matrix(angles[0], angles[1]).unwrap() * Vector3::from(rates);
        assert!(
            (got - omega).abs().max() < 1e-8,
            "W(φ = 0.4, θ = −0.3) (φ̇, θ̇, ψ̇) with rates (0.3, −0.2, 0.5): got ω_B = {:?}, expected {:?} (from R(t) itself)",
            got.as_slice(),
            omega.as_slice()
        );
        let wi = euler_rate_matrix_inverse(angles[0], angles[1]).unwrap();
        let back = euler_rate_matrix(angles[0], angles[1]).unwrap() * wi;
        assert!(
            gap(&back, &Matrix3::identity()) < 1e-12,
            "W times the library's closed-form W⁻¹ at (0.4, −0.3): got {}, expected the identity",
            rows(&back)
        );
    }

    #[test]
    fn a_non_finite_angle_is_an_error() {
        let got = euler_rate_matrix(f64::NAN, 0.0);
        assert!(
            matches!(got, Err(RotationError::NotFinite { .. })),
            "φ = NaN: got {got:?}, expected Err(NotFinite)"
        );
        let got = euler_rate_matrix(0.0, f64::INFINITY);
        assert!(
            matches!(got, Err(RotationError::NotFinite { .. })),
            "θ = ∞: got {got:?}, expected Err(NotFinite)"
        );
    }
}

mod euler_rate_inverse {
    use super::{gap, rows};
    use nalgebra::{Matrix3, Vector3};
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, SQRT_2};
    use uas::rotation::RotationError;
    use uas::rotation::euler::{euler_rate_matrix, euler_rate_matrix_inverse};

    #[track_caller]
    fn inverse_is(phi: f64, theta: f64, want: &Matrix3<f64>, what: &str) {
        let got = euler_rate_matrix_inverse(phi, theta)
            .unwrap_or_else(|e| panic!("{what}: expected a matrix, got the error \"{e}\""));
        assert!(gap(&got, want) < 1e-12, "{what}: got W⁻¹ = {}, expected {}", rows(&got), rows(want));
    }

    #[test]
    fn by_hand_at_three_attitudes() {
        inverse_is(
            0.0,
            0.0,
            &Matrix3::identity(),
            "W⁻¹(φ = 0, θ = 0): level, each rate is its own body rate",
        );
        // θ̇ = cos φ q − sin φ r and ψ̇ = (sin φ q + cos φ r) / cos θ at φ = 90°: θ̇ = −r, ψ̇ = q.
        inverse_is(
            FRAC_PI_2,
            0.0,
            &Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0),
            "W⁻¹(φ = 90°, θ = 0): rolled a quarter turn, θ̇ = −r and ψ̇ = q",
        );
        // tan 45° = 1 and 1 / cos 45° = √2: φ̇ = p + r, ψ̇ = √2 r.
        inverse_is(
            0.0,
            FRAC_PI_4,
            &Matrix3::new(1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, SQRT_2),
            "W⁻¹(φ = 0, θ = 45°): φ̇ = p + tan θ r, ψ̇ = r / cos θ",
        );
    }

    #[test]
    fn undoes_w_at_a_general_attitude() {
        for (phi, theta) in [(0.4, -0.3), (-2.0, 1.2), (3.0, -1.5)] {
            let w = euler_rate_matrix(phi, theta).unwrap();
            let wi = euler_rate_matrix_inverse(phi, theta).unwrap_or_else(|e| {
                panic!("W⁻¹(φ = {phi}, θ = {theta}): expected a matrix, got the error \"{e}\"")
            });
            let rate = Vector3::new(0.3, -0.2, 0.5);
            let back = wi * (w * rate);
            assert!(
                (back - rate).abs().max() < 1e-12,
                "W⁻¹(φ = {phi}, θ = {theta}) applied to W (0.3, −0.2, 0.5): got the Euler rates {:?}, expected (0.3, −0.2, 0.5) back (W⁻¹ W = I; W is not a rotation, its inverse is not Wᵀ)",
                back.as_slice()
            );
        }
    }

    #[test]
    fn singular_at_ninety_degrees_of_pitch_and_non_finite_angles() {
        for theta in [FRAC_PI_2, -FRAC_PI_2] {
            let got = euler_rate_matrix_inverse(0.3, theta);
            assert!(
                matches!(got, Err(RotationError::SingularRates { .. })),
                "W⁻¹(φ = 0.3, θ = {}°): cos θ = 0, expected Err(RotationError::SingularRates), got {}",
                theta.to_degrees(),
                match &got {
                    Ok(m) => format!("the matrix {}", rows(m)),
                    Err(e) => format!("the error \"{e}\""),
                }
            );
        }
        for (phi, theta) in [(f64::NAN, 0.1), (0.1, f64::INFINITY)] {
            let got = euler_rate_matrix_inverse(phi, theta);
            assert!(
                matches!(got, Err(RotationError::NotFinite { .. })),
                "W⁻¹(φ = {phi}, θ = {theta}): expected Err(RotationError::NotFinite), got {got:?}"
            );
        }
    }
}

mod axis_angle_quaternion {
    use crate::close;
    use nalgebra::Vector3;
    use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};
    use uas::rotation::{Quat, RotationError};

    #[track_caller]
    fn quaternion_is(axis: [f64; 3], angle: f64, want: [f64; 4], what: &str) {
        let q = Quat::from_axis_angle(&Vector3::from(axis), angle)
            .unwrap_or_else(|e| panic!("{what}: expected a quaternion, got the error \"{e}\""));
        for (i, (got, name)) in [q.w, q.x, q.y, q.z].into_iter().zip(["w", "x", "y", "z"]).enumerate() {
            close(got, want[i], 1e-15, &format!("{what}: the quaternion's {name}"));
        }
    }

    #[test]
    fn the_half_angle_by_hand() {
        let h = FRAC_1_SQRT_2;
        quaternion_is(
            [0.0, 0.0, 1.0],
            FRAC_PI_2,
            [h, 0.0, 0.0, h],
            "90° about z: (cos 45°, 0, 0, sin 45°), the half angle",
        );
        quaternion_is(
            [1.0, 0.0, 0.0],
            -FRAC_PI_2,
            [h, -h, 0.0, 0.0],
            "−90° about x: (cos 45°, −sin 45°, 0, 0)",
        );
        quaternion_is(
            [0.0, 1.0, 0.0],
            PI,
            [0.0, 0.0, 1.0, 0.0],
            "180° about y: (0, 0, 1, 0), a half turn has w = 0",
        );
        quaternion_is(
            [0.0, 0.0, 1.0],
            2.0 * PI,
            [-1.0, 0.0, 0.0, 0.0],
            "a full turn about z: −1, the identity's other sign",
        );
    }

    #[test]
    fn a_general_axis() {
        // 120° about (1, 1, 1)/√3: w = cos 60° = 1/2, each component sin 60° / √3 = 1/2.
        let n = 1.0 / 3f64.sqrt();
        quaternion_is(
            [n, n, n],
            2.0 * PI / 3.0,
            [0.5, 0.5, 0.5, 0.5],
            "120° about (1, 1, 1)/√3: (1/2, 1/2, 1/2, 1/2)",
        );
        // An axis typed to six decimals is accepted, and normalised: the quaternion stays unit.
        let h = FRAC_1_SQRT_2;
        quaternion_is(
            [0.0, 0.0, 1.0 + 5e-7],
            FRAC_PI_2,
            [h, 0.0, 0.0, h],
            "90° about (0, 0, 1.0000005), within the tolerance of a unit vector: the normalised axis",
        );
    }

    #[test]
    fn a_non_unit_axis_or_a_non_finite_angle_is_an_error() {
        let got = Quat::from_axis_angle(&Vector3::new(0.0, 0.0, 2.0), 0.3);
        assert!(
            matches!(got, Err(RotationError::NotUnit { .. })),
            "axis (0, 0, 2), length 2: expected Err(RotationError::NotUnit), got {got:?}"
        );
        let got = Quat::from_axis_angle(&Vector3::z(), f64::NAN);
        assert!(
            matches!(got, Err(RotationError::NotFinite { .. })),
            "angle NaN: expected Err(RotationError::NotFinite), got {got:?}"
        );
    }
}

mod euler_to_quaternion {
    use super::{gap, rows};
    use crate::close;
    use uas::rotation::RotationError;
    use uas::rotation::euler::zyx_matrix;
    use uas::rotation::quaternion::zyx_quaternion;

    #[test]
    fn roll_then_yaw_by_quarter_turns() {
        // Rz(90°) Rx(90°): q_ψ ⊗ q_φ = (h, 0, 0, h) ⊗ (h, h, 0, 0) = (1/2, 1/2, 1/2, 1/2) by hand.
        let q = zyx_quaternion(std::f64::consts::FRAC_PI_2, 0.0, std::f64::consts::FRAC_PI_2)
            .unwrap()
            .canonical();
        for (got, c) in [(q.w, "w"), (q.x, "x"), (q.y, "y"), (q.z, "z")] {
            close(
                got,
                0.5,
                1e-12,
                &format!(
                    "φ = 90°, θ = 0, ψ = 90°: the {c} of q_ψ ⊗ q_θ ⊗ q_φ (yaw's quaternion first in the product, like Rz first in the matrix)"
                ),
            );
        }
    }

    #[test]
    fn the_same_rotation_as_the_zyx_matrix() {
        for (phi, theta, psi) in [(0.3, 0.4, 0.5), (-1.2, 0.9, 2.8), (0.0, -0.7, 0.0), (2.0, 0.1, -3.0)] {
            let q = zyx_quaternion(phi, theta, psi).unwrap();
            close(
                q.norm(),
                1.0,
                1e-12,
                &format!("(φ, θ, ψ) = ({phi}, {theta}, {psi}): |q| (a unit quaternion)"),
            );
            let (got, want) = (q.to_matrix(), zyx_matrix(phi, theta, psi).unwrap());
            assert!(
                gap(&got, &want) < 1e-12,
                "(φ, θ, ψ) = ({phi}, {theta}, {psi}): the quaternion's matrix is {}, expected Rz(ψ) Ry(θ) Rx(φ) = {}",
                rows(&got),
                rows(&want)
            );
        }
    }

    #[test]
    fn a_non_finite_angle_is_an_error() {
        let got = zyx_quaternion(0.0, f64::NAN, 0.0);
        assert!(
            matches!(got, Err(RotationError::NotFinite { .. })),
            "θ = NaN: got {got:?}, expected Err(NotFinite)"
        );
    }
}
