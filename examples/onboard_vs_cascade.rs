//! Report §7.1: the 3D maze route in the cage flown (a) by the Crazyflie's onboard position
//! controller given each waypoint as a position setpoint, (b) by our cascade sending attitude
//! setpoints to the onboard attitude controller; on the simulated report aircraft, with the
//! firmware's own controller ported (no radio needed).
//!
//! ```text
//! cargo run --example onboard_vs_cascade
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::hardware::firmware::FirmwareGains;
use uas::hardware::mocap::MocapProblem;
use uas::hardware::{
    AcceptanceProblem, FlightPlan, FlightPlanProblem, ThrustPwmProblem, mocap_calibration, onboard_vs_cascade,
};
use uas::model::Vehicle;

/// Fly the maze route with the onboard position controller and with our cascade (report §7.1).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    #[command(flatten)]
    flight: cli::FlightArgs,
    /// The firmware's PID defaults and the motors' lag.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("crazyflie_firmware.toml"))]
    firmware: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        args.flight.check()?;
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.flight.vehicle)?;
        let gains = AcceptanceProblem::load(&args.flight.gains)?;
        let (thrust, _) = ThrustPwmProblem::load(&args.flight.thrust)?;
        let firmware = FirmwareGains::load(&args.firmware)?;
        let (problem, pairs, maze) = MocapProblem::load(&args.flight.data)?;
        let mocap = mocap_calibration(&problem, &pairs, &maze)?;
        let plan = FlightPlan::from_route(
            &mocap.route,
            args.flight.segment,
            &FlightPlanProblem::load(&args.flight.plan)?,
        )?;
        let study = onboard_vs_cascade(
            &vehicle,
            &gains,
            thrust.firmware,
            &firmware,
            &plan,
            args.flight.rate,
            &maze,
            &mocap,
        )?;
        cli::print_answer(&study)?;
        // ANCHOR_END: main
        let top = args.output.path("onboard_vs_cascade.svg");
        uas::plot::hardware::onboard_views(&study).write_svg(&top)?;
        cli::report_figure(&top);
        let over_time = args.output.path("onboard_vs_cascade_time.svg");
        uas::plot::hardware::onboard_over_time(&study).write_svg(&over_time)?;
        cli::report_figure(&over_time);
        Ok(())
    })
}
