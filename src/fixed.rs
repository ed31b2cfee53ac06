//! Fixed-decimal formatting, so that every pinned answer prints the same on every machine.
//!
//! Two traps this module exists for: `format!("{:.6}", -1e-12)` prints `-0.000000`, and a float
//! printed with all its digits differs in the last place between platforms. Everything a
//! snapshot shows goes through [`Fixed`] (text) or [`round_json`] (JSON).

use std::fmt;

/// A float shown with a fixed number of decimals; values that would print as zero print as
/// `0.000…` without a sign. Non-finite values print as `NaN`, `inf`, `-inf` (never silently 0).
#[derive(Debug, Clone, Copy)]
pub struct Fixed {
    /// The number shown.
    pub value: f64,
    /// How many decimals.
    pub decimals: usize,
}

/// Shorthand: `fixed(x, 6)` displays `x` with six decimals.
pub fn fixed(value: f64, decimals: usize) -> Fixed {
    Fixed { value, decimals }
}

/// `value` with anything that rounds to zero at `decimals` places replaced by +0.0.
pub fn clamp_negative_zero(value: f64, decimals: usize) -> f64 {
    let half_ulp = 0.5 * 10f64.powi(-(decimals as i32));
    if value.abs() < half_ulp { 0.0 } else { value }
}

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = clamp_negative_zero(self.value, self.decimals);
        let text = format!("{:.*}", self.decimals, v);
        // Honour width and alignment flags: `{:>10}` right-aligns the whole number.
        f.pad(&text)
    }
}

/// A float that keeps its digits: fixed `decimals` for 0 and for magnitudes from 1e-3 to below
/// 1e9 (every bundled answer), `decimals` significant digits in scientific form outside
/// (`1.00000e-8` at six).
/// Fixed decimals alone lose a result whose scale follows the data: a quintic over T = 1000 s has
/// a3 = 1e-8, which six decimals show as 0, and one over 1 ms an a5 of 76 digits.
pub fn readable(value: f64, decimals: usize) -> Readable {
    Readable(fixed(value, decimals))
}

/// See [`readable`].
#[derive(Debug, Clone, Copy)]
pub struct Readable(pub Fixed);

impl fmt::Display for Readable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0.value;
        if v == 0.0 || !v.is_finite() || (1e-3..1e9).contains(&v.abs()) {
            self.0.fmt(f)
        } else {
            f.pad(&format!("{v:.*e}", self.0.decimals.saturating_sub(1)))
        }
    }
}

/// `[a, b, c]`: each value with `decimals` decimals (rotor speeds, a vector in a table's text).
pub fn fixed_list(values: &[f64], decimals: usize) -> String {
    let items: Vec<String> = values.iter().map(|x| fixed(*x, decimals).to_string()).collect();
    format!("[{}]", items.join(", "))
}

/// An input echoed in an answer (a tolerance, a height, a hold): `decimals` decimals when they
/// show it exactly, else every digit it has (Rust's shortest round-trip form). A hover radius of
/// 0.001 m printed at two decimals read "within 0.00 m", a test no flight can pass, told as if
/// it were the bundled 0.10 m.
pub fn echo(value: f64, decimals: usize) -> String {
    if as_shown(value, decimals) == value || !value.is_finite() {
        fixed(value, decimals).to_string()
    } else {
        format!("{value}")
    }
}

/// `< 1e-7`: the smallest power of ten above a non-negative difference (`0` when exactly 0).
/// Differences at the level of integration error are shown as bounds, not digits.
pub fn bound(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if !v.is_finite() {
        format!("{v}")
    } else {
        format!("< 1e{}", v.log10().floor() as i32 + 1)
    }
}

/// Decimals kept in JSON snapshots: far below any tolerance a cross-check uses, far above the
/// last-place noise of a different libm.
pub const JSON_DECIMALS: i32 = 9;

