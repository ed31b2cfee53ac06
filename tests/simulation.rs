//! Answer key for the Simulation chapter (report Part VI): the cascade's tuning steps and the
//! saturation study (§6.2–6.3), and the maze flights (§6.1).

mod common;
use common::{assert_bad_input_with, pin_json, pin_text, scratch_dir};

use std::sync::OnceLock;

use uas::mission::*;
use uas::model::Vehicle;

fn vehicle() -> Vehicle {
    Vehicle::bundled("maze-vehicle.toml").expect("bundled vehicle is valid")
}

fn cascade() -> CascadeSpec {
    CascadeSpec::bundled().expect("bundled gains are valid")
}

fn steps() -> &'static CascadeStepStudy {
    static STUDY: OnceLock<CascadeStepStudy> = OnceLock::new();
    STUDY.get_or_init(|| {
        let problem = CascadeStepProblem::load(uas::cli::bundled_data("cascade_steps.toml")).unwrap();
        cascade_steps(&vehicle(), &cascade(), &problem).unwrap()
    })
}

fn flight(file: &str) -> MazeFlight {
    let mission = MazeFlightProblem::load(uas::cli::bundled_data(file)).unwrap();
    maze_flight(&vehicle(), &cascade(), &mission).unwrap()
}

/// §6.2–6.3: the tuning steps and the saturation study, as the book shows them.
#[test]
fn cascade_steps_answer_is_pinned() {
    pin_text!("cascade_steps", steps().to_string());
}

/// The gains were chosen as critically damped PD loops (K_d = 2 √K_p): such a loop's step
/// does not overshoot, and its 10–90 % rise time is 3.358 / ω_n with ω_n = √K_p. The inner
/// loop's step shows it; the outer loops' 5 m steps saturate (K_p · 5 m is far above the
/// limit), so they are checked on steps small enough to stay linear, where the outer loop sees
/// the inner one (five times faster) as nearly instant.
#[test]
fn the_tuned_loops_behave_as_designed() {
    let small = {
        let dir = scratch_dir("small_steps");
        let text = bundled("cascade_steps.toml")
            .replacen("position_step = 5.0", "position_step = 0.5", 1)
            .replacen("bisections = 12", "bisections = 1", 1);
        std::fs::write(dir.join("steps.toml"), text).unwrap();
        cascade_steps(&vehicle(), &cascade(), &CascadeStepProblem::load(dir.join("steps.toml")).unwrap())
            .unwrap()
    };
    let c = &small.cascade;
    for s in steps().steps.iter().chain(&small.steps) {
        let m = s.metrics.metrics.unwrap_or_else(|| panic!("{}: no metrics", s.name));
        assert!(
            m.overshoot < 0.5,
            "{}: overshoot {} %, expected none (critically damped)",
            s.name,
            m.overshoot
        );
        assert!(s.run.completed(), "{}: {:?}", s.name, s.run.outcome);
    }
    for s in small.steps.iter() {
        let kp = match s.metrics.channel.as_str() {
            "φ" => c.tilt.kp,
            "z" => c.vertical.kp,
            _ => c.horizontal.kp,
        };
        let designed = 3.358 / kp.sqrt();
        let rise =
            s.metrics.metrics.and_then(|m| m.rise_time).unwrap_or_else(|| panic!("{} never rises", s.name));
        assert!(
            (rise / designed - 1.0).abs() < 0.10,
            "{}: rise time {rise} s, designed {designed} s",
            s.name
        );
    }
}

