//! The tuning exercise of §3.1 and §3.3: the automated Ziegler–Nichols search on each loop the
//! data file names, the gains both rules give from what it finds, those gains flown, and the
//! report's own K_c and T_c (text and driver listing) put through both rules and flown too.
//! Everything comes from `examples/data/ziegler_nichols.toml`.

use std::fmt;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::attitude::AttitudeSettings;
use super::flight::ModelKind;
use super::metrics::step_metrics;
use super::metrics_table::{ChannelMetrics, METRICS_HEADER, write_metrics_row, write_outcome};
use super::pid::PidGains;
use super::spec::{LoopSpec, PidSpec, attitude_settings, resolvable_step};
use super::ziegler_nichols::{
    LoopUnderTest, TunedLoop, UltimateGain, classic_rule, fly_with, report_rule, ultimate_gain,
};
use crate::data::{DataError, DataFile, check_names, require_finite};
use crate::fixed::fixed;
use crate::model::Vehicle;
use crate::sim::{ClosedLoopRun, SimulationError};

/// One search as the data file gives it.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpec {
    /// The search's name, as the tables and figures show it.
    pub name: String,
    /// The loop tuned (data file key `loop`): "roll", "altitude" or "x".
    #[serde(rename = "loop")]
    pub tuned: TunedLoop,
    /// The step: degrees for roll, metres otherwise.
    pub step: f64,
    /// The lowest K_p of the search range.
    pub lowest_gain: f64,
    /// The highest K_p of the search range.
    pub highest_gain: f64,
    /// [s] of each run of this search (several periods of the slowest oscillation).
    pub horizon: f64,
}

/// K_c and T_c as the report states them, and the gains it derived (quotes).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReportedTuning {
    /// Where in the report these values are stated.
    pub source: String,
    /// The loop tuned (data file key `loop`).
    #[serde(rename = "loop")]
    pub tuned: TunedLoop,
    /// The step: degrees for roll, metres otherwise.
    pub step: f64,
    /// [s] of each run.
    pub horizon: f64,
    /// K_c, the report's ultimate gain.
    pub ultimate_gain: f64,
    /// T_c, the report's ultimate period [s].
    pub ultimate_period: f64,
    /// K_p, K_i, K_d as the report gives them.
    pub stated: [f64; 3],
}

/// `examples/data/ziegler_nichols.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TuningProblem {
    /// Horizon here is a default; each search and report entry sets its own.
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
    /// The roll, pitch and yaw PIDs the untuned loops keep.
    pub attitude: PidSpec,
    /// The altitude PID, kept unless altitude is the loop tuned.
    pub altitude: PidSpec,
    /// The searches for K_u, one per `[[search]]` table.
    pub search: Vec<SearchSpec>,
    /// The report's K_c and T_c to check, one per `[[report]]` table (may be empty).
    #[serde(default)]
    pub report: Vec<ReportedTuning>,
}

