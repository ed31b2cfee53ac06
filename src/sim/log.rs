//! A run's log: one row per logged instant, one named column per channel (states, inputs,
//! references, errors), so a chapter asks for `"z"` or `"error z"` instead of an index.

use serde::Serialize;

/// Samples of named channels at increasing times.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Log {
    /// Channel names, in column order.
    pub channels: Vec<String>,
    /// The times of the rows [s].
    pub times: Vec<f64>,
    /// Row-major values: `values[row * channels.len() + column]`.
    values: Vec<f64>,
}

impl Log {
    /// An empty log with these channels, in column order.
    pub fn new(channels: Vec<String>) -> Self {
        Self { channels, times: Vec::new(), values: Vec::new() }
    }

    /// Appends one row; `row` has one value per channel.
    pub fn push(&mut self, t: f64, row: impl IntoIterator<Item = f64>) {
        let before = self.values.len();
        self.values.extend(row);
        debug_assert_eq!(self.values.len() - before, self.channels.len(), "one value per channel");
        self.times.push(t);
    }

    /// Room for `rows` rows without reallocating while a run logs.
    pub fn reserve(&mut self, rows: usize) {
        self.times.reserve(rows);
        self.values.reserve(rows * self.channels.len());
    }

    /// The number of rows (logged instants).
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// `true` when nothing has been logged yet.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The column of a channel, if the log has it.
    pub fn index(&self, channel: &str) -> Option<usize> {
        self.channels.iter().position(|c| c == channel)
    }

    /// One channel's values over the run; `None` for a name the log does not have.
    pub fn channel(&self, channel: &str) -> Option<Vec<f64>> {
        let j = self.index(channel)?;
        let width = self.channels.len();
        Some(self.values.chunks_exact(width).map(|row| row[j]).collect())
    }

    /// One row's values, in channel order.
    pub fn row(&self, i: usize) -> &[f64] {
        let width = self.channels.len();
        &self.values[i * width..(i + 1) * width]
    }

    /// (t, value) pairs of one channel: what a time-series figure draws.
    pub fn series(&self, channel: &str) -> Option<Vec<(f64, f64)>> {
        Some(self.times.iter().copied().zip(self.channel(channel)?).collect())
    }
}
