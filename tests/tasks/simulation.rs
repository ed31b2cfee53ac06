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

mod wall_box {
    use uas::world::GridMap;

    #[track_caller]
    fn box_is(map: GridMap, cell: [usize; 3], flat: bool, want: ([f64; 3], [f64; 3]), what: &str) {
        let got = map.cell_box(cell, flat);
        for (corner, g, w) in [("min", got.0, want.0), ("max", got.1, want.1)] {
            for (axis, name) in ["x", "y", "z"].iter().enumerate() {
                assert!(
                    (g[axis] - w[axis]).abs() <= 1e-12,
                    "{what}: {name} of the {corner} corner of cell {cell:?}: got {} m, expected {} m (boxes: got {got:?}, expected {want:?})",
                    g[axis],
                    w[axis]
                );
            }
        }
    }

    const UNIT: GridMap = GridMap { cell_size: 1.0, origin: [0.0, 0.0, 1.0], wall_height: 2.0 };

    #[test]
    fn a_flat_wall_is_centred_on_its_cell_and_stands_on_the_ground() {
        box_is(
            UNIT,
            [2, 3, 0],
            true,
            ([1.5, 2.5, 0.0], [2.5, 3.5, 2.0]),
            "flat maze, 1 m cells, cell (0, 0) centred at (0, 0, 1), walls 2 m high from the ground: centre (2, 3), half a cell each side",
        );
        box_is(
            UNIT,
            [0, 0, 0],
            true,
            ([-0.5, -0.5, 0.0], [0.5, 0.5, 2.0]),
            "cell (0, 0) is centred on the origin",
        );
    }

    #[test]
    fn the_origin_and_the_cell_size_scale_and_shift_it() {
        let map = GridMap { cell_size: 2.0, origin: [1.0, -1.0, 0.5], wall_height: 3.0 };
        box_is(
            map,
            [0, 2, 0],
            true,
            ([0.0, 2.0, 0.0], [2.0, 4.0, 3.0]),
            "flat maze, 2 m cells, cell (0, 0) centred at (1, −1, 0.5), walls 3 m high: centre (1, 3), 1 m each side, z from the ground to 3 m",
        );
    }

    #[test]
    fn a_layer_of_a_three_dimensional_maze_is_a_slab_one_cell_high() {
        let map = GridMap { cell_size: 1.0, origin: [0.0, 0.0, 0.5], wall_height: 1.0 };
        box_is(
            map,
            [1, 2, 3],
            false,
            ([0.5, 1.5, 3.0], [1.5, 2.5, 4.0]),
            "3D maze, 1 m cells, layer 0 centred at z = 0.5 m: layer 3 is the slab from 3 m to 4 m",
        );
        let tall = GridMap { wall_height: 7.0, ..map };
        box_is(
            tall,
            [0, 0, 0],
            false,
            ([-0.5, -0.5, 0.0], [0.5, 0.5, 1.0]),
            "3D maze: wall_height is not used, layer 0 is the slab from 0 to 1 m",
        );
    }

