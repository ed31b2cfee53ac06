//! Exercises 6.2–6.3: the cascade tuned inner loop first (a roll step with the attitude PD),
//! then steps of 5 m in x, y and z with their metrics, and the largest x and z steps survived
//! with and without the position loop's saturation. Draws the steps.
//!
//! ```text
//! cargo run --example cascade_steps                                   # the bundled gains
//! cargo run --example cascade_steps -- --controller my-gains.toml     # yours
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::mission::{CascadeSpec, CascadeStepProblem, cascade_steps};
use uas::model::Vehicle;

/// Tuning steps and the saturation study of the cascade (report §6.2–6.3).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The steps and the saturation search.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("cascade_steps.toml"))]
    data: PathBuf,
    #[command(flatten)]
    mission: cli::MissionArgs,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.mission.vehicle)?;
        let cascade = CascadeSpec::load(&args.mission.controller)?;
        let problem = CascadeStepProblem::load(&args.data)?;
        let study = cascade_steps(&vehicle, &cascade, &problem)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let path = args.output.path("cascade_steps.svg");
        uas::plot::simulation::cascade_steps_figure(&study).write_svg(&path)?;
        cli::report_figure(&path);
        if !study.comparison.is_empty() {
            let path = args.output.path("cascade_saturation.svg");
            uas::plot::simulation::saturation_figure(&study).write_svg(&path)?;
            cli::report_figure(&path);
        }
        Ok(())
    })
}
