//! Report §2.1.3 and §2.2.2: every term of the model equations (thrust, torques, gravity, drag,
//! gyroscopic term, Euler rates, quaternion rate) at a few stated states, to check a model
//! written by hand term by term.
//!
//! ```text
//! cargo run --example model_terms
//! cargo run --example model_terms -- --data my_states.toml --vehicle my_vehicle.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::model::{TermsProblem, Vehicle, model_terms};

/// Every term of the quadrotor model at stated states (report §2.1.3, §2.2.2).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The states: a TOML file of [[state]] entries (attitude, velocity, body rate, rotor speeds).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("model_terms.toml"))]
    data: PathBuf,
    /// The vehicle constants and rotor layout.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("vehicle.toml"))]
    vehicle: PathBuf,
    /// Accepted like every example's (this one draws no figure).
    #[command(flatten)]
    _output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.vehicle)?;
        let problem = TermsProblem::load(&args.data)?;
        cli::print_answer(&model_terms(&vehicle, &problem))?;
        // ANCHOR_END: main
        Ok(())
    })
}
