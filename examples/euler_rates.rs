//! Report §2.1.1 and §2.1.2: the ZYX body → world matrix, the matrix W(φ, θ) that maps
//! Euler-angle rates to body rates, its inverse, and how the inverse blows up at pitch ±90°.
//!
//! ```text
//! cargo run --example euler_rates
//! cargo run --example euler_rates -- --data my.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use nalgebra::Vector3;
use uas::cli;
use uas::plot::Series;
use uas::plot::{LegendAt, XyFigure};
use uas::rotation::euler::euler_rate_matrix_inverse;
use uas::rotation::exercises::EulerRatesProblem;

/// ZYX matrix and Euler-rate matrix W (report §2.1.1, §2.1.2).
#[derive(Parser)]
struct Args {
    /// Attitudes, a body rate and a pitch sweep: a TOML file like examples/data/euler_rates.toml.
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("euler_rates.toml"))]
    data: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let problem = EulerRatesProblem::load(&args.data)?;
        let report = problem.solve()?;
        cli::print_answer(&report)?;
        // ANCHOR_END: main

        let omega = Vector3::from(report.body_rate);
        let mut curves = [Vec::new(), Vec::new(), Vec::new()];
        for i in 0..=170 {
            let theta_deg = i as f64 * 0.5; // 0° … 85°
            let rates = euler_rate_matrix_inverse(0.0, theta_deg.to_radians())? * omega;
            for (c, r) in curves.iter_mut().zip(rates.iter()) {
                c.push((theta_deg, *r));
            }
        }
        let [phi, theta, psi] = curves;
        let title = format!(
            "Euler-angle rates for a fixed body rate ω_B = ({}, {}, {}) rad/s, roll 0",
            report.body_rate[0], report.body_rate[1], report.body_rate[2]
        );
        let series = vec![
            Series::line("roll rate dφ/dt", phi),
            Series::line("pitch rate dθ/dt", theta),
            Series::line("yaw rate dψ/dt", psi),
        ];
        let figure = XyFigure {
            legend: LegendAt::UpperLeft,
            ..XyFigure::new(title, "pitch θ [°]", "Euler-angle rate [rad/s]", series)
        };
        let path = args.output.figures.join("euler_rates.svg");
        figure.write_svg(&path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
