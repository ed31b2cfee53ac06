//! Report §5.1: the polynomial that meets position, velocity and acceleration conditions at both
//! ends of [0, T]. Prints the linear system, its solution and a check of every condition, and
//! draws x, ẋ and ẍ over time.
//!
//! ```text
//! cargo run --example quintic                       # the report's rest-to-rest move
//! cargo run --example quintic -- --data my.toml     # your own boundary conditions
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::plot::{Series, TimeSeriesFigure};
use uas::trajectory::PolynomialProblem;

/// Solve a boundary-value polynomial (report §5.1) and plot it.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Boundary conditions: a TOML file with `duration`, `[start]` and `[end]`
    /// (position, velocity, acceleration, optionally jerk).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("quintic.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = PolynomialProblem::load(&args.data)?;
        let solution = problem.solve()?;
        cli::print_answer(&solution)?;
        // ANCHOR_END: main

        let x = &solution.polynomial;
        let (v, a) = (x.derivative(1), x.derivative(2));
        let samples = |p: &uas::trajectory::Polynomial| -> Vec<(f64, f64)> {
            (0..=200).map(|i| problem.duration * i as f64 / 200.0).map(|t| (t, p.eval(t))).collect()
        };
        let figure = TimeSeriesFigure::new("Quintic rest-to-rest move (report §5.1)", "t [s]")
            .panel("position x [m]", vec![Series::line("x(t)", samples(x))])
            .panel("velocity ẋ [m/s]", vec![Series::line("ẋ(t)", samples(&v))])
            .panel("acceleration ẍ [m/s²]", vec![Series::line("ẍ(t)", samples(&a))]);
        let path = args.output.figures.join("quintic.svg");
        figure.write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
