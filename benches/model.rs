//! Simulating 10 s of flight at a 1 kHz output rate, both model forms, RK4 (1 ms step) and
//! Dopri5 (rtol 1e-10, atol 1e-12). The input is the small-input case of
//! `examples/data/open_loop.toml` (hover plus a little collective and yaw).
//!
//! `cargo bench --bench model`; `python3 benches/model_vs_casadi.py` runs this and the same
//! simulation with CasADi's CVODES, and prints the ratio.

use divan::black_box;
use uas::model::{EulerModel, EulerState, Integrator, OpenLoopSpec, QuaternionModel, Vehicle, simulate};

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
    let model = EulerModel { vehicle, rotor_speeds: *speeds };
    simulate(&model, black_box(EulerState::zeros()), HORIZON, SAMPLE, integrator).expect("runs").samples.len()
}

fn quaternion(integrator: Integrator) -> usize {
    let (vehicle, speeds) = setup();
    let model = QuaternionModel { vehicle, rotor_speeds: *speeds };
    let x0 = QuaternionModel::state_from([0.0; 3], [0.0; 3]);
    simulate(&model, black_box(x0), HORIZON, SAMPLE, integrator).expect("runs").samples.len()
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

// ANCHOR_END: bench

fn main() {
    divan::main();
}