/// §6.2's claim with numbers: the saturated cascade survives every x step tried; without the
/// saturation a step a little larger than the chapter's 5 m tips the vehicle over. In z the
/// motors' own limits saturate the thrust, so both versions survive.
#[test]
fn saturation_keeps_large_steps_stable() {
    let study = steps();
    let largest = study.problem.saturation.largest_step;
    let find = |axis: &str, saturated: bool| {
        study
            .saturation
            .iter()
            .find(|s| s.axis == axis && s.saturated == saturated)
            .unwrap_or_else(|| panic!("no {axis} row"))
    };
    assert_eq!(find("x", true).survived, Some(largest), "saturated x: {:?}", find("x", true));
    let open = find("x", false);
    let (survived, failed) =
        (open.survived.expect("survives small steps"), open.failed.expect("fails a large step"));
    assert!(survived > study.problem.position_step && failed < 2.0 * study.problem.position_step, "{open:?}");
    assert!(failed / survived < 1.01, "the bisection brackets the limit closely: {open:?}");
    assert!(open.failure.as_deref().is_some_and(|f| f.contains("89°")), "it tips over: {open:?}");
    assert_eq!(find("z", false).survived, Some(largest), "{:?}", find("z", false));
    // The figure's comparison flies the failing step both ways: only the unsaturated one fails.
    assert_eq!(study.comparison.len(), 2);
    assert!(study.comparison[0].run.completed() && !study.comparison[1].run.completed());
}

/// §6.1: the §8.2.2 route through the 2D maze, as the book shows it, and its summary as JSON.
#[test]
fn maze_flight_answer_is_pinned() {
    let f = flight("maze_flight.toml");
    pin_text!("maze_flight", f.to_string());
    pin_json!("maze_flight", &f.summary());
    judged_a_clean_flight(&f);
}

/// §6.1 in 3D: the corners of the A* path, corner to corner.
#[test]
fn maze_flight_3d_answer_is_pinned() {
    let f = flight("maze_flight_3d.toml");
    pin_text!("maze_flight_3d", f.to_string());
    pin_json!("maze_flight_3d", &f.summary());
    judged_a_clean_flight(&f);
}

/// Every waypoint reached in order, no contact, the deviation well inside the corridor.
fn judged_a_clean_flight(f: &MazeFlight) {
    let s = f.summary();
    assert_eq!(s.reached.len(), f.route.waypoints.len(), "every waypoint reached");
    assert!(s.reached.windows(2).all(|w| w[0] < w[1]), "in order: {:?}", s.reached);
    assert!(s.contact.is_none() && s.completed, "{:?} {:?}", s.contact, f.flight.run.outcome);
    let (gap, _, _) = s.smallest_clearance.unwrap();
    let half_corridor = f.problem.map.cell_size / 2.0 - f.problem.vehicle_radius;
    assert!(
        gap > 0.0 && gap <= half_corridor + 1e-9,
        "clearance {gap} m, at most {half_corridor} m in a corridor"
    );
    assert!(s.largest_deviation.0 < half_corridor, "deviation {:?}", s.largest_deviation);
    // Logged reference = the waypoint the route held then: the first logged x* is waypoint 1's.
    let log = &f.flight.run.log;
    assert_eq!(log.channel("reference x").unwrap()[0], f.route.waypoints[1][0]);
}

const WALL_MAZE: &str = "; a corridor along y = 0 with a wall across it at x = 3\n...#..\n";

fn wall_mission(walls: &str) -> String {
    format!(
        "title = \"into the wall\"\nmaze = \"wall.txt\"\nvehicle_radius = 0.25\n[map]\ncell_size = 1.0\norigin = [0.0, 0.0, 1.0]\nwall_height = 2.0\n\
         [walls]\n{walls}\n[route]\ntolerance = 0.1\nwaypoints = [[0.0, 0.0, 1.0], [5.0, 0.0, 1.0]]\n\
         [loop]\nhorizon = 12.0\ncontrol_period = 0.01\nintegrator_step = 0.01\nlog_step = 0.01\n"
    )
}

fn fly_into_the_wall(walls: &str) -> MazeFlight {
    let dir = scratch_dir(&format!("wall_{}", walls.len()));
    std::fs::write(dir.join("wall.txt"), WALL_MAZE).unwrap();
    std::fs::write(dir.join("mission.toml"), wall_mission(walls)).unwrap();
    let mission = MazeFlightProblem::load(dir.join("mission.toml")).unwrap();
    maze_flight(&vehicle(), &cascade(), &mission).unwrap()
}

