//! Exercise 7.2: least-squares fits of PWM against thrust from a (bundled, synthetic) log, the
//! report's two mappings and Bitcraze's map, each judged at hover. Draws the data, the fits and
//! the mappings in one figure.
//!
//! ```text
//! cargo run --example thrust_pwm                          # the bundled synthetic log
//! cargo run --example thrust_pwm -- --data my_log.toml    # yours
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::hardware::{ThrustPwmProblem, thrust_pwm};

/// Thrust-to-PWM fits and mappings (report §7.2).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The log, the vehicle's mass, the firmware map and the report's mappings.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("thrust_pwm.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let (problem, samples) = ThrustPwmProblem::load(&args.data)?;
        let study = thrust_pwm(&problem, &samples)?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let path = args.output.path("thrust_pwm.svg");
        uas::plot::hardware::thrust_pwm_figure(&study).write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