impl TuningProblem {
    /// The bundled `examples/data/ziegler_nichols.toml`, read and checked.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("ziegler_nichols.toml"))
    }

    /// Reads and checks a tuning file; `Err` names the file and line of the first bad value.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let problem: Self = file.parse()?;
        problem.check(&file)?;
        Ok(problem)
    }

    fn check(&self, file: &DataFile) -> Result<(), DataError> {
        self.flight.check(file)?;
        self.attitude.check(file, "attitude")?;
        self.altitude.check(file, "altitude")?;
        if self.search.is_empty() {
            return Err(file.error("search", "expected at least one [[search]]"));
        }
        check_names(file, "search", self.search.iter().map(|s| s.name.as_str()))?;
        let positive = |field: &str, value: f64, what: &str| -> Result<(), DataError> {
            require_finite(file, field, value)?;
            if value > 0.0 {
                Ok(())
            } else {
                Err(file.error(field, format!("expected {what} greater than 0, found {value}")))
            }
        };
        let horizon = |field: &str, value: f64| -> Result<(), DataError> {
            positive(field, value, "a horizon in s")?;
            LoopSpec { horizon: value, ..self.flight }.check(file).map_err(|e| file.error(field, e.message))
        };
        for (i, s) in self.search.iter().enumerate() {
            positive(&format!("search[{i}].step"), s.step, "a step size")?;
            resolvable_step(
                file,
                &format!("search[{i}].step"),
                s.step,
                "in the step's unit (° for roll, m else)",
            )?;
            positive(&format!("search[{i}].lowest_gain"), s.lowest_gain, "a gain")?;
            positive(&format!("search[{i}].highest_gain"), s.highest_gain, "a gain")?;
            if s.highest_gain <= s.lowest_gain {
                return Err(file.error(
                    &format!("search[{i}].highest_gain"),
                    format!(
                        "expected a gain above lowest_gain = {}, found {}",
                        s.lowest_gain, s.highest_gain
                    ),
                ));
            }
            horizon(&format!("search[{i}].horizon"), s.horizon)?;
        }
        if self.report.len() > crate::data::MAX_RUNS {
            return Err(
                file.error("report", format!("expected at most {} [[report]] tables", crate::data::MAX_RUNS))
            );
        }
        for (i, r) in self.report.iter().enumerate() {
            positive(&format!("report[{i}].step"), r.step, "a step size")?;
            resolvable_step(
                file,
                &format!("report[{i}].step"),
                r.step,
                "in the step's unit (° for roll, m else)",
            )?;
            positive(&format!("report[{i}].ultimate_gain"), r.ultimate_gain, "a gain")?;
            positive(&format!("report[{i}].ultimate_period"), r.ultimate_period, "a period in s")?;
            horizon(&format!("report[{i}].horizon"), r.horizon)?;
            for (j, &g) in r.stated.iter().enumerate() {
                require_finite(file, &format!("report[{i}].stated[{j}]"), g)?;
            }
        }
        Ok(())
    }

    /// The loops not under test, as the file gives them.
    pub fn attitude_settings(&self) -> AttitudeSettings {
        attitude_settings(&self.attitude, &self.altitude)
    }

    fn loop_under_test(&self, tuned: TunedLoop, step: f64, horizon: f64) -> LoopUnderTest {
        let step = if tuned == TunedLoop::Roll { step.to_radians() } else { step };
        LoopUnderTest {
            tuned,
            step,
            attitude: self.attitude_settings(),
            settings: LoopSpec { horizon, ..self.flight }.settings(),
        }
    }
}

/// A gain set flown on its loop's step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleFlight {
    /// Which gains: "classic", "report's" or "as stated".
    pub rule: &'static str,
    /// The gains flown.
    pub gains: PidGains,
    /// The run on the loop's step (serialised as its [`RunSummary`](crate::sim::RunSummary)).
    #[serde(serialize_with = "crate::sim::summarised")]
    pub run: ClosedLoopRun,
    /// The tuned channel's step metrics.
    pub metrics: ChannelMetrics,
}

fn fly_rule(
    vehicle: &Vehicle,
    test: &LoopUnderTest,
    rule: &'static str,
    gains: PidGains,
) -> Result<RuleFlight, SimulationError> {
    let run = fly_with(vehicle, test, gains)?;
    let channel = test.tuned.channel();
    let values = run.log.channel(channel).unwrap_or_default();
    let metrics = ChannelMetrics {
        channel: channel.to_string(),
        reference: test.step,
        metrics: step_metrics(&run.log.times, &values, test.step).ok(),
    };
    Ok(RuleFlight { rule, gains, run, metrics })
}

/// One search and, when it found K_u, both rules' gains flown.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchResult {
    /// The search as the data file gave it.
    pub spec: SearchSpec,
    /// K_u and T_u, or why the range holds none.
    pub found: UltimateGain,
    /// Both rules' gains flown (empty when no K_u was found).
    pub flights: Vec<RuleFlight>,
}