/// A route through a wall: the crash model ends the run at the contact, with its time, place
/// and wall; the report's spring-damper wall stops the vehicle at the wall (pressed in by less
/// than its radius) and the run goes on.
#[test]
fn a_wall_is_a_crash_or_a_spring() {
    let crash = fly_into_the_wall("model = \"crash\"");
    let contact = crash.flight.contact.clone().expect("it hits the wall");
    assert_eq!(contact.wall, "wall cell (3, 0)");
    assert!(
        (contact.position[0] - (2.5 - 0.25)).abs() < 0.05,
        "sphere meets the face at x = 2.5 m: {contact:?}"
    );
    match &crash.flight.run.outcome {
        uas::sim::Outcome::Stopped { reason: uas::sim::StopReason::Contact { obstacle, .. }, .. } => {
            assert_eq!(obstacle, "wall cell (3, 0)")
        }
        other => panic!("expected a stop at the contact, got {other:?}"),
    }
    assert!(crash.to_string().contains("contact with a wall: at t = "));

    let spring = fly_into_the_wall("model = \"spring-damper\"\nstiffness = 100.0");
    assert!(spring.flight.run.completed(), "{:?}", spring.flight.run.outcome);
    assert_eq!(spring.flight.contact.as_ref().map(|c| c.wall.as_str()), Some("wall cell (3, 0)"));
    assert_eq!(
        spring.flight.contact.as_ref().map(|c| c.time),
        Some(contact.time),
        "same flight until the contact"
    );
    let x = spring.flight.run.log.channel("x").unwrap();
    let deepest = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(deepest > 2.25 && deepest < 2.5, "pressed into the wall but not through: {deepest}");
    assert_eq!(spring.route.arrival(), None, "it never gets past");
}

fn bundled(name: &str) -> String {
    std::fs::read_to_string(uas::cli::bundled_data(name)).unwrap()
}

/// Issue 30, class 6: a trajectory that ends after the loop's horizon (or starts after it) was
/// flown as a hover to the horizon and reported "arrival: never"; it is refused at `loop.horizon`.
#[test]
fn a_trajectory_past_the_horizon_is_refused() {
    let data = uas::cli::bundled_data("aggressive_maze.toml");
    let folder = data.parent().unwrap();
    let mut mission = bundled("aggressive_maze.toml").replace("horizon = 15.0", "horizon = 4.0");
    for name in ["maze-route.txt", "min_snap.toml", "aggressive_maze_corridors.toml"] {
        let quoted = format!("{name:?}");
        assert!(mission.contains(&quoted), "the bundled mission names {name}");
        mission = mission.replace(&quoted, &format!("{:?}", folder.join(name)));
    }
    // Issue 30, class 3: an arrival tolerance of 100 m "arrived" every flight at t = 0, one that
    // then crashed among them.
    let restored = mission.replace("horizon = 4.0", "horizon = 15.0");
    assert_bad_input_with(
        "aggressive_maze",
        "--data",
        "mission.toml",
        &restored.replacen("arrival_tolerance = 0.1 ", "arrival_tolerance = 100.0 ", 1),
        &["field `arrival_tolerance`", "below half the route's shortest leg"],
    );
    let line = mission.lines().position(|l| l.starts_with("horizon = 4.0")).unwrap() + 1;
    assert_bad_input_with(
        "aggressive_maze",
        "--data",
        "mission.toml",
        &mission,
        &[
            &format!("mission.toml:{line}: field `loop.horizon`"),
            "found 4 s while 'corridors in this maze'",
            "runs from 0 s to 4.4 s",
        ],
    );
}

