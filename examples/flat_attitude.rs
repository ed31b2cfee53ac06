//! Report §5.3: the body axes, thrust and Z-X-Y Euler angles a quadrotor needs for a given
//! acceleration and yaw, each case checked by a round trip, the report's r_ij indices checked
//! entry by entry, and its last step (rebuilding with Z-Y-X) measured. Singular cases print why.
//!
//! ```text
//! cargo run --example flat_attitude                     # the bundled cases
//! cargo run --example flat_attitude -- --data my.toml   # your own accelerations and yaws
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::trajectory::FlatProblem;

/// Attitude from flat outputs (report §5.3).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Mass, gravity and [[case]]s of acceleration and yaw.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("flat_attitude.toml"))]
    data: PathBuf,
    /// Accepted like every example's (this one draws no figure).
    #[command(flatten)]
    _output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = FlatProblem::load(&args.data)?;
        cli::print_answer(&problem.solve())?;
        // ANCHOR_END: main
        Ok(())
    })
}
