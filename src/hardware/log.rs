//! Flight logs inside data files: a `columns` list naming each column and `rows` of numbers,
//! checked with the line of the first bad row (a missing column, a short row, time that does
//! not increase), so a log exported from a real flight fails with a message a person can act on.

use serde::{Deserialize, Serialize};

use crate::data::{DataError, DataFile, require_finite};

/// The most rows a log may hold (an hour at 25 Hz): far beyond any exercise.
pub const MAX_ROWS: usize = 100_000;

/// `[log]`: where the samples came from, what the columns are, and the samples.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LogTable {
    /// Where the samples came from, as the page states it (e.g. "SYNTHETIC: …").
    pub source: String,
    /// The name of each column, in row order.
    pub columns: Vec<String>,
    /// The samples, one row per instant.
    pub rows: Vec<Vec<f64>>,
}

impl LogTable {
    /// The columns named in `wanted`, in that order, after checking every row: the names are
    /// present, each row has one number per column, every number is usable, and `time` (when
    /// asked for) increases strictly. `table` is the log's dotted path in the file.
    pub fn columns(
        &self,
        file: &DataFile,
        table: &str,
        wanted: &[&str],
        min_rows: usize,
    ) -> Result<Vec<Vec<f64>>, DataError> {
        let mut index = Vec::new();
        for name in wanted {
            match self.columns.iter().position(|c| c == name) {
                Some(i) => index.push(i),
                None => {
                    return Err(file.error(
                        &format!("{table}.columns"),
                        format!(
                            "expected a column named `{name}` (columns needed: {}), found {:?}",
                            wanted.join(", "),
                            self.columns
                        ),
                    ));
                }
            }
        }
        if self.rows.len() < min_rows || self.rows.len() > MAX_ROWS {
            return Err(file.error(
                &format!("{table}.rows"),
                format!("expected from {min_rows} to {MAX_ROWS} rows, found {}", self.rows.len()),
            ));
        }
        let mut out = vec![Vec::with_capacity(self.rows.len()); wanted.len()];
        for (r, row) in self.rows.iter().enumerate() {
            let field = format!("{table}.rows[{r}]");
            if row.len() != self.columns.len() {
                return Err(file.error(
                    &field,
                    format!(
                        "expected {} numbers ({}), found {}",
                        self.columns.len(),
                        self.columns.join(", "),
                        row.len()
                    ),
                ));
            }
            for value in row {
                require_finite(file, &field, *value)?;
            }
            for (k, &i) in index.iter().enumerate() {
                out[k].push(row[i]);
            }
        }
        if let Some(k) = wanted.iter().position(|&w| w == "time") {
            for r in 1..out[k].len() {
                if out[k][r] <= out[k][r - 1] {
                    return Err(file.error(
                        &format!("{table}.rows[{r}]"),
                        format!("expected time to increase, found {} s after {} s", out[k][r], out[k][r - 1]),
                    ));
                }
            }
        }
        Ok(out)
    }
}
