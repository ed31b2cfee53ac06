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
