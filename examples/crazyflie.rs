//! Flies the 3D maze route on a real Crazyflie with our controllers, over a Crazyradio, with
//! Bitcraze's own Rust library (crates.io `crazyflie-lib`); or, without a radio or with
//! `--dry-run`, flies it on the simulated Crazyflie and prints the setpoints it would send, at
//! the rate it would send them. Built only with the `crazyflie` feature:
//!
//! ```text
//! cargo run --example crazyflie --features crazyflie -- --dry-run          # no aircraft needed
//! cargo run --example crazyflie --features crazyflie -- --dry-run --firmware   # the firmware in the loop
//! cargo run --example crazyflie --features crazyflie -- --uri radio://0/80/2M/E7E7E7E7E7
//! ```
//!
//! Both fly the plan of `examples/data/flight_plan.toml`: take-off from the floor, the route, a
//! descent ramp to the floor, the motors cut only on the ground; a plan that leaves the cage is
//! refused before take-off.
//!
//! A real flight needs a positioning system (motion capture, Lighthouse or Loco) feeding the
//! Crazyflie's estimator: the pilot reads `stateEstimate.*` at the setpoint rate.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use uas::cli;
use uas::fixed::fixed;
use uas::hardware::firmware::flight::Tamper;
use uas::hardware::firmware::{FirmwareGains, firmware_in_the_loop};
use uas::hardware::flight_plan::Phase;
use uas::hardware::mocap::MocapProblem;
use uas::hardware::pilot::{MOTORS_OFF, Pilot, state_from_estimate};
use uas::hardware::{
    AcceptanceProblem, CrazyflieSetpoint, FlightPlan, FlightPlanProblem, ThrustPwmProblem, dry_run,
    mocap_calibration,
};
use uas::model::Vehicle;

/// Fly the calibrated maze route on a Crazyflie (report §7.1–7.2).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    #[command(flatten)]
    flight: cli::FlightArgs,
    /// Radio URI; without one the first Crazyflie a scan finds.
    #[arg(long)]
    uri: Option<String>,
    /// Simulate and print the setpoints instead of flying, radio or not.
    #[arg(long)]
    dry_run: bool,
    /// In the dry run, fly the setpoints through the Crazyflie firmware's own controller (ported)
    /// and print how the flight went, instead of the setpoints.
    #[arg(long)]
    firmware: bool,
    /// The firmware's PID defaults and the motors' lag, for `--firmware`.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("crazyflie_firmware.toml"))]
    firmware_gains: PathBuf,
    /// In the dry run, print without waiting between setpoints.
    #[arg(long)]
    no_wait: bool,
    #[command(flatten)]
    output: cli::FigureArgs,
}

const HEADER: &str = "  t [s]    wp  z [m] roll [°] pitch [°] yaw [°/s] thrust";

fn print_setpoint(t: f64, phase: Phase, z: f64, s: &CrazyflieSetpoint) {
    let f = |v: f32| fixed(v as f64, 3);
    println!(
        "{:>7} {:>5} {:>6} {:>8} {:>8} {:>8} {:>6}",
        fixed(t, 2),
        phase.to_string(),
        fixed(z, 3),
        f(s.roll),
        f(s.pitch),
        f(s.yaw_rate),
        s.thrust
    );
}

