//! Exercise 7.2, the thrust-to-PWM mapping: least-squares fits of a (here synthetic) log of PWM
//! commands and z accelerations, the report's two mappings, and Bitcraze's published map, each
//! judged by what it commands at hover. Input: `examples/data/thrust_pwm.toml`.

use std::fmt;
use std::path::Path;

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::log::LogTable;
use super::stats::{CONFIDENCE, FitError, LeastSquares, least_squares, polynomial_design};
use super::thrust_map::{FirmwareMap, LinearMapping, PWM_FULL};
use crate::data::{DataError, DataFile, require_finite};
use crate::fixed::fixed;
use crate::rng::SplitMix;

/// `[vehicle]`: what turns an acceleration in G into a thrust, T = m g a_z.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LogVehicle {
    /// [kg].
    pub mass: f64,
    /// [m/s²].
    pub gravity: f64,
}

/// `[report]`: the report's two mappings and the numbers of its derivation (10a)–(11d).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReportMappings {
    /// The regression of §7.2: c0 = 20879, c1 = 31130.
    pub regression: LinearMapping,
    /// The hover-anchored mapping (11b)–(11c): c0 = 44150, c1 = 30216.
    pub hover_anchored: LinearMapping,
    /// The hover PWM in (10a), c1 = 44000 − m g C.
    pub anchor_pwm: f64,
    /// C of (10a), (11a).
    pub anchor_constant: f64,
    /// The thrust range [N] the report says its simulated controller asked for ("[6;8]").
    pub simulated_thrust: [f64; 2],
}

/// `[synthetic]`: how the bundled rows were made, so a test can make them again.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SyntheticLog {
    /// Seed of [`SplitMix`].
    pub seed: u64,
    /// Number of rows.
    pub samples: usize,
    /// [Hz] of the rows.
    pub rate: f64,
    /// Lowest and highest PWM of the sweep.
    pub pwm_range: [f64; 2],
    /// [s] of one sweep.
    pub period: f64,
    /// Standard deviation [G] of the Gaussian noise added to a_z.
    pub noise: f64,
}

/// `examples/data/thrust_pwm.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ThrustPwmProblem {
    /// Mass and gravity of the logged aircraft.
    pub vehicle: LogVehicle,
    /// Bitcraze's per-rotor map.
    pub firmware: FirmwareMap,
    /// The report's mappings.
    pub report: ReportMappings,
    /// How the bundled log was made (absent for a real log).
    pub synthetic: Option<SyntheticLog>,
    /// The samples: columns `time` [s], `pwm`, `acc_z` [G].
    pub log: LogTable,
}

/// The samples of a thrust log, checked.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustSamples {
    /// [s].
    pub time: Vec<f64>,
    /// PWM command, the same on every motor.
    pub pwm: Vec<f64>,
    /// Total thrust [N] = m g a_z.
    pub thrust: Vec<f64>,
}

impl ThrustPwmProblem {
    /// The bundled `examples/data/thrust_pwm.toml`.
    pub fn bundled() -> Result<(Self, ThrustSamples), DataError> {
        Self::load(crate::data::bundled_data("thrust_pwm.toml"))
    }

    /// Reads and checks a thrust log file; `Err` names the file, line and field.
    pub fn load(path: impl AsRef<Path>) -> Result<(Self, ThrustSamples), DataError> {
        let file = DataFile::read(path)?;
        let problem: Self = file.parse()?;
        let samples = problem.check(&file)?;
        Ok((problem, samples))
    }

