//! The Simulation chapter's missions, each as one benchmark whose throughput is its real-time
//! factor: divan's "items/s" counts simulated seconds (the horizons asked for) per second of
//! computation. A flight that crashes ends early, so for the aggressive flights (one crashes
//! by design) the factor is an upper bound. The whole
//! chapter (`cascade_steps`, both maze flights, the three aggressive flights) is the goal of
//! issue 11: under 5 s in release on the course machine.
//!
//! `cargo bench --bench simulation`.

use divan::counter::ItemsCount;
use divan::{Bencher, black_box};
use uas::mission::*;
use uas::model::Vehicle;

/// Read once: the timings are of the flights, not of reading the data files.
fn data() -> &'static (Vehicle, CascadeSpec) {
    static DATA: std::sync::OnceLock<(Vehicle, CascadeSpec)> = std::sync::OnceLock::new();
    DATA.get_or_init(|| (Vehicle::bundled("maze-vehicle.toml").expect("bundled vehicle"), CascadeSpec::bundled().expect("bundled gains")))
}

fn maze(bencher: Bencher, file: &str) {
    let (vehicle, cascade) = data();
    let mission = MazeFlightProblem::load(uas::cli::bundled_data(file)).expect("bundled mission");
    // Simulated seconds: the horizon of the one flight.
    bencher.counter(ItemsCount::new(mission.problem.flight.horizon as u64)).bench(|| maze_flight(vehicle, cascade, black_box(&mission)).expect("flies").route.arrival());
}

#[divan::bench(sample_count = 10)]
fn maze_flight_2d(bencher: Bencher) {
    maze(bencher, "maze_flight.toml");
}

#[divan::bench(sample_count = 10)]
fn maze_flight_3d(bencher: Bencher) {
    maze(bencher, "maze_flight_3d.toml");
}

#[divan::bench(sample_count = 10)]
fn aggressive_flights(bencher: Bencher) {
    let (vehicle, cascade) = data();
    let mission = AggressiveProblem::load(uas::cli::bundled_data("aggressive_maze.toml")).expect("bundled flights");
    let simulated = mission.problem.flight.horizon * (mission.trajectories.len() + 1) as f64;
    bencher.counter(ItemsCount::new(simulated as u64)).bench(|| aggressive_maze(vehicle, cascade, black_box(&mission)).expect("flies").flights.len());
}

/// The tuning steps and the saturation study: dozens of runs, most of them bisection trials.
#[divan::bench(sample_count = 10)]
fn cascade_steps_and_saturation_study() -> usize {
    let (vehicle, cascade) = data();
    let problem = CascadeStepProblem::load(uas::cli::bundled_data("cascade_steps.toml")).expect("bundled steps");
    cascade_steps(vehicle, cascade, black_box(&problem)).expect("runs").saturation.len()
}

fn main() {
    divan::main();
}