/// Bad mission files: one clear message with file, line and field, exit code 2.
#[test]
fn nonsense_missions_are_refused() {
    let dir = scratch_dir("mission_mazes");
    let mission = bundled("maze_flight.toml").replace(
        "maze = \"maze-route.txt\"",
        &format!("maze = {:?}", uas::cli::bundled_data("maze-route.txt")),
    );
    for (from, to, expect) in [
        ("tolerance = 0.1", "tolerance = 0.0", &["field `route.tolerance`", "above 0"][..]),
        // Issue 30, class 3: with 100 m the flight "arrived" at 0.11 s and then crashed.
        (
            "tolerance = 0.1",
            "tolerance = 100.0",
            &["field `route.tolerance`", "below half the route's shortest leg"],
        ),
        ("cell_size = 1.0", "cell_size = -1.0", &["field `map.cell_size`"]),
        ("vehicle_radius = 0.25", "vehicle_radius = nan", &["field `vehicle_radius`"]),
        ("model = \"crash\"", "model = \"rubber\"", &["field `walls.model`", "unknown variant"]),
        ("model = \"crash\"", "model = \"spring-damper\"\nstiffness = -3.0", &["field `walls.stiffness`"]),
        // Issue 30: a crash wall's stiffness was dropped unread, and 1e12 N/m was called a length.
        (
            "model = \"crash\"",
            "model = \"crash\"\nstiffness = 100.0",
            &["field `walls`", "`stiffness` is given, but model = \"crash\""],
        ),
        ("model = \"crash\"", "model = \"spring-damper\"", &["field `walls`", "needs `stiffness`"]),
        (
            "model = \"crash\"",
            "model = \"spring-damper\"\nstiffness = 1e12",
            &["field `walls.stiffness`", "at most 1e6 N/m", "found 1e12"],
        ),
        (
            "[0.0, 0.0, 1.0], [7.0, 0.0, 1.0]",
            "[0.0, 0.0, 1e9], [7.0, 0.0, 1.0]",
            &["field `route.waypoints`", "within"],
        ),
        ("horizon = 45.0", "horizon = 1e9", &["field `loop.control_period`", "at most"]),
    ] {
        assert!(mission.contains(from), "the bundled mission has {from:?}");
        assert_bad_input_with(
            "maze_flight",
            "--data",
            "mission.toml",
            &mission.replacen(from, to, 1),
            expect,
        );
    }
    let missing = mission.replace(
        &format!("maze = {:?}", uas::cli::bundled_data("maze-route.txt")),
        "maze = \"no-such-maze.txt\"",
    );
    assert_bad_input_with(
        "maze_flight",
        "--data",
        "mission.toml",
        &missing,
        &["no-such-maze.txt", "expected a maze file"],
    );
    // A planned route needs a reachable goal.
    std::fs::write(dir.join("closed.txt"), "S#G\n").unwrap();
    let closed = bundled("maze_flight_3d.toml")
        .replace("maze = \"maze-3d.txt\"", &format!("maze = {:?}", dir.join("closed.txt")));
    assert_bad_input_with(
        "maze_flight_3d",
        "--data",
        "mission.toml",
        &closed,
        &["field `route.plan`", "cannot be reached"],
    );
    let unknown = closed.replace("plan = \"astar\"", "plan = \"dijkstra\"");
    assert_bad_input_with(
        "maze_flight_3d",
        "--data",
        "mission.toml",
        &unknown,
        &["field `route.plan`", "expected \"astar\""],
    );
    let gains = bundled("maze-cascade.toml").replacen("kp = 2.56", "kp = -2.56", 1);
    assert_bad_input_with(
        "maze_flight",
        "--controller",
        "gains.toml",
        &gains,
        &["field `horizontal.kp`", "at least 0"],
    );
}

/// Bad step files.
#[test]
fn nonsense_cascade_steps_are_refused() {
    let steps = bundled("cascade_steps.toml");
    for (from, to, expect) in [
        ("bisections = 12", "bisections = 0", &["field `saturation.bisections`"][..]),
        ("smallest_step = 0.1", "smallest_step = 500.0", &["field `saturation.smallest_step`"]),
        ("position_step = 5.0", "position_step = inf", &["field `position_step`"]),
        ("tilt_step_deg = 10.0", "tilt_step_deg = 90.0", &["field `tilt_step_deg`", "at most 45"]),
        // Issue 30, class 4: a 1e-15 m step was flown and its rounding reported as metrics.
        ("position_step = 5.0", "position_step = 1e-15", &["field `position_step`", "at least 1e-6 m"]),
        (
            "smallest_step = 0.1",
            "smallest_step = 1e-15",
            &["field `saturation.smallest_step`", "found 1e-15"],
        ),
    ] {
        assert!(steps.contains(from), "the bundled steps have {from:?}");
        assert_bad_input_with("cascade_steps", "--data", "steps.toml", &steps.replacen(from, to, 1), expect);
    }
}

