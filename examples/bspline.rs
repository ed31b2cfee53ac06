//! Report §5.2: the Cox–de Boor recursion for the report's two-point example, P(u) on its valid
//! range, and what the report's closed box functions would give; figures of the basis functions
//! and of a clamped cubic with its control polygon.
//!
//! ```text
//! cargo run --example bspline                     # the report's example
//! cargo run --example bspline -- --data my.toml   # your own knots and control points
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::plot::trajectory::{basis_figure, curve_figure};
use uas::trajectory::bspline::{BSplineFile, bspline_example};

/// Expand B-spline basis functions (report §5.2) and plot them.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The splines: a TOML file with `samples`, `[example]` and `[illustration]`.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("bspline.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let (data, example, illustration) = BSplineFile::load(&args.data)?;
        let answer = bspline_example(example.degree, example.knots, example.control_points, data.samples)?;
        cli::print_answer(&answer)?;
        // ANCHOR_END: main

        let s = &illustration;
        let basis = basis_figure(
            &format!("B-spline basis, degree {}, clamped knots", s.degree),
            &s.knots,
            s.degree,
            s.control_points.len(),
        );
        let path = args.output.figures.join("bspline_basis.svg");
        basis.write_svg(&path)?;
        cli::report_figure(&path);
        let curve =
            curve_figure(&format!("Clamped B-spline of degree {} and its control polygon", s.degree), s);
        let path = args.output.figures.join("bspline.svg");
        curve.write_svg(&path)?;
        cli::report_figure(&path);
        // The book's step-through explorer of the recursion replays this (bspline_explorer.json.snap).
        cli::write_json(
            &args.output.path("bspline_explorer.json"),
            &uas::plot::explorer::bspline_replay(&answer.spline, &illustration),
        )?;
        Ok(())
    })
}
