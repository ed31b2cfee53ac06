//! Hover linearization (§2.3): the matrices against finite differences, linear against nonlinear.

use super::*;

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
