//! Flies the 3D maze route on a real Crazyflie with our controllers, over a Crazyradio, with
//! Bitcraze's own Rust library (crates.io `crazyflie-lib`); or, without a radio or with
//! `--dry-run`, flies it on the simulated Crazyflie and prints the setpoints it would send, at
//! the rate it would send them. Built only with the `crazyflie` feature:
//!
//! ```text
//! cargo run --example crazyflie --features crazyflie -- --dry-run          # no aircraft needed
//! cargo run --example crazyflie --features crazyflie -- --uri radio://0/80/2M/E7E7E7E7E7
//! ```
//!
//! A real flight needs a positioning system (motion capture, Lighthouse or Loco) feeding the
//! Crazyflie's estimator: the pilot reads `stateEstimate.*` at the setpoint rate.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::Parser;
use uas::cli;
use uas::fixed::fixed;
use uas::hardware::mocap::{MocapProblem, Waypoint};
use uas::hardware::pilot::{Pilot, route_reference, state_from_estimate};
use uas::hardware::{AcceptanceProblem, CrazyflieSetpoint, ThrustPwmProblem, dry_run, mocap_calibration};
use uas::model::Vehicle;

/// Fly the calibrated maze route on a Crazyflie (report §7.1–7.2).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The calibration and route (§7.1).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("mocap_calibration.toml"))]
    data: PathBuf,
    /// Gains and loop settings (§7.2).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("acceptance.toml"))]
    gains: PathBuf,
    /// The firmware's thrust map (§7.2).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("thrust_pwm.toml"))]
    thrust: PathBuf,
    /// The aircraft.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("crazyflie.toml"))]
    vehicle: PathBuf,
    /// Radio URI; without one the first Crazyflie a scan finds.
    #[arg(long)]
    uri: Option<String>,
    /// Simulate and print the setpoints instead of flying, radio or not.
    #[arg(long)]
    dry_run: bool,
    /// In the dry run, print without waiting between setpoints.
    #[arg(long)]
    no_wait: bool,
    /// [s] spent on each waypoint.
    #[arg(long, default_value_t = 3.0)]
    segment: f64,
    /// [Hz] of the setpoints.
    #[arg(long, default_value_t = 50.0)]
    rate: f64,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn print_setpoint(t: f64, waypoint: usize, s: &CrazyflieSetpoint) {
    let f = |v: f32| fixed(v as f64, 3);
    println!(
        "{:>7} {waypoint:>3} {:>8} {:>8} {:>8} {:>6}",
        fixed(t, 2),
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
        if !(args.rate > 0.0 && args.rate <= 1000.0 && args.segment > 0.0 && args.segment <= 60.0) {
            return Err("expected --rate from 0 to 1000 Hz and --segment from 0 to 60 s".into());
        }
        let vehicle = Vehicle::load(&args.vehicle)?;
        let gains = AcceptanceProblem::load(&args.gains)?;
        let (thrust, _) = ThrustPwmProblem::load(&args.thrust)?;
        let (problem, pairs, maze) = MocapProblem::load(&args.data)?;
        let route = mocap_calibration(&problem, &pairs, &maze)?.route;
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
                eprintln!(
                    "dry run: no radio flight; the setpoints a flight would send, {} per second:",
                    args.rate
                );
                println!("  t [s]  wp roll [°] pitch [°] yaw [°/s] thrust");
                let setpoints = dry_run(&vehicle, &gains, thrust.firmware, &route, args.segment, args.rate)?;
                let start = Instant::now();
                for s in &setpoints {
                    if !args.no_wait {
                        let due = Duration::from_secs_f64(s.time);
                        std::thread::sleep(due.saturating_sub(start.elapsed()));
                    }
                    print_setpoint(s.time, s.waypoint, &s.setpoint);
                }
                Ok(())
            }
            Some(uri) => runtime.block_on(fly(&link, &uri, &vehicle, &gains, &thrust, &route, &args)),
        }
    })
}

/// The real flight: unlock the thrust, then every 1/rate s read the estimate and send the
/// pilot's setpoint; a zero-thrust setpoint and a stop notification at the end, or on any error.
async fn fly(
    link: &crazyflie_lib::crazyflie_link::LinkContext,
    uri: &str,
    vehicle: &Vehicle,
    gains: &AcceptanceProblem,
    thrust: &ThrustPwmProblem,
    route: &[Waypoint],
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
    let period_ms = (1000.0 / args.rate).round().max(10.0) as u64;
    let stream = block.start(LogPeriod::from_millis(period_ms)?).await?;
    let reference = route_reference(route, args.segment);
    let mut pilot = Pilot::new(vehicle, gains, thrust.firmware);
    cf.commander.setpoint_rpyt(0.0, 0.0, 0.0, 0).await?; // unlocks the thrust
    let start = Instant::now();
    let horizon = args.segment * route.len() as f64;
    let result: Result<(), Box<dyn std::error::Error>> = async {
        while start.elapsed().as_secs_f64() < horizon {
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
            let s = pilot.setpoint(&state, &reference(t), period_ms as f64 / 1000.0);
            cf.commander.setpoint_rpyt(s.roll, s.pitch, s.yaw_rate, s.thrust).await?;
            print_setpoint(t, ((t / args.segment) as usize).min(route.len() - 1), &s);
        }
        Ok(())
    }
    .await;
    cf.commander.setpoint_rpyt(0.0, 0.0, 0.0, 0).await?;
    cf.commander.notify_setpoint_stop(0).await?;
    cf.disconnect().await;
    let _ = &args.output;
    result
}
