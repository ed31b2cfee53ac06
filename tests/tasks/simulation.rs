//! Checks of the Simulation chapter's tasks (its code: `src/mission/`).

mod waypoint_switch {
    use uas::mission::route::next_waypoint;

    const ROUTE: [[f64; 3]; 3] = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0]];

    #[track_caller]
    fn next_is(current: usize, tolerance: f64, position: [f64; 3], want: usize, what: &str) {
        let got = next_waypoint(current, &ROUTE, tolerance, position);
        assert_eq!(
            got, want,
            "{what}: heading for waypoint {current}, expected the index {want} next, got {got}"
        );
    }

    #[test]
    fn it_moves_on_within_the_tolerance_only() {
        next_is(1, 0.1, [0.85, 0.0, 1.0], 1, "0.15 m from waypoint 1 (1, 0, 1), tolerance 0.1 m: not yet");
        next_is(1, 0.1, [0.95, 0.0, 1.0], 2, "0.05 m from waypoint 1 (1, 0, 1), tolerance 0.1 m: move on");
        next_is(
            1,
            0.25,
            [0.85, 0.2, 1.0],
            2,
            "exactly 0.25 m from waypoint 1, tolerance 0.25 m: within means at most",
        );
    }

    #[test]
    fn the_distance_counts_all_three_axes() {
        next_is(
            1,
            0.1,
            [1.0, 0.0, 0.8],
            1,
            "0.2 m below waypoint 1 (1, 0, 1), tolerance 0.1 m: the height counts too",
        );
        next_is(
            1,
            0.1,
            [0.94, 0.06, 1.06],
            1,
            "(−0.06, 0.06, 0.06) m off waypoint 1: each axis within 0.1 m, but 0.104 m in all: not yet",
        );
    }

    #[test]
    fn one_waypoint_per_instant_and_none_after_the_last() {
        // At waypoint 1, with waypoint 2 also within a large tolerance: one step only.
        next_is(
            1,
            5.0,
            [1.0, 0.0, 1.0],
            2,
            "within the tolerance of waypoints 1 and 2 at once: move on by one",
        );
        next_is(3, 0.1, [1.0, 1.0, 1.0], 3, "the route is done (current = 3 waypoints): keep the index");
        next_is(0, 0.1, [0.0, 0.0, 1.0], 1, "at waypoint 0: move on to 1");
    }
}

mod exact_tilts {
    use crate::close;
    use uas::mission::tracking::exact_tilts;

    const G: f64 = 9.81;

    #[track_caller]
    fn tilts(demand: [f64; 3], psi_deg: f64, roll: f64, pitch: f64, what: &str) {
        let (phi, theta) = exact_tilts(demand, psi_deg.to_radians(), G);
        close(phi, roll, 1e-12, &format!("{what}: the roll reference φ* [rad]"));
        close(theta, pitch, 1e-12, &format!("{what}: the pitch reference θ* [rad]"));
    }

    #[test]
    fn hover_is_level_and_forward_is_atan_of_the_ratio() {
        tilts([0.0, 0.0, 0.0], 0.0, 0.0, 0.0, "a = 0: hover");
        tilts(
            [G, 0.0, 0.0],
            0.0,
            0.0,
            std::f64::consts::FRAC_PI_4,
            "a = (g, 0, 0), ψ = 0: θ* = atan2(forward, g + a_z)",
        );
        tilts(
            [3.0, 0.0, 2.0],
            0.0,
            0.0,
            3.0_f64.atan2(G + 2.0),
            "a = (3, 0, 2), ψ = 0: the climb adds to the up component",
        );
    }

    #[test]
    fn sideways_is_asin_of_left_over_the_norm() {
        let n = (4.0_f64 * 4.0 + G * G).sqrt();
        tilts([0.0, 4.0, 0.0], 0.0, (-4.0 / n).asin(), 0.0, "a = (0, 4, 0), ψ = 0: φ* = asin(−left / n)");
        let (f, l) = (2.0, -3.0);
        let n = (f * f + l * l + G * G).sqrt();
        tilts([f, l, 0.0], 0.0, (-l / n).asin(), f.atan2(G), "a = (2, −3, 0), ψ = 0: both tilts at once");
    }