/// The report's K_c and T_c through both rules, flown.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportCheck {
    /// The report's values as the data file gave them.
    pub reported: ReportedTuning,
    /// The report's stated gains and both rules' gains from K_c, T_c, flown.
    pub flights: Vec<RuleFlight>,
    /// The report's own rule applied to K_c, T_c (shown beside the stated gains, not flown).
    pub report_rule: PidGains,
    /// For the roll loop: the period 2π/√K_c of φ̈ = K_c (φ* − φ), the standing wave of a
    /// double integrator under P control [s]; `None` for the other loops.
    pub period_on_paper: Option<f64>,
}

/// The whole tuning exercise.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuningStudy {
    /// The vehicle's name.
    pub vehicle: String,
    /// The data the study ran.
    pub problem: TuningProblem,
    /// One result per search.
    pub searches: Vec<SearchResult>,
    /// One check per report entry.
    pub report: Vec<ReportCheck>,
}

// ANCHOR: ziegler_nichols_tuning
/// §3.1 and §3.3: every search of `problem` on the linear model of `vehicle`, each rule's gains
/// from what it found flown on the same step, and the report's stated values checked the same way.
pub fn ziegler_nichols_tuning(
    vehicle: &Vehicle,
    problem: &TuningProblem,
) -> Result<TuningStudy, SimulationError> {
    let mut searches = Vec::new();
    for spec in &problem.search {
        let test = problem.loop_under_test(spec.tuned, spec.step, spec.horizon);
        let found = ultimate_gain(vehicle, &test, spec.lowest_gain, spec.highest_gain)?;
        let mut flights = Vec::new();
        if let UltimateGain::Found { gain, period, .. } = found {
            flights.push(fly_rule(vehicle, &test, "classic", classic_rule(gain, period))?);
            flights.push(fly_rule(vehicle, &test, "report's", report_rule(gain, period))?);
        }
        searches.push(SearchResult { spec: spec.clone(), found, flights });
    }
    let mut report = Vec::new();
    for reported in &problem.report {
        let test = problem.loop_under_test(reported.tuned, reported.step, reported.horizon);
        let (kc, tc) = (reported.ultimate_gain, reported.ultimate_period);
        let [kp, ki, kd] = reported.stated;
        let flights = vec![
            fly_rule(vehicle, &test, "as stated", PidGains::new(kp, ki, kd))?,
            fly_rule(vehicle, &test, "classic", classic_rule(kc, tc))?,
        ];
        // The roll loop under P control alone is φ̈ = K_p (φ* − φ): a standing wave at
        // ω = √K_p for every gain, so a K_c fixes its period.
        let period_on_paper =
            (reported.tuned == TunedLoop::Roll).then(|| 2.0 * std::f64::consts::PI / kc.sqrt());
        report.push(ReportCheck {
            reported: reported.clone(),
            flights,
            report_rule: report_rule(kc, tc),
            period_on_paper,
        });
    }
    Ok(TuningStudy { vehicle: vehicle.name.clone(), problem: problem.clone(), searches, report })
}
// ANCHOR_END: ziegler_nichols_tuning

fn gains_row(f: &mut fmt::Formatter<'_>, label: &str, rule: &str, g: &PidGains) -> fmt::Result {
    writeln!(f, "{label:<22} {rule:<10} {:>10} {:>10} {:>10}", fixed(g.kp, 5), fixed(g.ki, 5), fixed(g.kd, 5))
}

