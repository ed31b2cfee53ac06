//! Checks of the Modelling chapter's tasks: the course airframe and small states worked by hand.

fn course() -> uas::model::Vehicle {
    uas::model::Vehicle::course().expect("the course airframe examples/data/vehicle.toml")
}

mod translational_acceleration {
    use super::course;
    use nalgebra::Vector3;
    use uas::model::dynamics::translational_acceleration;
    use uas::model::vehicle::QuadraticDrag;

    #[track_caller]
    fn near(got: Vector3<f64>, want: Vector3<f64>, what: &str) {
        assert!(
            (got - want).abs().max() < 1e-12,
            "{what}: got v̇ = {:?} m/s², expected {:?}",
            got.as_slice(),
            want.as_slice()
        );
    }

    #[test]
    fn hover_free_fall_and_a_tilted_thrust() {
        let v = course();
        let (m, g, zero) = (v.mass, v.gravity, Vector3::zeros());
        near(
            translational_acceleration(&v, &Vector3::z(), m * g, &zero),
            zero,
            "at rest, thrust m g straight up: hover",
        );
        near(
            translational_acceleration(&v, &Vector3::z(), 0.0, &zero),
            Vector3::new(0.0, 0.0, -g),
            "at rest, no thrust: free fall, gravity along −z",
        );
        // Thrust 2 m g along +x: 2 g along x, and gravity still pulls down.
        near(
            translational_acceleration(&v, &Vector3::x(), 2.0 * m * g, &zero),
            Vector3::new(2.0 * g, 0.0, -g),
            "thrust 2 m g along the thrust direction +x",
        );
    }

    #[test]
    fn linear_drag_opposes_each_component_of_the_velocity() {
        let mut v = course();
        v.linear_drag = [0.2, 0.4, 0.8];
        v.quadratic_drag = None;
        let (m, g) = (v.mass, v.gravity);
        let vel = Vector3::new(1.0, -2.0, 3.0);
        let want = Vector3::new(-0.2 / m, 0.8 / m, -2.4 / m);
        near(
            translational_acceleration(&v, &Vector3::z(), m * g, &vel),
            want,
            "hovering thrust at v = (1, −2, 3) m/s with D = diag(0.2, 0.4, 0.8) kg/s: −D v / m",
        );
    }

    #[test]
    fn quadratic_drag_opposes_the_velocity() {
        let mut v = course();
        v.linear_drag = [0.0; 3];
        v.quadratic_drag =
            Some(QuadraticDrag { air_density: 1.0, drag_coefficient: 1.0, reference_area: 2.0 }); // c = 1 kg/m
        let (m, g) = (v.mass, v.gravity);
        // |v| = 5 m/s: a force c |v| v = 5 (3, 0, 4) N against it.
        let want = Vector3::new(-15.0 / m, 0.0, -20.0 / m);
        near(
            translational_acceleration(&v, &Vector3::z(), m * g, &Vector3::new(3.0, 0.0, 4.0)),
            want,
            "hovering thrust at v = (3, 0, 4) m/s with c = 1 kg/m and no linear drag: −c |v| v / m",
        );
    }
}

mod rotational_acceleration {
    use super::course;
    use nalgebra::Vector3;
    use uas::model::dynamics::rotational_acceleration;

    #[track_caller]
    fn near(got: Vector3<f64>, want: Vector3<f64>, what: &str) {
        assert!(
            (got - want).abs().max() < 1e-12,
            "{what}: got ω̇ = {:?} rad/s², expected {:?}",
            got.as_slice(),
            want.as_slice()
        );
    }

    #[test]
    fn without_spin_each_torque_over_its_own_moment() {
        let mut v = course();
        v.inertia = [0.5, 0.25, 2.0];
        near(
            rotational_acceleration(&v, &Vector3::new(1.0, 2.0, 3.0), &Vector3::zeros()),
            Vector3::new(2.0, 8.0, 1.5),
            "ω = 0, τ = (1, 2, 3) N m, I = diag(0.5, 0.25, 2) kg m²: τx / Ixx, τy / Iyy, τz / Izz",
        );
    }

    #[test]
    fn a_spin_about_one_principal_axis_keeps_itself() {
        let mut v = course();
        v.inertia = [1.0, 2.0, 3.0];
        for (axis, rate) in [Vector3::x(), Vector3::y(), Vector3::z()].into_iter().enumerate() {
            near(
                rotational_acceleration(&v, &Vector3::zeros(), &(rate * 5.0)),
                Vector3::zeros(),
                &format!(
                    "no torque, ω = 5 rad/s about body axis {} alone, I = diag(1, 2, 3) kg m²: ω × Iω = 0",
                    ["x", "y", "z"][axis]
                ),
            );
        }
    }

