//! Simulating 10 s of flight on the sim core.
//! - Open loop at a 1 kHz output rate, both model forms, RK4 (1 ms step) and Dopri5 (rtol
//!   1e-10, atol 1e-12). The input is the small-input case of `examples/data/open_loop.toml`
//!   (hover plus a little collective and yaw).
//! - Closed loop: the hover hold (`uas::model::HoverHold`) at 500 Hz on the Euler form, RK4 at
//!   1 ms, from rest to z = 1 m and ψ = 0.2 rad, every control instant logged.
//!
//! `cargo bench --bench model`; `.tools/venv/bin/python benches/model_vs_casadi.py` runs this
//! and the same simulations with CasADi (CVODES and its own fixed-step RK4), and prints the
//! ratios and the closed loop's real-time factor.

use divan::black_box;
use nalgebra::SVector;
use uas::model::{
    EulerModel, EulerState, HoverGains, HoverHold, Integrator, OpenLoopSpec, QuaternionModel, Vehicle, hold, simulate,
};
use uas::sim::{LoopSettings, run_closed_loop};

const HORIZON: f64 = 10.0;
const SAMPLE: f64 = 1e-3;

/// Read once: the timings are of the simulation, not of reading the data files.
fn setup() -> &'static (Vehicle, [f64; 4]) {
    static DATA: std::sync::OnceLock<(Vehicle, [f64; 4])> = std::sync::OnceLock::new();
    DATA.get_or_init(read)
}

fn read() -> (Vehicle, [f64; 4]) {
    let vehicle = Vehicle::course().expect("bundled vehicle");
    let spec = OpenLoopSpec::bundled().expect("bundled runs");
    let w0 = vehicle.hover_speed();
    let speeds = std::array::from_fn(|i| w0 + spec.small_input.delta_rotor_speeds[i]);
    (vehicle, speeds)
}

const DOPRI5: Integrator = Integrator::Dopri5 { rtol: 1e-10, atol: 1e-12 };
const RK4: Integrator = Integrator::Rk4 { step: SAMPLE };

fn euler(integrator: Integrator) -> usize {
    let (vehicle, speeds) = setup();
    let model = EulerModel { vehicle };
    simulate(&model, &hold(*speeds), black_box(EulerState::zeros()), HORIZON, SAMPLE, integrator).expect("runs").samples.len()
}

fn quaternion(integrator: Integrator) -> usize {
    let (vehicle, speeds) = setup();
    let model = QuaternionModel { vehicle };
    let x0 = QuaternionModel::state_from([0.0; 3], [0.0; 3]);
    simulate(&model, &hold(*speeds), black_box(x0), HORIZON, SAMPLE, integrator).expect("runs").samples.len()
}

// ANCHOR: bench
#[divan::bench]
fn euler_rk4() -> usize {
    euler(RK4)
}

#[divan::bench]
fn euler_dopri5() -> usize {
    euler(DOPRI5)
}

#[divan::bench]
fn quaternion_rk4() -> usize {
    quaternion(RK4)
}

#[divan::bench]
fn quaternion_dopri5() -> usize {
    quaternion(DOPRI5)
}

#[divan::bench]
fn closed_loop_euler_rk4() -> usize {
    let (vehicle, _) = setup();
    let mut controller = HoverHold::new(vehicle, HoverGains::DEFAULT);
    let reference = |_t: f64| SVector::<f64, 2>::new(1.0, 0.2);
    let settings = LoopSettings { horizon: HORIZON, control_period: 0.002, integrator: RK4, log_every: 1 };
    let model = EulerModel { vehicle };
    run_closed_loop(&model, &mut controller, &reference, black_box(EulerState::zeros()), settings, &mut [])
        .expect("runs")
        .log
        .len()
}

// ANCHOR_END: bench

fn main() {
    divan::main();
}