impl fmt::Display for TuningStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        writeln!(f, "Ziegler–Nichols, automated (report §3.1, §3.3)")?;
        writeln!(f, "vehicle: {}, linear model at hover", self.vehicle)?;
        writeln!(
            f,
            "the loop under test P only (K_i = K_d = 0); the others: angles {}, altitude {}",
            p.attitude, p.altitude
        )?;
        writeln!(
            f,
            "controller every {} s, {} bisection steps on log K_p",
            fixed(p.flight.control_period, 3),
            super::ziegler_nichols::BISECTION_STEPS
        )?;
        writeln!(f)?;
        writeln!(f, "search         loop  K_p range             result")?;
        for s in &self.searches {
            let range = format!("{} … {}", s.spec.lowest_gain, s.spec.highest_gain);
            let result = match &s.found {
                UltimateGain::Found { gain, period, .. } => {
                    format!("K_u = {}, T_u = {} s", fixed(*gain, 5), fixed(*period, 2))
                }
                UltimateGain::GrowsAtEveryGain { lowest, oscillation } => match oscillation {
                    Some(o) => format!(
                        "no K_u: grows already at K_p = {lowest} (×{} per cycle of {} s)",
                        fixed(o.ratio_per_cycle, 4),
                        fixed(o.period, 2)
                    ),
                    None => format!("no K_u: unstable already at K_p = {lowest}"),
                },
                UltimateGain::DecaysAtEveryGain { highest, .. } => {
                    format!("no K_u: still decays at K_p = {highest}")
                }
                UltimateGain::HorizonTooShort { gain, period, horizon } => match period {
                    Some(t) => format!(
                        "not resolved: near K_p = {}, {} s holds only {} periods of {} s; lengthen the horizon to {} periods",
                        crate::data::shown(*gain),
                        crate::data::shown(*horizon),
                        fixed(horizon / t, 1),
                        fixed(*t, 2),
                        super::ziegler_nichols::MIN_PERIODS
                    ),
                    None => format!(
                        "not resolved: near K_p = {}, no period could be measured in {} s; lengthen the horizon",
                        crate::data::shown(*gain),
                        crate::data::shown(*horizon)
                    ),
                },
            };
            writeln!(f, "{:<14} {:<5} {range:<21} {result}", s.spec.name, s.spec.tuned.channel())?;
        }
        writeln!(f)?;
        writeln!(f, "Gains from K_u and T_u, and from the report's K_c and T_c:")?;
        writeln!(f, "from                   rule              K_p        K_i        K_d")?;
        for s in &self.searches {
            for fl in &s.flights {
                gains_row(f, &format!("search: {}", s.spec.name), fl.rule, &fl.gains)?;
            }
        }
        for r in &self.report {
            let label = format!(
                "{} (K_c {}, T_c {})",
                r.reported.source, r.reported.ultimate_gain, r.reported.ultimate_period
            );
            writeln!(f, "{label}")?;
            for fl in &r.flights {
                gains_row(f, "", fl.rule, &fl.gains)?;
            }
            gains_row(f, "", "report's", &r.report_rule)?;
            if let Some(period) = r.period_on_paper {
                writeln!(
                    f,
                    "{:<22} on paper, φ̈ = K_c (φ* − φ) oscillates with period 2π/√K_c = {} s",
                    "",
                    fixed(period, 3)
                )?;
            }
        }
        writeln!(f)?;
        writeln!(f, "Each gain set flown on its loop's step (linear model):")?;
        writeln!(f, "{METRICS_HEADER}")?;
        let mut outcomes = Vec::new();
        for s in &self.searches {
            for fl in &s.flights {
                let label = format!("{} {}", s.spec.name, fl.rule);
                write_metrics_row(f, &label, ModelKind::Linear, &fl.metrics)?;
                outcomes.push((label, &fl.run));
            }
        }
        for r in &self.report {
            for fl in &r.flights {
                let label = format!("{} {}", r.reported.source, fl.rule);
                write_metrics_row(f, &label, ModelKind::Linear, &fl.metrics)?;
                outcomes.push((label, &fl.run));
            }
        }
        for (label, run) in outcomes {
            write_outcome(f, &label, ModelKind::Linear, run)?;
        }
        Ok(())
    }
}
