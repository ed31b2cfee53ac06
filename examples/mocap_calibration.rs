//! Exercise 7.1: motion-capture calibration from pairs of map and motion-capture positions (the
//! bundled pairs are synthetic): per-axis offset and scale (the report's Table 1), the full
//! affine fit, and the 3D maze's A* route in cage coordinates. Draws the route in the cage.
//!
//! ```text
//! cargo run --example mocap_calibration                           # the bundled samples
//! cargo run --example mocap_calibration -- --data my_pairs.toml   # yours
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::hardware::{MocapProblem, mocap_calibration};

/// Motion-capture calibration (report §7.1).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The calibration samples and the route.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("mocap_calibration.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let (problem, pairs, maze) = MocapProblem::load(&args.data)?;
        let study = mocap_calibration(&problem, &pairs, &maze)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let path = args.output.path("mocap_calibration.svg");
        uas::plot::hardware::mocap_figure(&study, &pairs).write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
