//! Report §1.1: the ZXZ matrix as the product of three elementary rotations, the report's closed
//! form (eq. 3) checked entry by entry against it, and each sample inverted back to angles.
//!
//! ```text
//! cargo run --example zxz_matrix
//! cargo run --example zxz_matrix -- --data my.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::rotation::exercises::ZxzProblem;

/// The ZXZ rotation matrix and the check of its closed form (report §1.1).
#[derive(Parser)]
struct Args {
    /// Sample angles and the size of the random check: a TOML file like examples/data/zxz_matrix.toml.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("zxz_matrix.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let _ = &args.output.figures;
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = ZxzProblem::load(&args.data)?;
        let check = problem.solve()?;
        cli::print_answer(&check)?;
        // ANCHOR_END: main
        Ok(())
    })
}