/// Rounds every float in a JSON tree to [`JSON_DECIMALS`] decimals and clears negative zeros.
pub fn round_json(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().expect("checked is_f64");
            let scale = 10f64.powi(JSON_DECIMALS);
            let r = clamp_negative_zero((x * scale).round() / scale, JSON_DECIMALS as usize);
            serde_json::Number::from_f64(r).map(Value::Number).unwrap_or(Value::Null)
        }
        Value::Array(items) => Value::Array(items.into_iter().map(round_json).collect()),
        Value::Object(map) => Value::Object(map.into_iter().map(|(k, v)| (k, round_json(v))).collect()),
        other => other,
    }
}

/// A serialisable value as rounded JSON: what the JSON snapshots pin.
pub fn to_rounded_json<T: serde::Serialize>(value: &T) -> serde_json::Value {
    round_json(serde_json::to_value(value).expect("our result types always serialise"))
}

/// `value` as the number its text shows with `decimals` decimals (`12.25` at 1 decimal is `12.2`,
/// as `{:.1}` prints it): a JSON trace then holds the digits its text trace prints, and a page
/// replaying it shows the same numbers, whatever rounding its own formatting does.
pub fn as_shown(value: f64, decimals: usize) -> f64 {
    fixed(value, decimals).to_string().parse().unwrap_or(value)
}

/// `#[serde(serialize_with = …)]` helpers: a float serialised as [`as_shown`] with the decimals
/// the text shows it with.
pub mod shown {
    use serde::Serializer;

    use super::as_shown;

    /// One decimal: the g, h and frontier values of a search trace.
    pub fn one<S: Serializer>(value: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(as_shown(*value, 1))
    }
    /// Three decimals: a path cost.
    pub fn three<S: Serializer>(value: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_f64(as_shown(*value, 3))
    }
    /// One decimal each.
    pub fn one_each<S: Serializer>(values: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(values.iter().map(|&v| as_shown(v, 1)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echo_keeps_an_input_the_decimals_would_hide() {
        assert_eq!(echo(0.1, 2), "0.10");
        assert_eq!(echo(10.0, 1), "10.0");
        assert_eq!(echo(0.001, 2), "0.001");
        assert_eq!(echo(1e-9, 2), "0.000000001");
        assert_eq!(echo(0.125, 2), "0.125");
        assert_eq!(echo(-0.0, 2), "0.00");
    }

    #[test]
    fn readable_keeps_the_digits_of_tiny_and_huge_values() {
        assert_eq!(format!("{:>12}", readable(-15.0, 6)), "  -15.000000");
        assert_eq!(readable(0.0, 6).to_string(), "0.000000");
        assert_eq!(readable(-1e-20, 6).to_string(), "-1.00000e-20");
        assert_eq!(readable(1e-8, 6).to_string(), "1.00000e-8");
        assert_eq!(readable(6e75, 6).to_string(), "6.00000e75");
        assert_eq!(readable(0.25, 3).to_string(), "0.250");
        assert_eq!(readable(1e12, 3).to_string(), "1.00e12");
    }

    #[test]
    fn tiny_negative_prints_without_sign() {
        assert_eq!(fixed(-1e-12, 6).to_string(), "0.000000");
        assert_eq!(fixed(-0.0, 3).to_string(), "0.000");
        assert_eq!(fixed(-0.0006, 3).to_string(), "-0.001");
    }

    #[test]
    fn width_is_honoured() {
        assert_eq!(format!("{:>9}", fixed(-1.5, 3)), "   -1.500");
    }

    #[test]
    fn as_shown_keeps_the_printed_digits() {
        assert_eq!(as_shown(12.25, 1), 12.2);
        assert_eq!(as_shown(-1e-12, 1), 0.0);
        assert_eq!(as_shown(66.4, 3), 66.4);
    }

    #[test]
    fn json_rounding() {
        let v = round_json(serde_json::json!({"a": [1.0000000000004, -1e-15], "b": "x"}));
        assert_eq!(v, serde_json::json!({"a": [1.0, 0.0], "b": "x"}));
    }
}
