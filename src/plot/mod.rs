//! SVG figures for the book, drawn with plotters' SVG backend (no system fonts, byte-identical
//! output run to run). The shared pieces: the palette, the error type, and the chart
//! primitives every chapter composes (quantities over time, x–y, log–log); a chapter's own
//! file (`model`, `search`) only composes them and its maps.

pub mod control;
pub mod explorer;
pub mod hardware;
mod loglog;
pub mod model;
pub mod search;
pub mod simulation;
mod time_series;
pub mod trajectory;
mod xy;

pub use loglog::{LogPanel, draw_loglog};
pub use time_series::{Panel, Series, TimeSeriesFigure};
pub use xy::{LegendAt, XyFigure};

use std::fmt;
use std::path::{Path, PathBuf};

use plotters::style::RGBColor;

/// Colour-blind-safe palette (Okabe–Ito), in the order series are given.
pub const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// A file-name form of a run's name, for the figure of each run: "rotors 1 and 3" →
/// "rotors_1_and_3" (the Modelling and Control chapters name their per-run figures this way).
pub fn slug(name: &str) -> String {
    let s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    s.split('_').filter(|p| !p.is_empty()).collect::<Vec<_>>().join("_")
}

/// The `i`-th colour of the palette, wrapping around.
pub fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A figure could not be written.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotError {
    /// The figure's path.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write the figure {}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for PlotError {}

impl PlotError {
    /// An error for the figure at `path`.
    pub fn new(path: &Path, message: impl fmt::Display) -> Self {
        Self { path: path.to_path_buf(), message: message.to_string() }
    }
}

/// Creates the folder a figure goes into.
pub fn ensure_parent(path: &Path) -> Result<(), PlotError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|e| PlotError::new(path, e))
        }
        _ => Ok(()),
    }
}

/// The most points one curve of a figure draws: far more than a figure's width in pixels, so no
/// drawn figure changes, while a run of 100 000 samples no longer writes an SVG of megabytes
/// (issue 30, class 2: attitude_step with a 1000 s horizon wrote 9.5 MB).
pub const MAX_CURVE_POINTS: usize = 5000;

/// A time series thinned to at most [`MAX_CURVE_POINTS`]: cut into equal runs of samples, each
/// run keeps its lowest and its highest point, in time order, so spikes and the envelope stay.
/// A series that fits is returned whole.
pub fn thin_time_series(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= MAX_CURVE_POINTS {
        return points.to_vec();
    }
    let run = points.len().div_ceil(MAX_CURVE_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_CURVE_POINTS + 2);
    for chunk in points.chunks(run) {
        let lowest =
            chunk.iter().enumerate().min_by(|a, b| a.1.1.total_cmp(&b.1.1)).map(|(i, _)| i).unwrap_or(0);
        let highest =
            chunk.iter().enumerate().max_by(|a, b| a.1.1.total_cmp(&b.1.1)).map(|(i, _)| i).unwrap_or(0);
        let (first, second) = (lowest.min(highest), lowest.max(highest));
        out.push(chunk[first]);
        if second != first {
            out.push(chunk[second]);
        }
    }
    out
}

/// A path in the plane thinned to at most [`MAX_CURVE_POINTS`] by keeping every k-th point, and
/// the last; a path that fits is returned whole.
pub fn thin_path(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= MAX_CURVE_POINTS {
        return points.to_vec();
    }
    let step = points.len().div_ceil(MAX_CURVE_POINTS - 1);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(step).copied().collect();
    if let Some(&last) = points.last() {
        out.push(last);
    }
    out
}

/// Lower and upper bound of some values with a little margin, never an empty range.
pub fn padded_range(values: impl IntoIterator<Item = f64>, margin: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    // A span that overflows (values near ±f64::MAX) gets no padding: `drawable_range` refuses it.
    let pad = if !span.is_finite() {
        0.0
    } else if span > 1e-12 {
        span * margin
    } else {
        lo.abs().max(1.0) * 0.1
    };
    (lo - pad, hi + pad)
}

/// The largest magnitude an axis may reach. Beyond it the tick computation of plotters
/// overflows (on an infinite range it never ends), and no figure of the workbook needs it.
pub const MAX_AXIS_MAGNITUDE: f64 = 1e100;

/// Checks an axis range before any chart is drawn on it: both ends finite and within
/// [`MAX_AXIS_MAGNITUDE`], the lower below the upper, and a span not lost in rounding. Every
/// chart primitive calls it, so no input can make plotting loop or draw an empty chart.
pub fn drawable_range(path: &Path, axis: &str, (lo, hi): (f64, f64)) -> Result<(f64, f64), PlotError> {
    let largest = lo.abs().max(hi.abs());
    let ok = lo.is_finite()
        && hi.is_finite()
        && largest <= MAX_AXIS_MAGNITUDE
        && lo < hi
        && (hi - lo) > largest * 1e-12;
    if ok {
        Ok((lo, hi))
    } else {
        Err(PlotError::new(
            path,
            format!(
                "the {axis} axis would run from {lo:e} to {hi:e}; expected finite values within ±{MAX_AXIS_MAGNITUDE:e} \
                 that differ (check the input for huge values)"
            ),
        ))
    }
}

/// A tick label for an axis spanning `lo..hi`: enough decimals to tell ten ticks apart, and no
/// `-0.0` (plotters' default prints tiny negatives that way).
pub fn tick_label(value: f64, lo: f64, hi: f64) -> String {
    let step = ((hi - lo).abs() / 10.0).max(1e-12);
    let decimals = (-step.log10().floor()).clamp(0.0, 9.0) as usize;
    crate::fixed::fixed(value, decimals).to_string()
}

#[cfg(test)]
mod thinning_tests {
    use super::*;

    #[test]
    fn a_long_series_is_thinned_to_its_envelope_and_a_short_one_kept() {
        let short: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, (i % 7) as f64)).collect();
        assert_eq!(thin_time_series(&short), short);
        assert_eq!(thin_path(&short), short);
        let mut long: Vec<(f64, f64)> = (0..100_000).map(|i| (i as f64, 0.0)).collect();
        long[54_321].1 = 9.0; // one spike
        long[77_777].1 = -3.0;
        let thin = thin_time_series(&long);
        assert!(thin.len() <= MAX_CURVE_POINTS, "{}", thin.len());
        assert!(thin.contains(&(54_321.0, 9.0)) && thin.contains(&(77_777.0, -3.0)), "the spikes are kept");
        assert!(thin.windows(2).all(|w| w[0].0 < w[1].0), "in time order");
        let path = thin_path(&long);
        assert!(path.len() <= MAX_CURVE_POINTS && path.last() == long.last(), "{}", path.len());
    }
}
