//! Report §2.2.1: Euler angles → quaternion by Hamilton products of the three axis quaternions,
//! against the report's sum of them. Draws the error of the sum along three lines of attitudes.
//!
//! ```text
//! cargo run --example euler_quaternion
//! cargo run --example euler_quaternion -- --data my.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::plot::Series;
use uas::plot::{LegendAt, XyFigure};
use uas::rotation::exercises::EulerQuaternionProblem;

/// Euler angles to a quaternion, the right way and the report's way (report §2.2.1).
#[derive(Parser)]
struct Args {
    /// Attitudes and the sweep of the figure: a TOML file like examples/data/euler_quaternion.toml.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("euler_quaternion.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = EulerQuaternionProblem::load(&args.data)?;
        let report = problem.solve()?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main

        let series = report
            .sweeps
            .iter()
            .map(|s| {
                Series::line(
                    s.label.clone(),
                    s.points.iter().map(|&(a, e)| (a.to_degrees(), e.to_degrees())).collect(),
                )
            })
            .collect();
        let figure = XyFigure {
            legend: LegendAt::Below,
            y_range: Some((0.0, 190.0)),
            ..XyFigure::new(
                "Orientation error of the report's summed quaternion (§2.2.1)",
                "a [°]",
                "orientation error [°]",
                series,
            )
        };
        let path = args.output.figures.join("euler_quaternion.svg");
        figure.write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
