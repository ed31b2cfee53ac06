//! Report §1.2 and §1.3: ZXZ at sin θ = 0 and ZYX at cos θ = 0. What the matrix collapses to,
//! what the inverse can recover, and what both axis–angle inverses give. Draws the (ψ, φ) pairs
//! that give the same matrix.
//!
//! ```text
//! cargo run --example gimbal_lock
//! cargo run --example gimbal_lock -- --data my.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::plot::Series;
use uas::plot::{LegendAt, XyFigure};
use uas::rotation::AxisAngleCase;
use uas::rotation::exercises::{GimbalProblem, same_matrix_pairs};

/// Gimbal lock of the ZXZ and ZYX sequences (report §1.2, §1.3).
#[derive(Parser)]
struct Args {
    /// Locked attitudes: a TOML file like examples/data/gimbal_lock.toml.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("gimbal_lock.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = GimbalProblem::load(&args.data)?;
        let report = problem.solve()?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main

        let mut series = Vec::new();
        for ((seq, angles), case) in problem.cases().iter().zip(&report.cases) {
            // The identity's line (ψ + φ = 0) is left out: it would need an eighth colour.
            let identity = case.axis_angle.case == AxisAngleCase::Identity;
            if let (Some(lock), false) = (&case.inverse.lock, identity) {
                let pairs = same_matrix_pairs(*seq, *angles, 5.0)?;
                let label = format!(
                    "{seq}, θ = {:.0}°: {} = {:.0}°",
                    angles[1].to_degrees(),
                    lock.name,
                    lock.combination.to_degrees()
                );
                series.push(Series::dots(label, pairs));
            }
        }
        let figure = XyFigure {
            x_range: Some((-185.0, 185.0)),
            y_range: Some((-185.0, 185.0)),
            legend: LegendAt::Below,
            size: (640, 640),
            ..XyFigure::new(
                "Angle pairs with the same matrix at gimbal lock (5° grid)",
                "ψ [°]",
                "φ [°]",
                series,
            )
        };
        let path = args.output.figures.join("gimbal_lock.svg");
        figure.write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