    #[test]
    fn the_gyroscopic_term_by_hand() {
        // I ω = (1, 4, 9); ω × I ω = (2·9 − 3·4, 3·1 − 1·9, 1·4 − 2·1) = (6, −6, 2).
        let mut v = course();
        v.inertia = [1.0, 2.0, 3.0];
        near(
            rotational_acceleration(&v, &Vector3::zeros(), &Vector3::new(1.0, 2.0, 3.0)),
            Vector3::new(-6.0, 3.0, -2.0 / 3.0),
            "no torque, ω = (1, 2, 3) rad/s, I = diag(1, 2, 3) kg m²: −I⁻¹ (ω × Iω), ω × Iω = (6, −6, 2)",
        );
        near(
            rotational_acceleration(&v, &Vector3::new(6.0, -6.0, 2.0), &Vector3::new(1.0, 2.0, 3.0)),
            Vector3::zeros(),
            "τ = (6, −6, 2) N m at the same ω: the torque that holds the spin, τ = ω × Iω",
        );
    }
}

mod hover_b_column {
    use super::course;
    use crate::close;
    use uas::model::dynamics::EulerModel;
    use uas::model::linear::hover_input_column;
    use uas::sim::Dynamics;

    const NAMES: [&str; 12] = ["x", "y", "z", "vx", "vy", "vz", "φ", "θ", "ψ", "p", "q", "r"];

    #[test]
    fn the_climb_entry_by_hand() {
        // 4 k Ω0² = m g, so 2 Ω0 k / m = g / (2 Ω0).
        let v = course();
        let w0 = v.hover_speed();
        for rotor in 0..4 {
            let col = hover_input_column(&v, w0, rotor);
            close(
                col[5],
                v.gravity / (2.0 * w0),
                1e-12,
                &format!("rotor {}: ∂v̇z/∂Ω (2 Ω0 k / m = g / (2 Ω0)) [m/s² per rad/s]", rotor + 1),
            );
            for i in 0..9 {
                if i != 5 {
                    close(
                        col[i],
                        0.0,
                        0.0,
                        &format!(
                            "rotor {}: ∂{}̇/∂Ω at hover (a rotor moves no position, angle, or horizontal velocity at once)",
                            rotor + 1,
                            NAMES[i]
                        ),
                    );
                }
            }
        }
    }

    #[test]
    fn every_column_is_the_derivative_of_the_model() {
        let v = course();
        let w0 = v.hover_speed();
        let model = EulerModel { vehicle: &v };
        let x = uas::model::EulerState::zeros();
        let h = 1e-3 * w0;
        for rotor in 0..4 {
            let mut up = uas::model::RotorSpeeds::repeat(w0);
            let mut down = up;
            up[rotor] += h;
            down[rotor] -= h;
            let numeric = (model.derivative(0.0, &x, &up) - model.derivative(0.0, &x, &down)) / (2.0 * h);
            let col = hover_input_column(&v, w0, rotor);
            for i in 0..12 {
                let tol = 1e-6 * numeric[i].abs().max(1.0);
                close(
                    col[i],
                    numeric[i],
                    tol,
                    &format!(
                        "rotor {}: ∂{}̇/∂Ω, against central differences of the Euler model at hover",
                        rotor + 1,
                        NAMES[i]
                    ),
                );
            }
        }
    }
}

mod hover_a_matrix {
    use super::course;
    use crate::close;
    use uas::model::dynamics::EulerModel;
    use uas::model::linear::hover_state_matrix;
    use uas::sim::Dynamics;

    const NAMES: [&str; 12] = ["x", "y", "z", "vx", "vy", "vz", "φ", "θ", "ψ", "p", "q", "r"];

    #[test]
    fn every_entry_by_hand() {
        // T0 / m = 4 k Ω0² / m = g at the hover speed.
        let mut v = course();
        v.linear_drag = [0.2, 0.4, 0.8];
        let w0 = v.hover_speed();
        let a = hover_state_matrix(&v, w0);
        let (m, g) = (v.mass, v.gravity);
        for i in 0..12 {
            for j in 0..12 {
                let (want, why) = match (i, j) {
                    (0..=2, _) if j == i + 3 => (1.0, "the position's rate is the velocity"),
                    (6..=8, _) if j == i + 3 => (1.0, "the angles' rate is the body rate at hover (W = I)"),
                    (3..=5, _) if j == i => (-v.linear_drag[i - 3] / m, "the linear drag, −D/m"),
                    (3, 7) => (g, "a pitch θ tips the thrust towards +x: T0/m = g"),
                    (4, 6) => (-g, "a roll φ tips the thrust towards −y: −T0/m = −g"),
                    _ => (0.0, "no such term at hover"),
                };
                close(
                    a[(i, j)],
                    want,
                    1e-12,
                    &format!("D = diag(0.2, 0.4, 0.8) kg/s: ∂{}̇/∂{} ({why})", NAMES[i], NAMES[j]),
                );
            }
        }
    }

