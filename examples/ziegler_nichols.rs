//! Exercises 3.1 and 3.3, tuning: the automated Ziegler–Nichols search (K_p raised by bisection
//! until the oscillation neither grows nor decays), both rules' gains from what it finds, and the
//! report's own K_c and T_c checked the same way. Draws the gain sets' step responses.
//!
//! ```text
//! cargo run --example ziegler_nichols                              # the bundled searches
//! cargo run --example ziegler_nichols -- --data my_tuning.toml   # yours
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::control::{TuningProblem, ziegler_nichols_tuning};
use uas::model::Vehicle;

/// Ziegler–Nichols tuning, automated (report §3.1, §3.3).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Searches, the other loops' gains, and the report's stated values.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("ziegler_nichols.toml"))]
    data: PathBuf,
    /// The vehicle.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("vehicle.toml"))]
    vehicle: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.vehicle)?;
        let problem = TuningProblem::load(&args.data)?;
        eprintln!("searching {} loop(s) for the ultimate gain …", problem.search.len());
        let study = ziegler_nichols_tuning(&vehicle, &problem)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        for (file, figure) in uas::plot::control::tuning_figures(&study) {
            let path = args.output.path(&file);
            figure.write_svg(&path)?;
            cli::report_figure(&path);
        }
        Ok(())
    })
}
