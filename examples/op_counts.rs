//! Report §1.6: how many multiplications and additions each rotation operation takes, measured
//! by running the library's own code on numbers that count what is done to them.
//!
//! ```text
//! cargo run --example op_counts
//! ```

use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::rotation::exercises::op_counts;

/// Measured operation counts of the rotation kernels (report §1.6).
#[derive(Parser)]
struct Args {
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let _ = &args.output.figures;
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        cli::print_answer(&op_counts())?;
        // ANCHOR_END: main
        Ok(())
    })
}
