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
    /// The calibration and route (§7.1).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("mocap_calibration.toml"))]
    data: PathBuf,
    /// Our cascade's gains (§7.2).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("acceptance.toml"))]
    gains: PathBuf,
    /// The firmware's thrust map (§7.2).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("thrust_pwm.toml"))]
    thrust: PathBuf,
    /// The aircraft.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("crazyflie-with-markers.toml"))]
    vehicle: PathBuf,
    /// The flight area (the cage), the take-off and the landing.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("flight_plan.toml"))]
    plan: PathBuf,
    /// The firmware's PID defaults and the motors' lag.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("crazyflie_firmware.toml"))]
    firmware: PathBuf,
    /// [s] spent on each waypoint.
    #[arg(long, default_value_t = 3.0)]
    segment: f64,
    /// [Hz] of our cascade's attitude setpoints.
    #[arg(long, default_value_t = 50.0)]
    rate: f64,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        if let Some(problem) = uas::hardware::wire::setpoint_rate_problem(args.rate) {
            return Err(problem.into());
        }
        if !(args.segment >= 0.5 && args.segment <= 60.0) {
            return Err(format!("expected --segment from 0.5 to 60 s, found {}", args.segment).into());
        }
        // ANCHOR: main
        let vehicle = Vehicle::load(&args.vehicle)?;
        let gains = AcceptanceProblem::load(&args.gains)?;
        let (thrust, _) = ThrustPwmProblem::load(&args.thrust)?;
        let firmware = FirmwareGains::load(&args.firmware)?;
        let (problem, pairs, maze) = MocapProblem::load(&args.data)?;
        let mocap = mocap_calibration(&problem, &pairs, &maze)?;
        let plan = FlightPlan::from_route(&mocap.route, args.segment, &FlightPlanProblem::load(&args.plan)?)?;
        let study = onboard_vs_cascade(
            &vehicle,
            &gains,
            thrust.firmware,
            &firmware,
            &plan,
            args.rate,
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
