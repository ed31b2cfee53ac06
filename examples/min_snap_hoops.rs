//! Report §7.3: the hoop trajectory at every degree from 7 to the report's 20, with the
//! conditioning of the old monomial and of the solved Legendre formulation and what each
//! solution looks like.
//!
//! ```text
//! cargo run --example min_snap_hoops                        # degrees 7 to 20
//! cargo run --example min_snap_hoops -- --compare 7 --compare 9
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::plot::trajectory::{derivatives_figure, path_figure};
use uas::trajectory::{MinSnapFile, degree_study};

/// The hoop trajectory of report §7.3 at several degrees.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Waypoints and corridors, in the layout of min_snap's data file.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("min_snap_hoops.toml"))]
    data: PathBuf,
    /// Degrees to compare with the file's own (repeat the flag for more); they are studied in
    /// increasing order, each once.
    #[arg(long, value_name = "DEGREE", default_values_t = 7..=20, value_parser = degree)]
    compare: Vec<usize>,
    #[command(flatten)]
    output: cli::FigureArgs,
}

/// A degree to compare, within the bound a data file's `degree` has.
fn degree(text: &str) -> Result<usize, String> {
    let max = uas::trajectory::MAX_DEGREE;
    match text.parse::<usize>() {
        Ok(d) if (1..=max).contains(&d) => Ok(d),
        _ => Err(format!("expected a whole number from 1 to {max} (the bound of a data file's `degree`)")),
    }
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let file = MinSnapFile::load(&args.data)?;
        let mut degrees = vec![file.problem.degree];
        degrees.extend(&args.compare);
        degrees.sort_unstable();
        degrees.dedup();
        let study = degree_study(&file, &degrees);
        cli::print_answer(&study)?;
        // ANCHOR_END: main

        // The lowest and the highest degree that solved (all of them would hide each other).
        let mut drawn: Vec<&(usize, uas::trajectory::PiecewiseTrajectory)> =
            study.trajectories.iter().take(1).chain(study.trajectories.iter().skip(1).last()).collect();
        drawn.dedup_by_key(|(d, _)| *d);
        let paths: Vec<(String, &uas::trajectory::PiecewiseTrajectory)> =
            drawn.iter().map(|(d, t)| (format!("degree {d}"), t)).collect();
        let figure = path_figure(&study.title, &file.problem, &paths);
        let out = args.output.figures.join("min_snap_hoops.svg");
        figure.write_svg(&out)?;
        cli::report_figure(&out);
        // The derivatives of the lowest degree that solved: the sensible choice.
        if let Some((d, t)) = study.trajectories.iter().min_by_key(|(d, _)| *d) {
            let title = format!("Derivatives of the hoop path at degree {d}");
            let out = args.output.figures.join("min_snap_hoops_derivatives.svg");
            derivatives_figure(&title, t).write_svg(&out)?;
            cli::report_figure(&out);
        }
        Ok(())
    })
}
