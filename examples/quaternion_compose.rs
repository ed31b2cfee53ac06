//! Report §1.5: the quaternions of two half turns read off their matrices (robustly, at trace
//! −1), their Hamilton product, and its angle and axis.
//!
//! ```text
//! cargo run --example quaternion_compose
//! cargo run --example quaternion_compose -- --data my.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::rotation::exercises::ComposeProblem;

/// Two rotation matrices → quaternions → their product (report §1.5).
#[derive(Parser)]
struct Args {
    /// Two rotation matrices: a TOML file like examples/data/quaternion_compose.toml.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("quaternion_compose.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let _ = &args.output.figures;
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = ComposeProblem::load(&args.data)?;
        let report = problem.solve()?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main
        Ok(())
    })
}