    #[test]
    fn every_column_is_the_derivative_of_the_model() {
        let mut v = course();
        v.linear_drag = [0.2, 0.4, 0.8];
        let w0 = v.hover_speed();
        let model = EulerModel { vehicle: &v };
        let u = uas::model::RotorSpeeds::repeat(w0);
        let a = hover_state_matrix(&v, w0);
        let h = 1e-6;
        for j in 0..12 {
            let mut up = uas::model::EulerState::zeros();
            let mut down = up;
            up[j] += h;
            down[j] -= h;
            let numeric = (model.derivative(0.0, &up, &u) - model.derivative(0.0, &down, &u)) / (2.0 * h);
            for i in 0..12 {
                close(
                    a[(i, j)],
                    numeric[i],
                    1e-6 * numeric[i].abs().max(1.0),
                    &format!(
                        "∂{}̇/∂{}, against central differences of the Euler model at hover",
                        NAMES[i], NAMES[j]
                    ),
                );
            }
        }
    }
}

mod rotor_allocation {
    use super::course;
    use crate::close;
    use nalgebra::Vector3;

    #[test]
    fn the_weight_and_no_torque_is_hover() {
        let v = course();
        let a = v.allocate(v.mass * v.gravity, &Vector3::zeros());
        let w0 = v.hover_speed();
        for i in 0..4 {
            close(
                a.rotor_speeds[i],
                w0,
                1e-9,
                &format!("T = m g, τ = 0: rotor {} at the hover speed Ω0 [rad/s]", i + 1),
            );
            close(
                a.wanted_squares[i],
                w0 * w0,
                1e-6,
                &format!("T = m g, τ = 0: rotor {}'s wanted Ω² [rad²/s²]", i + 1),
            );
            assert!(
                !a.clamped[i],
                "T = m g, τ = 0: rotor {} reported clamped, but Ω0² is within [0, max²]",
                i + 1
            );
        }
    }

    #[test]
    fn the_rotor_speeds_give_back_the_thrust_and_torque() {
        let v = course();
        let (thrust, torque) = (1.2 * v.mass * v.gravity, Vector3::new(0.01, -0.02, 0.003));
        let (back, tau) = v.thrust_and_torque(&v.allocate(thrust, &torque).rotor_speeds);
        let what = "T = 1.2 m g, τ = (0.01, −0.02, 0.003) N m, through the mixing matrix again";
        close(back, thrust, 1e-9 * thrust, &format!("{what}: T [N]"));
        for (i, name) in ["τx", "τy", "τz"].iter().enumerate() {
            close(tau[i], torque[i], 1e-12, &format!("{what}: {name} [N m]"));
        }
    }

    #[test]
    fn squares_below_zero_or_above_the_limit_are_clamped() {
        let mut v = course();
        // No thrust and a roll torque: some rotors would need Ω² < 0.
        let a = v.allocate(0.0, &Vector3::new(0.05, 0.0, 0.0));
        for i in 0..4 {
            let wanted = a.wanted_squares[i];
            let (speed, clamped) = if wanted < 0.0 { (0.0, true) } else { (wanted.sqrt(), false) };
            let what =
                format!("T = 0, τ = (0.05, 0, 0) N m: rotor {} with wanted Ω² = {wanted:.1} rad²/s²", i + 1);
            close(a.rotor_speeds[i], speed, 1e-9, &format!("{what}: its speed [rad/s] (0 below zero)"));
            assert!(a.clamped[i] == clamped, "{what}: clamped {}, expected {clamped}", a.clamped[i]);
        }
        assert!(
            a.clamped.iter().any(|&c| c),
            "T = 0, τ = (0.05, 0, 0) N m: expected some rotor clamped at 0"
        );
        // A limit of 20 rad/s (hover needs about 11) and ten times the weight: every rotor at its limit.
        v.max_rotor_speed = Some(20.0);
        let a = v.allocate(10.0 * v.mass * v.gravity, &Vector3::zeros());
        for i in 0..4 {
            let what = format!("T = 10 m g, τ = 0, at most 20 rad/s: rotor {}", i + 1);
            close(
                a.rotor_speeds[i],
                20.0,
                1e-12,
                &format!("{what}: its speed [rad/s], clamped to the maximum"),
            );
            assert!(a.clamped[i], "{what}: expected clamped, got not clamped");
            assert!(
                a.wanted_squares[i] > 400.0,
                "{what}: wanted Ω² must be the square before the clamp, got {}",
                a.wanted_squares[i]
            );
        }
    }
}