/// Whether this machine has USB at all: without it the radio library cannot even start (rusb
/// panics in its own thread), so there is nothing to scan.
fn usb_present() -> bool {
    std::path::Path::new("/dev/bus/usb").exists() || !cfg!(target_os = "linux")
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        args.flight.check()?;
        let vehicle = Vehicle::load(&args.flight.vehicle)?;
        let gains = AcceptanceProblem::load(&args.flight.gains)?;
        let (thrust, _) = ThrustPwmProblem::load(&args.flight.thrust)?;
        let (problem, pairs, maze) = MocapProblem::load(&args.flight.data)?;
        let route = mocap_calibration(&problem, &pairs, &maze)?.route;
        // Refused here, before any radio: a plan with a point outside the cage.
        let plan = FlightPlan::from_route(
            &route,
            args.flight.segment,
            &FlightPlanProblem::load(&args.flight.plan)?,
        )?;
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
        let link = crazyflie_lib::crazyflie_link::LinkContext::new();
        let uri = match (&args.uri, args.dry_run) {
            (_, true) => None,
            (Some(uri), false) => Some(uri.clone()),
            (None, false) if usb_present() => {
                runtime.block_on(link.scan([0xE7; 5])).ok().and_then(|found| found.into_iter().next())
            }
            (None, false) => None,
        };
        match uri {
            None => {
                if args.firmware {
                    eprintln!(
                        "dry run: no radio flight; the plan flown by the firmware's own controller, ported:"
                    );
                    let gains_fw = FirmwareGains::load(&args.firmware_gains)?;
                    let flight = firmware_in_the_loop(
                        &vehicle,
                        &gains,
                        thrust.firmware,
                        &gains_fw,
                        &plan,
                        args.flight.rate,
                        Tamper::NONE,
                    )?;
                    return Ok(cli::print_answer(&flight)?);
                }
                eprintln!(
                    "dry run: no radio flight; the setpoints a flight would send, {} per second:",
                    args.flight.rate
                );
                println!("{HEADER}");
                let run = dry_run(&vehicle, &gains, thrust.firmware, &plan, args.flight.rate)?;
                let start = Instant::now();
                for s in &run.setpoints {
                    if !args.no_wait {
                        let due = Duration::from_secs_f64(s.time);
                        std::thread::sleep(due.saturating_sub(start.elapsed()));
                    }
                    print_setpoint(s.time, s.phase, s.position[2], &s.setpoint);
                }
                Ok(())
            }
            Some(uri) => runtime.block_on(fly(&link, &uri, &vehicle, &gains, &thrust, &plan, &args)),
        }
    })
}

/// The real flight: unlock the thrust, then every 1/rate s read the estimate and send the
/// pilot's setpoint, until the plan's landing has put the aircraft on the ground; then the
/// motors off and a stop notification, also on any error or when the plan's time is up.
async fn fly(
    link: &crazyflie_lib::crazyflie_link::LinkContext,
    uri: &str,
    vehicle: &Vehicle,
    gains: &AcceptanceProblem,
    thrust: &ThrustPwmProblem,
    plan: &FlightPlan,
    args: &Args,
) -> Result<(), Box<dyn std::error::Error>> {
    use crazyflie_lib::subsystems::log::LogPeriod;
    eprintln!("connecting to {uri}");
    let cf = crazyflie_lib::Crazyflie::connect_from_uri(link, uri, crazyflie_lib::NoTocCache).await?;
    let names = [
        "stateEstimate.x",
        "stateEstimate.y",
        "stateEstimate.z",
        "stateEstimate.vx",
        "stateEstimate.vy",
        "stateEstimate.vz",
        "stateEstimate.roll",
        "stateEstimate.pitch",
        "stateEstimate.yaw",
    ];
    let mut block = cf.log.create_block().await?;
    for name in names {
        block.add_variable(name).await?;
    }
    let period_ms = (1000.0 / args.flight.rate).round().max(10.0) as u64;
    let stream = block.start(LogPeriod::from_millis(period_ms)?).await?;
    let mut pilot = Pilot::new(vehicle, gains, thrust.firmware);
    cf.commander.setpoint_rpyt(0.0, 0.0, 0.0, 0).await?; // unlocks the thrust
    let start = Instant::now();
    let result: Result<(), Box<dyn std::error::Error>> = async {
        while start.elapsed().as_secs_f64() < plan.deadline() {
            let sample = stream.next().await?;
            let v = |n: &str| sample.data.get(n).map(|x| x.to_f64_lossy()).unwrap_or(f64::NAN);
            let state = state_from_estimate(
                [v(names[0]), v(names[1]), v(names[2])],
                [v(names[3]), v(names[4]), v(names[5])],
                v(names[6]),
                v(names[7]),
                v(names[8]),
            );
            let t = start.elapsed().as_secs_f64();
            if plan.touched_down(t, state[2]) {
                print_setpoint(t, Phase::Landed, state[2], &MOTORS_OFF);
                return Ok(());
            }
            let s = pilot.setpoint(&state, &plan.reference(t), period_ms as f64 / 1000.0);
            cf.commander.setpoint_rpyt(s.roll, s.pitch, s.yaw_rate, s.thrust).await?;
            print_setpoint(t, plan.phase(t), state[2], &s);
        }
        Err("the plan's time was up before touchdown: motors cut in the air".into())
    }
    .await;
    let m = MOTORS_OFF;
    cf.commander.setpoint_rpyt(m.roll, m.pitch, m.yaw_rate, m.thrust).await?;
    cf.commander.notify_setpoint_stop(0).await?;
    cf.disconnect().await;
    let _ = &args.output;
    result
}
