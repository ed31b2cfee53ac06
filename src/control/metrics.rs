//! Step-response metrics, with the definitions the Control chapter states. For a step of a
//! tracked quantity y from y0 to the reference r (size Δ = r − y0), on the logged samples:
//!
//! - rise time: from the first sample at 10 % of Δ to the first at 90 % (none if never 90 %);
//! - peak: the sample furthest in the step's direction, and its time;
//! - overshoot: how far the peak passes r, in % of |Δ| (0 when it never passes r);
//! - settling time: the first sample after which y stays within 2 % of |Δ| around r (none if
//!   the last sample is outside the band: the response never settles in the run);
//! - steady-state error: r − y at the last sample.
//!
//! Times are from the step (the first sample is t = 0). python-control's `step_info` uses the
//! same definitions with `yfinal = r`; the cross-check compares the two.

use serde::Serialize;

/// Fraction of |Δ| a settled response stays within.
pub const SETTLING_BAND: f64 = 0.02;

// ANCHOR: step_metrics_type
/// The metrics of one step response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepMetrics {
    /// [s]; `None`: never reached 90 % of the step.
    pub rise_time: Option<f64>,
    /// [%] of |Δ|.
    pub overshoot: f64,
    /// The response's extreme in the step's direction, and when.
    pub peak: f64,
    /// When the peak occurs [s].
    pub peak_time: f64,
    /// [s]; `None`: still outside the 2 % band at the end of the run.
    pub settling_time: Option<f64>,
    /// r − y at the end of the run.
    pub steady_state_error: f64,
}
// ANCHOR_END: step_metrics_type

/// Why no metrics could be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricsError {
    /// Fewer than two samples, or times and values of different lengths.
    TooFewSamples,
    /// The step has no size (r = y0): there is nothing to rise to.
    NoStep,
    /// A sample is NaN or infinite.
    NotFinite {
        /// The index of the first sample that is not finite.
        index: usize,
    },
}

impl std::fmt::Display for MetricsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::TooFewSamples => {
                write!(f, "a step response needs at least two samples (and one time per sample)")
            }
            Self::NoStep => write!(f, "the reference equals the initial value: there is no step to measure"),
            Self::NotFinite { index } => write!(f, "sample {index} of the response is not finite"),
        }
    }
}

impl std::error::Error for MetricsError {}

// ANCHOR: step_metrics
/// The metrics of the response `values` (at `times` [s], starting at the step) towards `reference`.
///
/// **Task** `step_metrics` (`scripts/task.sh start step_metrics`). With the step Δ = r − y₀ and
/// the progress p = (y − y₀)/Δ (0 at the start, 1 at r, for steps up and down alike), return
/// - `rise_time`: from the first sample with p ≥ 0.1 to the first with p ≥ 0.9 (`None`: never 0.9);
/// - `peak`, `peak_time`: the value y and the time (from `times[0]`) of the first sample of largest p;
/// - `overshoot` [%]: 100 (p_peak − 1), and 0 when the peak never passes r;
/// - `settling_time`: from `times[0]` to the first sample after which |p − 1| ≤ [`SETTLING_BAND`]
///   holds to the end (0 when it always holds, `None` when the last sample is outside);
/// - `steady_state_error`: r − y at the last sample.
///
/// Errors: fewer than two samples, or times and values of different lengths: `TooFewSamples`; a
/// time or value that is NaN or infinite: `NotFinite` with its sample's index; r = y₀: `NoStep`.
/// Checked by `tests/tasks/control.rs` and the attitude and position steps' pinned answers.
pub fn step_metrics(times: &[f64], values: &[f64], reference: f64) -> Result<StepMetrics, MetricsError> {
    if times.len() < 2 || times.len() != values.len() {
        return Err(MetricsError::TooFewSamples);
    }
    if let Some(index) = values.iter().chain(times).position(|v| !v.is_finite()) {
        return Err(MetricsError::NotFinite { index: index % values.len() });
    }
    let start = values[0];
    let step = reference - start;
    if step == 0.0 {
        return Err(MetricsError::NoStep);
    }
    let t0 = times[0];
    // Progress towards the reference: 0 at the start, 1 at the reference, whatever the sign.
    let progress: Vec<f64> = values.iter().map(|y| (y - start) / step).collect();
    let first_at = |level: f64| progress.iter().position(|&p| p >= level);
    let rise_time = match (first_at(0.1), first_at(0.9)) {
        (Some(i), Some(j)) => Some(times[j] - times[i]),
        _ => None,
    };
    let (peak_index, peak_progress) = progress
        .iter()
        .copied()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, p)| if p > best.1 { (i, p) } else { best });
    let last_outside = progress.iter().rposition(|p| (p - 1.0).abs() > SETTLING_BAND);
    let settling_time = match last_outside {
        None => Some(0.0),
        Some(i) if i + 1 < times.len() => Some(times[i + 1] - t0),
        Some(_) => None,
    };
    Ok(StepMetrics {
        rise_time,
        overshoot: (100.0 * (peak_progress - 1.0)).max(0.0),
        peak: values[peak_index],
        peak_time: times[peak_index] - t0,
        settling_time,
        steady_state_error: reference - values[values.len() - 1],
    })
}
// ANCHOR_END: step_metrics

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_response_has_the_textbook_metrics() {
        // y = 1 − e^(−t): rise ln 9 ≈ 2.197 s, settles at ln 50 ≈ 3.912 s, no overshoot.
        let times: Vec<f64> = (0..=10_000).map(|i| i as f64 * 0.001).collect();
        let values: Vec<f64> = times.iter().map(|t| 1.0 - (-t).exp()).collect();
        let m = step_metrics(&times, &values, 1.0).unwrap();
        assert!((m.rise_time.unwrap() - 9f64.ln()).abs() < 2e-3);
        assert!((m.settling_time.unwrap() - 50f64.ln()).abs() < 2e-3);
        assert_eq!(m.overshoot, 0.0);
        assert!((m.steady_state_error - (-10f64).exp()).abs() < 1e-12);
    }

    #[test]
    fn a_downward_step_overshoots_downward() {
        let times = [0.0, 1.0, 2.0, 3.0, 4.0];
        let values = [1.0, 0.5, -0.2, 0.01, 0.0];
        let m = step_metrics(&times, &values, 0.0).unwrap();
        assert!((m.overshoot - 20.0).abs() < 1e-12);
        assert_eq!((m.peak, m.peak_time), (-0.2, 2.0));
        assert_eq!(m.settling_time, Some(3.0));
        assert_eq!(m.rise_time, Some(1.0));
    }

    #[test]
    fn a_response_that_never_settles_says_so() {
        let times = [0.0, 1.0, 2.0];
        let m = step_metrics(&times, &[0.0, 0.5, 0.8], 1.0).unwrap();
        assert_eq!((m.rise_time, m.settling_time), (None, None));
        assert_eq!(step_metrics(&times, &[0.0, 1.0, 2.0], 0.0), Err(MetricsError::NoStep));
        assert_eq!(
            step_metrics(&times, &[0.0, f64::NAN, 2.0], 1.0),
            Err(MetricsError::NotFinite { index: 1 })
        );
    }
}