mod mixing_column {
    use crate::close;
    use nalgebra::Vector3;
    use uas::model::vehicle::{Spin, mixing_column};

    #[track_caller]
    fn column(position: Vector3<f64>, spin: Spin, want: [f64; 4], what: &str) {
        let got = mixing_column(&position, spin, 2.0, 0.5);
        for (i, name) in ["T", "τx", "τy", "τz"].iter().enumerate() {
            close(got[i], want[i], 1e-15, &format!("{what}, k = 2, b = 0.5: its {name} per Ω²"));
        }
    }

    #[test]
    fn rotors_on_the_arms_of_a_plus() {
        // r × (0, 0, k) = (r_y k, −r_x k, 0); the drag reaction −s b about z.
        column(
            Vector3::new(1.0, 0.0, 0.0),
            Spin::CounterClockwise,
            [2.0, 0.0, -2.0, -0.5],
            "a counter-clockwise rotor at (1, 0, 0) m (ahead: it lifts the nose, and twists the body clockwise)",
        );
        column(
            Vector3::new(0.0, 1.0, 0.0),
            Spin::Clockwise,
            [2.0, 2.0, 0.0, 0.5],
            "a clockwise rotor at (0, 1, 0) m (left: it rolls right side down, and twists the body counter-clockwise)",
        );
    }

    #[test]
    fn a_rotor_off_the_axes() {
        column(
            Vector3::new(0.3, -0.4, 0.1),
            Spin::Clockwise,
            [2.0, -0.8, -0.6, 0.5],
            "a clockwise rotor at (0.3, −0.4, 0.1) m",
        );
    }
}

mod vertical_closed_form {
    use super::course;
    use crate::close;
    use uas::model::closed_form;

    #[test]
    fn a_tilting_thrust_has_no_closed_form() {
        let v = course();
        let w0 = v.hover_speed();
        let got = closed_form(&v, &[1.1 * w0, w0, w0, w0], 1.0);
        assert!(
            got.is_none(),
            "one rotor faster than the others rolls or pitches the vehicle: got {got:?}, expected None"
        );
    }

    #[test]
    fn without_drag_a_constant_acceleration() {
        let mut v = course();
        v.linear_drag = [0.0; 3];
        let w0 = v.hover_speed();
        let speeds = [1.1 * w0; 4];
        let a0 = 1.21 * v.gravity - v.gravity;
        let c =
            closed_form(&v, &speeds, 2.0).expect("four equal rotors keep the thrust vertical: a closed form");
        close(c.z, 2.0 * a0, 1e-9, "no drag, 10 % above hover speed, z(2 s) = a0 t²/2 [m]");
        close(c.vz, 2.0 * a0, 1e-9, "no drag, ż(2 s) = a0 t [m/s]");
        assert!(c.time_constant == f64::INFINITY, "no drag: τ must be +∞, got {}", c.time_constant);
        assert!(
            c.terminal_velocity == f64::INFINITY,
            "no drag and climbing: v∞ must be +∞, got {}",
            c.terminal_velocity
        );
        let fall = closed_form(&v, &[0.0; 4], 1.0).unwrap();
        assert!(
            fall.terminal_velocity == f64::NEG_INFINITY,
            "no drag and falling: v∞ must be −∞, got {}",
            fall.terminal_velocity
        );
        close(fall.z, -0.5 * v.gravity, 1e-12, "rotors stopped, no drag: z(1 s) = −g/2 [m]");
    }

