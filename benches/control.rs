//! The Control chapter's simulations: every attitude and altitude step of §3.1–3.2 on both models
//! (`examples/data/attitude_step.toml`), every position step of §3.3 (both models, both starts,
//! `examples/data/position_step.toml`, read inside the timing: a small share), and the whole
//! Ziegler–Nichols exercise of §3.1, §3.3
//! (`examples/data/ziegler_nichols.toml`: every search by bisection, every gain set flown).
//!
//! `cargo bench --bench control`. The goal for the Ziegler–Nichols search: under 1 s in
//! release on the course machine.

use divan::black_box;
use uas::control::{AttitudeStepProblem, PositionStepProblem, TuningProblem, attitude_steps, position_steps, ziegler_nichols_tuning};
use uas::model::Vehicle;

/// Read once: the timings are of the simulations, not of reading the data files.
fn data() -> &'static (Vehicle, AttitudeStepProblem, TuningProblem) {
    static DATA: std::sync::OnceLock<(Vehicle, AttitudeStepProblem, TuningProblem)> = std::sync::OnceLock::new();
    DATA.get_or_init(|| {
        (Vehicle::course().expect("bundled vehicle"), AttitudeStepProblem::bundled().expect("bundled steps"), TuningProblem::bundled().expect("bundled tuning"))
    })
}

#[divan::bench(sample_count = 10)]
fn attitude_steps_both_models() -> usize {
    let (vehicle, steps, _) = data();
    attitude_steps(vehicle, black_box(steps)).expect("runs").runs.len()
}

#[divan::bench(sample_count = 10)]
fn position_steps_both_models_both_starts() -> usize {
    let problem = PositionStepProblem::bundled().expect("bundled position steps");
    position_steps(&data().0, black_box(&problem)).expect("runs").runs.len()
}

#[divan::bench(sample_count = 10)]
fn ziegler_nichols_exercise() -> usize {
    let (vehicle, _, tuning) = data();
    ziegler_nichols_tuning(vehicle, black_box(tuning)).expect("runs").searches.len()
}

fn main() {
    divan::main();
}
