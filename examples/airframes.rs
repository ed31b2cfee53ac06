//! The bundled airframes (course quadrotor, the maze simulator's vehicle, a Crazyflie 2.x) side
//! by side, and the sim core's first closed loop flown on each: the hover hold from rest to
//! z = 1 m and ψ = 0.2 rad. Draws z(t) and ψ(t) of every airframe.
//!
//! ```text
//! cargo run --example airframes                                  # the three bundled airframes
//! cargo run --example airframes -- --vehicle my_airframe.toml    # yours (repeat --vehicle)
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::model::{Vehicle, fly_airframes};
use uas::plot::{Series, TimeSeriesFigure};

/// The bundled airframes and the hover hold flown on each (sim core).
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// Vehicle files (mass, inertia, [[rotor]] layout, coefficients, limits); repeat for several.
    #[arg(long, value_name = "FILE", default_values_os_t = ["vehicle.toml", "maze-vehicle.toml", "crazyflie.toml"].map(cli::bundled_data))]
    vehicle: Vec<PathBuf>,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let vehicles = args.vehicle.iter().map(Vehicle::load).collect::<Result<Vec<_>, _>>()?;
        let report = fly_airframes(&vehicles)?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main
        let series = |channel: &str| -> Vec<Series> {
            report
                .flights
                .iter()
                .enumerate()
                .filter_map(|(i, f)| Some(Series::line(f.vehicle.name.clone(), f.run.log.series(channel)?).coloured(i)))
                .collect()
        };
        // Rotor 1 over its hover speed: where the airframes differ (their limits clamp it).
        let rotor: Vec<Series> = report
            .flights
            .iter()
            .enumerate()
            .filter_map(|(i, f)| {
                let w0 = f.vehicle.hover_speed();
                let points = f.run.log.series("Ω1")?.into_iter().map(|(t, w)| (t, w / w0)).collect();
                Some(Series::line(f.vehicle.name.clone(), points).coloured(i))
            })
            .collect();
        let figure = TimeSeriesFigure::new("Hover hold on each airframe (sim core, controller at 500 Hz)", "t [s]")
            .panel("altitude z [m]", series("z"))
            .panel("yaw ψ [rad]", series("ψ"))
            .panel("rotor 1 speed Ω1 / Ω0 [-]", rotor);
        let path = args.output.figures.join("airframes.svg");
        figure.write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