    #[test]
    fn with_drag_at_one_time_constant_and_just_after_the_start() {
        let mut v = course();
        v.linear_drag[2] = 0.5 * v.mass; // τ = 2 s
        let w0 = v.hover_speed();
        let speeds = [1.1 * w0; 4];
        let a0 = 0.21 * v.gravity;
        let c = closed_form(&v, &speeds, 2.0).unwrap();
        close(c.time_constant, 2.0, 1e-12, "D_z = m/2: τ = m / D_z [s]");
        close(c.terminal_velocity, 2.0 * a0, 1e-12, "v∞ = a0 τ [m/s]");
        let e = (-1.0f64).exp();
        close(c.vz, 2.0 * a0 * (1.0 - e), 1e-12, "ż(τ) = v∞ (1 − 1/e) [m/s]");
        close(c.z, 4.0 * a0 * e, 1e-12, "z(τ) = v∞ τ / e [m]");
        // t = 2 µs, x = 1e-6: z = a0 t² (1/2 − x/6 + …); 1 − e^(−x) by subtraction loses about 4 of the 16 digits left.
        let t = 2e-6;
        let c = closed_form(&v, &speeds, t).unwrap();
        let want = a0 * t * t * (0.5 - 1e-6 / 6.0 + 1e-12 / 24.0);
        close(
            c.z / want,
            1.0,
            1e-9,
            "z at t = 2 µs, relative to a0 t² (1/2 − x/6 + x²/24) (the difference x − (1 − e^(−x)) must not cancel)",
        );
    }

    #[test]
    fn the_heading_turns_at_a_constant_yaw_acceleration() {
        let v = course();
        let w0 = v.hover_speed();
        // Faster counter-clockwise rotors: a net drag torque about z, and no roll or pitch.
        let ccw: Vec<bool> = v.rotors.iter().map(|r| r.spin.sign() > 0.0).collect();
        let speeds: [f64; 4] = std::array::from_fn(|i| if ccw[i] { 1.05 * w0 } else { w0 });
        let (_, torque) = v.thrust_and_torque(&speeds);
        let c = closed_form(&v, &speeds, 3.0)
            .expect("the two counter-clockwise rotors faster: still no roll or pitch torque");
        let acc = torque.z / v.inertia[2];
        close(c.yaw_rate, 3.0 * acc, 1e-12, "ψ̇(3 s) = τz / Izz · t [rad/s]");
        close(c.psi, 4.5 * acc, 1e-12, "ψ(3 s) = τz / Izz · t²/2 [rad]");
    }
}

mod unwrap_angles {
    use crate::close;
    use std::f64::consts::PI;
    use uas::model::simulate::unwrap_angles;

    /// An angle as atan2 reads it back from a rotation: in (−π, π].
    fn wrapped(a: f64) -> f64 {
        a.sin().atan2(a.cos())
    }

    #[track_caller]
    fn continuous(raw: &[f64], want: &[f64], what: &str) {
        let got = unwrap_angles(raw);
        assert!(
            got.len() == want.len(),
            "{what}: got {} angles for {} samples, expected one per sample",
            got.len(),
            raw.len()
        );
        for (k, (&g, &w)) in got.iter().zip(want).enumerate() {
            close(g, w, 1e-12, &format!("{what}: the continuous angle at sample {k} [rad]"));
        }
    }

    #[test]
    fn a_steady_spin_keeps_counting_turns() {
        for (rate, name) in [(1.0, "+1"), (-1.0, "−1"), (3.0, "+3")] {
            let truth: Vec<f64> = (0..=10).map(|k| rate * k as f64).collect();
            let raw: Vec<f64> = truth.iter().map(|&a| wrapped(a)).collect();
            continuous(&raw, &truth, &format!("a spin of {name} rad per sample, read back in (−π, π]"));
        }
    }

    #[test]
    fn one_crossing_of_pi_either_way() {
        continuous(
            &[3.0, -3.0],
            &[3.0, 2.0 * PI - 3.0],
            "3 rad, then −3 rad read back: on past π, to 2π − 3",
        );
        continuous(
            &[-3.0, 3.0],
            &[-3.0, 3.0 - 2.0 * PI],
            "−3 rad, then 3 rad read back: on past −π, to 3 − 2π",
        );
    }

    #[test]
    fn a_spin_that_comes_back() {
        // 0, 2, 4, 2, 0 rad: 4 rad is read back as 4 − 2π, and the way back undoes the turn.
        continuous(
            &[0.0, 2.0, 4.0 - 2.0 * PI, 2.0, 0.0],
            &[0.0, 2.0, 4.0, 2.0, 0.0],
            "a turn to 4 rad and back",
        );
    }

    #[test]
    fn small_steps_and_the_first_sample_stay_as_they_are() {
        continuous(&[0.1, -0.2, 0.3, 3.0], &[0.1, -0.2, 0.3, 3.0], "steps all below π: no turn added");
        continuous(&[0.0, PI], &[0.0, PI], "a step of exactly π stays");
        continuous(&[3.1], &[3.1], "one sample: the first angle as it is");
        continuous(&[], &[], "no samples");
    }
}