    fn check(&self, file: &DataFile) -> Result<ThrustSamples, DataError> {
        let positive = |field: &str, v: f64| -> Result<f64, DataError> {
            require_finite(file, field, v)?;
            if v > 0.0 {
                Ok(v)
            } else {
                Err(file.error(field, format!("expected a value greater than 0, found {v}")))
            }
        };
        let (m, g) = (
            positive("vehicle.mass", self.vehicle.mass)?,
            positive("vehicle.gravity", self.vehicle.gravity)?,
        );
        positive("firmware.a", self.firmware.a)?;
        positive("firmware.b", self.firmware.b)?;
        crate::data::count(file, "firmware.rotors", self.firmware.rotors, 1..=16, "rotors")?;
        let r = &self.report;
        for (field, v) in [
            ("report.regression.c0", r.regression.c0),
            ("report.regression.c1", r.regression.c1),
            ("report.hover_anchored.c0", r.hover_anchored.c0),
            ("report.hover_anchored.c1", r.hover_anchored.c1),
            ("report.simulated_thrust", r.simulated_thrust[0]),
            ("report.simulated_thrust", r.simulated_thrust[1]),
        ] {
            require_finite(file, field, v)?;
        }
        positive("report.anchor_pwm", r.anchor_pwm)?;
        positive("report.anchor_constant", r.anchor_constant)?;
        if let Some(s) = &self.synthetic {
            positive("synthetic.rate", s.rate)?;
            positive("synthetic.period", s.period)?;
            require_finite(file, "synthetic.noise", s.noise)?;
            crate::data::count(file, "synthetic.samples", s.samples, 1..=super::log::MAX_ROWS, "rows")?;
            for v in s.pwm_range {
                require_finite(file, "synthetic.pwm_range", v)?;
            }
        }
        // A quadratic has three coefficients: four rows leave one residual to judge it by.
        let [time, pwm, acc] =
            <[Vec<f64>; 3]>::try_from(self.log.columns(file, "log", &["time", "pwm", "acc_z"], 4)?)
                .expect("three columns asked for");
        let full = self.firmware.full_thrust();
        // Issue 30, class 5: a mass of 1e-12 kg was blamed on the samples ("do not vary enough"),
        // one of 100 kg on the log's first row. An aircraft this firmware map flies hovers on a
        // share of its full thrust: its weight says whether the mass (or gravity) is in its unit.
        let weight = m * g;
        if !(MIN_HOVER_SHARE * full..=full).contains(&weight) {
            return Err(file.error(
                "vehicle.mass",
                format!(
                    "expected a weight m g the firmware map can hold up, from {} % of its full thrust {} N to all of it, \
                     found m g = {} N (mass {} kg, gravity {} m/s²): check the mass is in kg",
                    MIN_HOVER_SHARE * 100.0,
                    fixed(full, 4),
                    crate::data::shown(weight),
                    crate::data::shown(m),
                    crate::data::shown(g)
                ),
            ));
        }
        let mut thrust = Vec::with_capacity(acc.len());
        for (i, (&p, &a)) in pwm.iter().zip(&acc).enumerate() {
            let field = format!("log.rows[{i}]");
            if !(0.0..=PWM_FULL).contains(&p) {
                return Err(file.error(&field, format!("expected a PWM from 0 to {PWM_FULL}, found {p}")));
            }
            let t = m * g * a;
            if !(0.0..=full).contains(&t) {
                return Err(file.error(
                    &field,
                    format!(
                        "expected a thrust m g a_z from 0 to the firmware map's full thrust {} N, found {} N (a_z = {a} G): check the mass and that a_z is in G",
                        fixed(full, 4),
                        fixed(t, 4)
                    ),
                ));
            }
            thrust.push(t);
        }
        // The quadratic fit has three coefficients: a log at one or two PWM values cannot tell them
        // apart (the fit's RankDeficient, which names no file), so it is refused here.
        let distinct = |v: &[f64]| {
            let mut v = v.to_vec();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v.len()
        };
        let (pwms, thrusts) = (distinct(&pwm), distinct(&thrust));
        if pwms.min(thrusts) < 3 {
            return Err(file.error(
                "log.rows",
                format!(
                    "expected a log that sweeps the PWM: a quadratic fit needs at least 3 different PWM values and \
                     thrusts, found {pwms} PWM values and {thrusts} thrusts"
                ),
            ));
        }
        Ok(ThrustSamples { time, pwm, thrust })
    }
}

/// The least share of the firmware map's full thrust an aircraft's weight may be: a log of an
/// aircraft hovering on less is a mass in the wrong unit, not a flight.
pub const MIN_HOVER_SHARE: f64 = 0.001;

