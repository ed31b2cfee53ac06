//! The checks of meaning every reader shares, each naming the file, line and field it refuses:
//! finite numbers within the data files' range, counts within their caps, names used once,
//! lengths and coordinates of a world; and how a number and a text read in a message.

use std::fmt;

use super::{DataError, DataFile};

/// A number as an error message shows it, as a data file writes it: six significant digits at
/// most, plain from 1e-4 to below 1e6, else scientific (`1e300`, not three hundred digits;
/// `1.3e-5`, not `1.3000000000000001e-5` for the sum 3e-6 + 1e-5).
pub fn shown(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let rounded: f64 = format!("{value:.5e}").parse().unwrap_or(value);
    let a = rounded.abs();
    if !(1e-4..1e6).contains(&a) { format!("{rounded:e}") } else { format!("{rounded}") }
}

/// The largest magnitude a number in a data file may have. Nothing the exercises model comes
/// near it (the largest bundled value is about 1e4), while values like 1e300 overflow to inf or
/// NaN inside any formula that squares or sums them.
pub const MAX_DATA_MAGNITUDE: f64 = 1e12;

/// The smallest magnitude a number other than 0 may have. The smallest bundled value is 1e-12 (an
/// integrator tolerance); values like 1e-308 make 1/x overflow (a mass of 1e-308 printed NaN) or
/// ask an integrator for steps it can never take.
pub const MIN_DATA_MAGNITUDE: f64 = 1e-15;

/// The first word of `text` that prints a number that is not finite as Rust formats it (`NaN`,
/// `inf`, `-inf`, `infinity`), words split at anything but letters, digits and `.`: the one rule
/// both for an answer's check (`cli::first_not_finite`) and for the text a data file may hold.
pub fn not_finite_word(text: &str) -> Option<&str> {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '.'))
        .find(|w| matches!(*w, "NaN" | "inf" | "infinity"))
}

/// Reads a usable number or reports where it is not one: the shared check for every float a
/// data file holds. TOML allows `nan` and `inf`, which no exercise can use; huge values (beyond
/// [`MAX_DATA_MAGNITUDE`]) overflow in the computations that follow, and tiny ones (below
/// [`MIN_DATA_MAGNITUDE`], but 0) overflow when divided by.
pub fn require_finite(file: &DataFile, field_path: &str, value: f64) -> Result<f64, DataError> {
    let a = value.abs();
    if value.is_finite() && a <= MAX_DATA_MAGNITUDE && (a == 0.0 || a >= MIN_DATA_MAGNITUDE) {
        Ok(value)
    } else {
        Err(file.error(
            field_path,
            format!(
                "expected a finite number, 0 or of magnitude between {MIN_DATA_MAGNITUDE:e} and {MAX_DATA_MAGNITUDE:e}, found {}",
                shown(value)
            ),
        ))
    }
}

/// Reads a whole number (a count, a degree, a list's length) or reports where it is out of range:
/// the shared check for every integer a data file holds or implies. Each caller gives the range
/// its computation can afford, so a count of 10^9 is refused before it costs memory or time
/// (a min-snap degree of 100000 ran with no end). `what` names the thing counted ("waypoints").
pub fn count<N: Copy + PartialOrd + fmt::Display>(
    file: &DataFile,
    field_path: &str,
    value: N,
    range: std::ops::RangeInclusive<N>,
    what: &str,
) -> Result<N, DataError> {
    if range.contains(&value) {
        Ok(value)
    } else {
        Err(file.error(
            field_path,
            format!("expected {} to {} {what}, found {value}", range.start(), range.end()),
        ))
    }
}

/// The most runs (steps, searches, report entries) a data file may list.
pub const MAX_RUNS: usize = 20;

/// The names of a file's runs (`[[table]]` entries): at most [`MAX_RUNS`], none empty, none used
/// twice (figures and tables are keyed by them, so a second run of a name would overwrite the first).
pub fn check_names<'a>(
    file: &DataFile,
    table: &str,
    names: impl IntoIterator<Item = &'a str>,
) -> Result<(), DataError> {
    let mut seen: Vec<&str> = Vec::new();
    for (i, name) in names.into_iter().enumerate() {
        if i == MAX_RUNS {
            return Err(file
                .error(&format!("{table}[{i}]"), format!("expected at most {MAX_RUNS} [[{table}]] tables")));
        }
        let field = format!("{table}[{i}].name");
        if name.trim().is_empty() {
            return Err(file.error(&field, "expected a name, found an empty one"));
        }
        if seen.contains(&name) {
            return Err(
                file.error(&field, format!("expected a name used once, found '{name}' a second time"))
            );
        }
        seen.push(name);
    }
    Ok(())
}

/// Positions and lengths of a world (waypoints, maps, hoops) stay within this of the origin [m].
pub const MAX_COORDINATE: f64 = 1e4;

/// A length above 0 and at most [`MAX_COORDINATE`] [m].
pub fn positive(file: &DataFile, field: &str, v: f64) -> Result<f64, DataError> {
    require_finite(file, field, v)?;
    if v > 0.0 && v <= MAX_COORDINATE {
        Ok(v)
    } else {
        Err(file.error(field, format!("expected a length above 0 and at most {MAX_COORDINATE} m, found {v}")))
    }
}

/// Every coordinate finite and within ±[`MAX_COORDINATE`] [m].
pub fn coordinates(file: &DataFile, field: &str, points: &[[f64; 3]]) -> Result<(), DataError> {
    for p in points {
        for &v in p {
            require_finite(file, field, v)?;
            if v.abs() > MAX_COORDINATE {
                return Err(
                    file.error(field, format!("expected coordinates within ±{MAX_COORDINATE} m, found {v}"))
                );
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shown_writes_a_number_as_a_file_would() {
        for (x, text) in [
            (6e-6, "6e-6"),
            (3e-6 + 1e-5, "1.3e-5"),
            (1e12, "1e12"),
            (1e6, "1e6"),
            (1e300, "1e300"),
            (100.5, "100.5"),
            (0.001, "0.001"),
            (0.225, "0.225"),
            (-2.5e-15, "-2.5e-15"),
            (123456.7, "123457"),
            (0.0, "0"),
        ] {
            assert_eq!(shown(x), text, "{x:e}");
        }
    }

    /// Issue 30, class 5: a name holding the word NaN was refused as "the answer is not a finite
    /// number" after the run; it is refused where it is read, as text, and a number named
    /// "inflow" or a word like "Infeasible" is no such word.
    #[test]
    fn a_text_holding_a_not_finite_word_is_refused_where_it_is_read() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct Named {
            name: String,
            title: Option<String>,
        }
        let e = DataFile::from_text("n.toml", "name = \"ok\"\ntitle = \"NaN test\"\n")
            .parse::<Named>()
            .unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (Some(2), Some("title")), "{e}");
        assert!(e.message.contains("the word `NaN`"), "{e}");
        for word in ["inf", "infinity"] {
            let text = format!("name = \"to {word} and beyond\"\n");
            assert!(DataFile::from_text("n.toml", &text).parse::<Named>().is_err(), "{word}");
        }
        for fine in ["inflow", "Infeasible corridor", "nan (written small)", "Inf"] {
            let text = format!("name = {fine:?}\n");
            assert!(DataFile::from_text("n.toml", &text).parse::<Named>().is_ok(), "{fine}");
        }
        assert_eq!(not_finite_word("x = -inf m"), Some("inf"));
    }
}
