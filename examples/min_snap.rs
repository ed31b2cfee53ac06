//! Report §6.4: a minimum-snap trajectory through timed corridors, solved as a QP. Prints the
//! coefficients, the cost, where the path is at each corridor time and where it leaves each
//! corridor in between; draws the path over the corridors and its derivatives against time.
//!
//! ```text
//! cargo run --example min_snap                     # the report's 2D maze (§6.4)
//! cargo run --example min_snap -- --data my.toml   # your own waypoints and corridors
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::plot::trajectory::{derivatives_figure, path_figure};
use uas::trajectory::{MinSnapFile, min_snap_report};

/// Minimum-snap trajectory through waypoints and corridors (report §6.4).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Waypoints and corridors: a TOML file with `degree`, `minimise`, `continuity`, `knots`,
    /// `[[waypoint]]`s and `[corridors]` (times, x_lower … z_upper).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("min_snap.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let file = MinSnapFile::load(&args.data)?;
        let report = min_snap_report(&file)?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main

        let label = format!("degree {}", report.problem.degree);
        let path = path_figure(&report.title, &report.problem, &[(label, &report.trajectory)]);
        let out = args.output.figures.join("min_snap.svg");
        path.write_svg(&out)?;
        cli::report_figure(&out);
        let derivatives = derivatives_figure("Derivatives of the minimum-snap path", &report.trajectory);
        let out = args.output.figures.join("min_snap_derivatives.svg");
        derivatives.write_svg(&out)?;
        cli::report_figure(&out);
        Ok(())
    })
}