/// A standard normal sample (Box–Muller) from the crate's generator.
fn gaussian(rng: &mut SplitMix) -> f64 {
    let u1 = 1.0 - rng.uniform(0.0, 1.0); // in (0, 1]: ln stays finite
    let u2 = rng.uniform(0.0, 1.0);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The rows of a synthetic log: a PWM sweep (a sine between the range's ends, plus a uniform
/// jitter of a tenth of the range, as a pilot's stick would add), a_z [G] from the firmware map
/// with Gaussian noise, rounded as a log would store them (time 0.01 s, PWM 1, a_z 1e-4 G).
pub fn synthetic_rows(spec: &SyntheticLog, firmware: &FirmwareMap, vehicle: &LogVehicle) -> Vec<[f64; 3]> {
    let mut rng = SplitMix(spec.seed);
    let [lo, hi] = spec.pwm_range;
    let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
    (0..spec.samples)
        .map(|k| {
            let t = k as f64 / spec.rate;
            let sweep = mid + 0.9 * half * (2.0 * std::f64::consts::PI * t / spec.period).sin();
            let pwm = (sweep + rng.uniform(-0.1, 0.1) * half).round().clamp(0.0, PWM_FULL);
            let acc =
                firmware.thrust(pwm) / (vehicle.mass * vehicle.gravity) + spec.noise * gaussian(&mut rng);
            [(t * 100.0).round() / 100.0, pwm, (acc * 1e4).round() / 1e4]
        })
        .collect()
}

/// One mapping judged at hover: what it commands, and what Bitcraze's map makes of it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoverCheck {
    /// The mapping's name.
    pub name: String,
    /// Its PWM at the hover thrust (unclamped).
    pub pwm: f64,
    /// The thrust [N] the firmware map gives at that PWM (clamped to 0 ..= 65535).
    pub thrust: f64,
    /// That thrust over the weight m g: 1 hovers, below 1 sinks, above climbs.
    pub thrust_to_weight: f64,
}

/// What the exercise computes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThrustPwmStudy {
    /// The data it ran on.
    pub problem: ThrustPwmProblem,
    /// The checked samples.
    pub samples: ThrustSamples,
    /// The time the log spans, last sample's time minus the first's [s].
    pub log_duration: f64,
    /// PWM = c0 + c1 T.
    pub linear: LeastSquares,
    /// PWM = c0 + c1 T + c2 T².
    pub quadratic: LeastSquares,
    /// Per-rotor thrust = a p² + b p, through the origin: the firmware's own form.
    pub firmware_form: LeastSquares,
    /// The hover thrust m g [N].
    pub hover_thrust: f64,
    /// Every mapping at hover.
    pub hover: Vec<HoverCheck>,
    /// m g = (anchor PWM − c1) / C [N], from (10a).
    pub implied_weight: f64,
    /// The mass (10a) implies [kg].
    pub implied_mass: f64,
    /// The mass [kg] Bitcraze's map holds up at the hover-anchored c0 (the report's hover PWM).
    pub firmware_mass_at_anchor: f64,
    /// The regression mapping at the report's simulated thrust range.
    pub simulated_pwm: [f64; 2],
    /// Bitcraze's map's local slope dPWM/dT [PWM per N] at hover.
    pub firmware_slope_at_hover: f64,
    /// The thrust [N] of Bitcraze's map at full PWM.
    pub firmware_full_thrust: f64,
}

// ANCHOR: thrust_pwm
/// Exercise 7.2: fits PWM against thrust (linear and quadratic) and the firmware's form, and
/// judges the report's mappings, the fits and Bitcraze's inverse by the thrust each gives at hover.
pub fn thrust_pwm(problem: &ThrustPwmProblem, samples: &ThrustSamples) -> Result<ThrustPwmStudy, FitError> {
    let pwm = DVector::from_column_slice(&samples.pwm);
    let linear = least_squares(&polynomial_design(&samples.thrust, &[0, 1]), &pwm)?;
    let quadratic = least_squares(&polynomial_design(&samples.thrust, &[0, 1, 2]), &pwm)?;
    let f = &problem.firmware;
    let p: Vec<f64> = samples.pwm.iter().map(|v| v / PWM_FULL).collect();
    let per_rotor = DVector::from_iterator(p.len(), samples.thrust.iter().map(|t| t / f.rotors as f64));
    let firmware_form = least_squares(&polynomial_design(&p, &[2, 1]), &per_rotor)?;

    let (m, g) = (problem.vehicle.mass, problem.vehicle.gravity);
    let weight = m * g;
    let judge = |name: &str, pwm: f64| {
        let thrust = f.thrust(pwm.clamp(0.0, PWM_FULL));
        HoverCheck { name: name.to_string(), pwm, thrust, thrust_to_weight: thrust / weight }
    };
    let r = &problem.report;
    let poly = |c: &[f64], t: f64| c.iter().rev().fold(0.0, |acc, ci| acc * t + ci);
    let mut hover = vec![
        judge("report regression, u = T", r.regression.pwm(weight)),
        judge("report hover-anchored, u = T", r.hover_anchored.pwm(weight)),
        judge("report hover-anchored, u = T - m g", r.hover_anchored.pwm(0.0)),
        judge("fitted linear", poly(&linear.coefficients, weight)),
        judge("fitted quadratic", poly(&quadratic.coefficients, weight)),
    ];
    if let Some(pwm) = f.pwm_for(weight) {
        hover.push(judge("Bitcraze map, inverted", pwm));
    }
    let implied_weight = (r.anchor_pwm - r.hover_anchored.c1) / r.anchor_constant;
    let h = 1e-3;
    let hover_pwm = f.pwm_for(weight).unwrap_or(f64::NAN);
    let slope = 2.0 * h / (f.thrust(hover_pwm + h) - f.thrust(hover_pwm - h));
    Ok(ThrustPwmStudy {
        problem: problem.clone(),
        samples: samples.clone(),
        log_duration: samples.time.last().unwrap_or(&0.0) - samples.time.first().unwrap_or(&0.0),
        linear,
        quadratic,
        firmware_form,
        hover_thrust: weight,
        hover,
        implied_weight,
        implied_mass: implied_weight / g,
        firmware_mass_at_anchor: f.thrust(r.hover_anchored.c0) / g,
        simulated_pwm: r.simulated_thrust.map(|t| r.regression.pwm(t)),
        firmware_slope_at_hover: slope,
        firmware_full_thrust: f.full_thrust(),
    })
}
// ANCHOR_END: thrust_pwm