/// §6.2's transposed rotation: R_z(ψ) maps the heading frame to the world, so the world-frame
/// demand needs R_z(ψ)ᵀ. At ψ = 90° the matrix as given turns "go to +x" into a push towards
/// −x: positive feedback, the vehicle runs away; the transpose flies the step as at ψ = 0.
#[test]
fn the_demand_needs_the_transposed_rotation() {
    use uas::control::HeadingRotation;
    let study = steps();
    let step = study.problem.heading_step;
    let end_x = |rotation| {
        let (_, run) = study.heading.iter().find(|(r, _)| *r == rotation).expect("both rotations flown");
        run.log.row(run.log.len() - 1)[0]
    };
    assert!(
        (end_x(HeadingRotation::Transposed) - step).abs() < 0.02 * step,
        "{}",
        end_x(HeadingRotation::Transposed)
    );
    assert!(
        end_x(HeadingRotation::AsGiven) < -10.0 * step,
        "runs away the wrong way: {}",
        end_x(HeadingRotation::AsGiven)
    );
}

fn aggressive() -> &'static AggressiveStudy {
    static STUDY: OnceLock<AggressiveStudy> = OnceLock::new();
    STUDY.get_or_init(|| {
        let mission = AggressiveProblem::load(uas::cli::bundled_data("aggressive_maze.toml")).unwrap();
        aggressive_maze(&vehicle(), &cascade(), &mission).unwrap()
    })
}

/// §6.4: the report's corridors, corridors placed in the bundled maze, and a plain route.
#[test]
fn aggressive_maze_answer_is_pinned() {
    pin_text!("aggressive_maze", aggressive().to_string());
}

/// What each flight shows: the report's corridors were drawn for its own maze and leave this
/// one (the plan itself crosses a wall, and the flight crashes); the corridors placed in this
/// maze keep the plan clear, and tracked with feed-forward the flight arrives in under 5 s
/// without touching a wall; the plain route is safe but more than twice as slow.
#[test]
fn aggressive_flights_crash_or_arrive_as_planned() {
    let f = &aggressive().flights;
    let [report, ours, route] = [&f[0], &f[1], &f[2]];
    assert!(
        report.planned_clearance.unwrap().0 < 0.0 && report.flight.contact.is_some(),
        "{:?}",
        report.flight.contact
    );
    assert!(ours.planned_clearance.unwrap().0 > 0.0, "{:?}", ours.planned_clearance);
    assert!(ours.flight.contact.is_none(), "{:?}", ours.flight.contact);
    let arrival = ours.arrival.expect("arrives");
    assert!(arrival < 5.0, "under 5 s: {arrival}");
    assert!(
        ours.largest_error.0 < 0.5 * (0.5 - aggressive().problem.vehicle_radius) + 0.1,
        "tracks within the corridor: {:?}",
        ours.largest_error
    );
    assert!(route.flight.contact.is_none() && route.arrival.expect("arrives") > 2.0 * arrival);
}

/// Why the tracker feeds the trajectory forward: the cascade alone, given the trajectory's
/// position as its reference, lags it by about K_d v / K_p and leaves the corridor.
#[test]
fn without_feed_forward_the_trajectory_is_not_followed() {
    let study = aggressive();
    let trajectory = study.flights[1].trajectory.as_ref().unwrap();
    let reference = |t: f64| {
        let (a, b) = trajectory.duration();
        let p = trajectory.point(0, t.clamp(a, b));
        nalgebra::SVector::<f64, 4>::new(p[0], p[1], p[2], 0.0)
    };
    let v = vehicle();
    let settings = study.problem.flight.settings();
    let run = uas::mission::fly_mission(
        &v,
        &mut cascade().controller(&v),
        Some((&study.walls, study.problem.walls)),
        &reference,
        uas::mission::flight::hovering_at([0.0, 0.0, 1.0]),
        settings,
        &mut [],
    )
    .unwrap();
    let lag = run.largest_error();
    assert!(lag > 4.0 * study.flights[1].largest_error.0, "the cascade alone lags {lag} m");
}
