//! Report §2.1.4 and §2.2.3: the quadrotor from rest with its rotor speeds held constant,
//! integrated in the Euler-angle form and the quaternion form, with Dopri5 and RK4. Prints the
//! states along each run and how far the forms and integrators are apart; draws p(t) and Θ(t).
//!
//! ```text
//! cargo run --example open_loop                                     # the report's runs
//! cargo run --example open_loop -- --data my_runs.toml --vehicle my_vehicle.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::model::{OpenLoopSpec, OpenLoopStudy, Vehicle};
use uas::plot::model::open_loop_figure;
use uas::plot::slug;

/// Open-loop runs of the quadrotor model (report §2.1.4, §2.2.3).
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
        let spec = OpenLoopSpec::load(&args.data)?;
        let study = OpenLoopStudy::run(&vehicle, &spec)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        for run in &study.runs {
            let path = args.output.figures.join(format!("open_loop_{}.svg", slug(&run.spec.name)));
            open_loop_figure(run).write_svg(&path)?;
            cli::report_figure(&path);
        }
        Ok(())
    })
}