    #[test]
    fn a_cube_of_a_larger_maze_keeps_its_side() {
        let map = GridMap { cell_size: 0.5, origin: [0.25, 0.25, 0.25], wall_height: 0.0 };
        box_is(
            map,
            [4, 0, 1],
            false,
            ([2.0, 0.0, 0.5], [2.5, 0.5, 1.0]),
            "3D maze of 0.5 m cells centred at (0.25, 0.25, 0.25) + 0.5 (i, j, k): a 0.5 m cube",
        );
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

mod sampled_clearance {
    use crate::close;
    use uas::mission::aggressive::planned_clearance;
    use uas::trajectory::PiecewiseTrajectory;
    use uas::world::{Wall, Walls};

    /// One wall, the box x ∈ [2, 3], y ∈ [−1, 1], z ∈ [0, 2], and a vehicle of radius 0.1 m.
    fn walls() -> Walls {
        Walls {
            walls: vec![Wall { name: "the box".into(), min: [2.0, -1.0, 0.0], max: [3.0, 1.0, 2.0] }],
            vehicle_radius: 0.1,
        }
    }

    /// One straight segment from `a` to `b` [m] over [t0, t1] [s].
    fn line(t0: f64, t1: f64, a: [f64; 3], b: [f64; 3]) -> PiecewiseTrajectory {
        PiecewiseTrajectory {
            knots: vec![t0, t1],
            degree: 1,
            coefficients: vec![[0, 1, 2].map(|k| vec![a[k], b[k] - a[k]])],
        }
    }

    #[test]
    fn the_smallest_gap_and_when() {
        let got = planned_clearance(&walls(), &line(0.0, 1.0, [0.0, 0.0, 1.0], [1.5, 0.0, 1.0]));
        let (gap, t) = got.expect("a path over [0, 1] s has samples: expected Some((gap, t)), got None");
        close(
            gap,
            0.4,
            1e-12,
            "x from 0 to 1.5 m towards the wall at x = 2 m, radius 0.1 m: the smallest gap [m]",
        );
        close(t, 1.0, 0.0, "the gap is smallest at the path's end: t [s]");
    }

    #[test]
    fn on_equal_gaps_the_first_sample_wins() {
        let got = planned_clearance(&walls(), &line(0.0, 1.0, [1.5, -0.5, 1.0], [1.5, 0.5, 1.0]));
        let (gap, t) = got.expect("a path over [0, 1] s has samples: expected Some((gap, t)), got None");
        close(gap, 0.4, 1e-12, "a path along the wall, 0.5 m from it: the gap [m]");
        close(
            t,
            0.0,
            0.0,
            "the same gap all along: the first sample, t = 0 s (a later one needs a strictly smaller gap)",
        );
    }

    #[test]
    fn only_whole_milliseconds_inside_the_duration_are_sampled() {
        // Over [0.4, 2.6] ms the path approaches the wall all along, so its last sample is nearest.
        let (t0, t1) = (0.0004, 0.0026);
        let got = planned_clearance(&walls(), &line(t0, t1, [0.0, 0.0, 1.0], [1.5, 0.0, 1.0]));
        let (gap, t) =
            got.expect("[0.4, 2.6] ms holds the samples 1 and 2 ms: expected Some((gap, t)), got None");
        close(
            t,
            0.002,
            0.0,
            "over [0.4, 2.6] ms the samples are t = 1 and 2 ms (not t0 + 1 ms, nor t1): the nearest is t = 0.002 s",
        );
        let x = 1.5 * (0.002 - t0) / (t1 - t0);
        close(gap, 2.0 - x - 0.1, 1e-12, "the gap at t = 2 ms [m]");
        assert_eq!(
            planned_clearance(&walls(), &line(0.0002, 0.0008, [0.0, 0.0, 1.0], [1.5, 0.0, 1.0])),
            None,
            "over [0.2, 0.8] ms no whole millisecond: expected None"
        );
    }

    #[test]
    fn the_times_are_counted_not_summed() {
        let got = planned_clearance(&walls(), &line(0.0, 3.0, [0.0, 0.0, 1.0], [1.5, 0.0, 1.0]));
        let (_, t) = got.expect("a path over [0, 3] s has samples: expected Some((gap, t)), got None");
        assert!(
            t == 3.0,
            "over [0, 3] s the gap is smallest at the last sample, t = 3000 / 1000 = 3 s exactly: got t = {t:?} s \
             (0.001 added 3000 times is not 3: count the milliseconds k and divide)"
        );
    }
}

mod step_bisection {
    use crate::close;
    use uas::mission::cascade_steps::bisect_steps;

    /// A pretend flight: steps up to `limit` m survive, larger ones fail; every size flown is kept.
    fn bisect(smallest: f64, largest: f64, bisections: u32, limit: f64) -> (Vec<f64>, BracketFound) {
        let mut flown = Vec::new();
        let found = bisect_steps(smallest, largest, bisections, |size: f64| -> Result<Option<String>, ()> {
            flown.push(size);
            Ok((size > limit).then(|| format!("failed at {size}")))
        })
        .expect("the pretend flights never return Err: expected Ok");
        (flown, found)
    }

    type BracketFound = (Option<f64>, Option<f64>, Option<String>);

    #[test]
    fn the_middle_is_taken_in_log_scale() {
        // From 1 to 16 m with 2 bisections, survived up to 3 m: √(1·16) = 4 fails, √(1·4) = 2 survives.
        let (flown, (survived, failed, why)) = bisect(1.0, 16.0, 2, 3.0);
        close(
            survived.expect("survived: expected Some(2), got None"),
            2.0,
            1e-12,
            "steps of 1 to 16 m, 2 bisections, steps up to 3 m survive: √(1 · 16) = 4 fails, √(1 · 4) = 2 survives; largest survived [m]",
        );
        close(
            failed.expect("failed: expected Some(4), got None"),
            4.0,
            1e-12,
            "the same: smallest failed [m]",
        );
        assert_eq!(
            why.as_deref(),
            Some("failed at 4"),
            "the failure reported is the why of the flight that failed at the smallest failed step (4 m), not the first (16 m)"
        );
        assert_eq!(
            flown.len(),
            4,
            "sizes flown {flown:?}: expected 4 flights (largest, smallest, then one per bisection)"
        );
    }

    #[test]
    fn the_ends_are_tried_first() {
        let (flown, found) = bisect(0.1, 100.0, 12, 1000.0);
        assert_eq!(found, (Some(100.0), None, None), "every step survives: (Some(largest), None, None)");
        assert_eq!(
            flown,
            vec![100.0],
            "the largest survives: nothing else need be flown, expected [100], flown {flown:?}"
        );
        let (_, found) = bisect(0.1, 100.0, 12, 0.05);
        assert_eq!(
            found,
            (None, Some(0.1), Some("failed at 0.1".to_string())),
            "even the smallest step (0.1 m) fails: (None, Some(smallest), its why)"
        );
    }

    #[test]
    fn without_bisections_the_ends_are_the_bracket() {
        let (_, found) = bisect(1.0, 16.0, 0, 3.0);
        assert_eq!(
            found,
            (Some(1.0), Some(16.0), Some("failed at 16".to_string())),
            "0 bisections: smallest survived, largest failed, and the largest's why"
        );
    }

    #[test]
    fn an_error_of_a_flight_is_returned() {
        let got = bisect_steps(
            1.0,
            16.0,
            3,
            |size: f64| if size < 10.0 { Err(size) } else { Ok(Some("failed".into())) },
        );
        assert_eq!(
            got,
            Err(1.0),
            "the flight of the smallest step (1 m) returns Err(1): expected it returned as it is"
        );
    }
}
