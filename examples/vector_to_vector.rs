//! Report §1.4: the quaternion that turns one unit vector onto another, including the parallel
//! and antiparallel cases, next to the report's formula.
//!
//! ```text
//! cargo run --example vector_to_vector
//! cargo run --example vector_to_vector -- --data my.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::rotation::exercises::VectorPairProblem;

/// The rotation of v onto w as a quaternion (report §1.4).
#[derive(Parser)]
struct Args {
    /// Vector pairs: a TOML file like examples/data/vector_to_vector.toml.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("vector_to_vector.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let _ = &args.output.figures;
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = VectorPairProblem::load(&args.data)?;
        let report = problem.solve()?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main
        Ok(())
    })
}