    #[test]
    fn the_demand_is_turned_into_the_heading_frame() {
        // Facing +y, world +x is to the right (left = −a_x), world +y forward.
        let n = (4.0_f64 * 4.0 + G * G).sqrt();
        tilts([4.0, 0.0, 0.0], 90.0, (4.0 / n).asin(), 0.0, "a = (4, 0, 0), ψ = 90°: +x is to the right");
        tilts([0.0, 4.0, 0.0], 90.0, 0.0, 4.0_f64.atan2(G), "a = (0, 4, 0), ψ = 90°: +y is forward");
    }

    #[test]
    fn a_falling_demand_keeps_a_tenth_of_g_up() {
        tilts([1.0, 0.0, -G], 0.0, 0.0, 1.0_f64.atan2(0.1 * G), "a = (1, 0, −g): up = max(g + a_z, g/10)");
        tilts([0.0, 0.0, -2.0 * G], 0.0, 0.0, 0.0, "a = (0, 0, −2g): still level, up = g/10");
    }
}

mod step_survived {
    use uas::fixed::fixed;
    use uas::mission::cascade_steps::failure;
    use uas::sim::{ClosedLoopRun, Log, Outcome, StepStats, StopReason};

    fn run(last_x: f64, outcome: Outcome) -> ClosedLoopRun {
        let mut log = Log::new(vec!["x".into(), "y".into(), "z".into()]);
        log.push(0.0, [0.0, 0.0, 1.0]);
        log.push(1.0, [0.9, 0.0, 1.0]);
        log.push(2.0, [last_x, 0.0, 1.0]);
        ClosedLoopRun { log, outcome, stats: StepStats::default(), control_updates: 0 }
    }

    #[test]
    fn a_settled_step_is_survived() {
        let got = failure(&run(0.99, Outcome::Completed), 0, 1.0, 1.0);
        assert_eq!(
            got, None,
            "x ends at 0.99 m for a 1 m step to 1 m (within 2 % of the size): survived, expected None"
        );
        let got = failure(&run(1.015, Outcome::Completed), 0, 1.0, 1.0);
        assert_eq!(
            got, None,
            "x ends at 1.015 m, 0.015 m past the target of a 1 m step: survived, expected None"
        );
    }

    #[test]
    fn an_unsettled_step_says_where_it_ended() {
        let got = failure(&run(0.95, Outcome::Completed), 0, 1.0, 1.0);
        let want = format!("not settled: {} m at the end, {} m asked", fixed(0.95, 3), fixed(1.0, 3));
        assert_eq!(
            got.as_deref(),
            Some(want.as_str()),
            "x ends at 0.95 m for a 1 m step to 1 m (off by 5 % of the size)"
        );
        // The band is a fraction of the step's size, not of the target.
        let got = failure(&run(3.05, Outcome::Completed), 0, 3.0, 1.0);
        let want = format!("not settled: {} m at the end, {} m asked", fixed(3.05, 3), fixed(3.0, 3));
        assert_eq!(
            got.as_deref(),
            Some(want.as_str()),
            "a 1 m step from 2 m to 3 m ends at 3.05 m: 0.05 m is more than the band (2 %) times the size (1 m), though less than 2 % of the target"
        );
    }

    #[test]
    fn the_stepped_axis_is_the_one_judged() {
        let got = failure(&run(0.0, Outcome::Completed), 2, 1.0, 0.5);
        assert_eq!(
            got, None,
            "a z step to 1 m that ends at z = 1 m (x never moved): judge column 2, expected None"
        );
    }

    #[test]
    fn a_stopped_run_failed_with_its_reason() {
        let got =
            failure(&run(1.0, Outcome::Stopped { t: 1.234, reason: StopReason::Diverged }), 0, 1.0, 1.0);
        let want = format!("stopped at t = {} s: {}", fixed(1.234, 2), StopReason::Diverged);
        assert_eq!(
            got.as_deref(),
            Some(want.as_str()),
            "a run that stopped at t = 1.234 s (diverged), even if it ended on the target"
        );
    }
}