fn write_fit(f: &mut fmt::Formatter<'_>, names: &[&str], fit: &LeastSquares, decimals: usize) -> fmt::Result {
    // zip: a student's replacement may return fewer coefficients than names; print what there is.
    for ((name, c), h) in names.iter().zip(&fit.coefficients).zip(&fit.half_widths) {
        writeln!(f, "  {name:<3} = {:>14} ± {}", fixed(*c, decimals), fixed(*h, decimals))?;
    }
    writeln!(
        f,
        "  residuals: rms {}, largest {}, R² = {}",
        fixed(fit.rms_residual, decimals),
        fixed(fit.max_residual, decimals),
        fixed(fit.r_squared, 6)
    )
}

impl fmt::Display for ThrustPwmStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        let s = &self.samples;
        writeln!(f, "Thrust to PWM (report §7.2)")?;
        writeln!(f, "log: {} samples over {} s", s.time.len(), fixed(self.log_duration, 2))?;
        writeln!(f, "source: {}", p.log.source)?;
        writeln!(
            f,
            "thrust T = m g a_z with m = {} kg, g = {} m/s²; hover thrust m g = {} N",
            fixed(p.vehicle.mass, 4),
            fixed(p.vehicle.gravity, 2),
            fixed(self.hover_thrust, 6)
        )?;
        writeln!(f)?;
        let l = &self.linear;
        writeln!(
            f,
            "Least-squares fits, {} % confidence intervals (Student t = {} on {} degrees of freedom):",
            fixed(100.0 * CONFIDENCE, 0),
            fixed(l.t_quantile, 4),
            l.dof
        )?;
        writeln!(f, "linear:    PWM = c0 + c1 T")?;
        write_fit(f, &["c0", "c1"], l, 1)?;
        writeln!(
            f,
            "quadratic: PWM = c0 + c1 T + c2 T²  (t = {} on {} degrees of freedom)",
            fixed(self.quadratic.t_quantile, 4),
            self.quadratic.dof
        )?;
        write_fit(f, &["c0", "c1", "c2"], &self.quadratic, 1)?;
        writeln!(
            f,
            "firmware form, per rotor: T/{} = a p² + b p, p = PWM/65535 (residuals in N)",
            p.firmware.rotors
        )?;
        write_fit(f, &["a", "b"], &self.firmware_form, 6)?;
        writeln!(f, "  Bitcraze's map: a = {}, b = {}", fixed(p.firmware.a, 9), fixed(p.firmware.b, 9))?;
        writeln!(f)?;
        writeln!(
            f,
            "Each mapping at hover (T = m g = {} N), judged by Bitcraze's map:",
            fixed(self.hover_thrust, 6)
        )?;
        writeln!(f, "mapping                              PWM at hover   thrust [N]   thrust / weight")?;
        for h in &self.hover {
            writeln!(
                f,
                "{:<36} {:>12} {:>12} {:>17}",
                h.name,
                fixed(h.pwm, 0),
                fixed(h.thrust, 4),
                fixed(h.thrust_to_weight, 3)
            )?;
        }
        writeln!(f)?;
        let r = &p.report;
        writeln!(
            f,
            "(10a) c1 = {} - m g C with C = {}, c1 = {}: m g = {} N, m = {} g",
            fixed(r.anchor_pwm, 0),
            fixed(r.anchor_constant, 0),
            fixed(r.hover_anchored.c1, 0),
            fixed(self.implied_weight, 6),
            fixed(1000.0 * self.implied_mass, 2)
        )?;
        writeln!(
            f,
            "Bitcraze's map at PWM {} holds up m = {} g",
            fixed(r.hover_anchored.c0, 0),
            fixed(1000.0 * self.firmware_mass_at_anchor, 2)
        )?;
        writeln!(
            f,
            "Bitcraze's map near hover: {} PWM per N (the regression's c1: {})",
            fixed(self.firmware_slope_at_hover, 0),
            fixed(r.regression.c1, 0)
        )?;
        writeln!(
            f,
            "the regression at the report's simulated thrust {}..{} N: PWM {}..{} (the firmware caps at 60000; full PWM is {} N)",
            fixed(r.simulated_thrust[0], 1),
            fixed(r.simulated_thrust[1], 1),
            fixed(self.simulated_pwm[0], 0),
            fixed(self.simulated_pwm[1], 0),
            fixed(self.firmware_full_thrust, 4)
        )
    }
}
