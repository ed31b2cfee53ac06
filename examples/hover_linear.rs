//! Report §2.3: the hover rotor speed, the linear model A, B at hover, and the linear model
//! against the nonlinear one on the report's inputs and on a small input near hover.
//!
//! ```text
//! cargo run --example hover_linear
//! cargo run --example hover_linear -- --data my_runs.toml --vehicle my_vehicle.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::model::{HoverStudy, OpenLoopSpec, Vehicle};
use uas::plot::model::linear_figure;
use uas::plot::slug;

/// Hover linearization of the quadrotor model (report §2.3).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The runs: a TOML file with `[dopri5]`, `[[run]]` entries and `[small_input]`.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("open_loop.toml"))]
    data: PathBuf,
    /// The vehicle constants (mass, k, L, b, D, I, g).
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
        let spec = OpenLoopSpec::load_for(&args.data, &vehicle)?;
        let study = HoverStudy::run(&vehicle, &spec)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        for (name, nonlinear, linear) in &study.runs {
            let path = args.output.figures.join(format!("hover_linear_{}.svg", slug(name)));
            linear_figure(name, nonlinear, linear).write_svg(&path)?;
            cli::report_figure(&path);
        }
        Ok(())
    })
}
