//! Reading exercise data (`examples/data/*.toml`) with errors a person can act on.
//!
//! Every failure names the file, the line, the field and what was expected, e.g.
//!
//! ```text
//! examples/data/quintic.toml:3: field `duration`: expected a duration in seconds greater than 0, found -1
//! ```
//!
//! Parsing (syntax, types, unknown or missing fields) is serde's job; checks of meaning (a
//! negative duration, an unknown node) are the caller's, reported through [`DataFile::error`]
//! so they carry the line of the offending field too.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

mod strict;

/// A data file that could not be used. Display gives one line: `file:line: field: expected …`.
#[derive(Debug, Clone, PartialEq)]
pub struct DataError {
    /// The file's path, as given.
    pub file: PathBuf,
    /// 1-based line of the offending text, where there is one.
    pub line: Option<usize>,
    /// Dotted path of the field, e.g. `end.velocity` or `edge[3].cost`.
    pub field: Option<String>,
    /// What was wrong and what was expected.
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "field `{field}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for DataError {}

/// The largest data file read [bytes]: the bundled ones are a few kilobytes; a file this large
/// is almost surely not the one meant.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

fn too_large(bytes: u64, kind: &str) -> String {
    format!(
        "the file has {bytes} bytes or more, above the limit of {} MiB for {kind}; data files are small text, so check the path (or cut the file down)",
        MAX_FILE_BYTES / (1024 * 1024)
    )
}

/// What a path that is not a regular file is, for the message.
fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO (named pipe), which would wait for a writer for ever";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device, which could be read for ever";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() { "a directory" } else { "something that is not a regular file" }
}

/// The text of a data file, kept so that later checks can point at a line.
#[derive(Debug, Clone)]
pub struct DataFile {
    path: PathBuf,
    text: String,
}

impl DataFile {
    /// Reads a TOML data file; a missing or unreadable file is a [`DataError`] without a line.
    pub fn read(path: impl AsRef<Path>) -> Result<Self, DataError> {
        Self::read_kind(path, "a TOML data file")
    }

    /// Reads a file of another kind (`kind` says which, for the message when it cannot be read).
    /// Only a regular file of at most [`MAX_FILE_BYTES`] is read: a FIFO would block for ever and
    /// a device such as `/dev/zero` grow without end, so both are refused before they are opened,
    /// and a file that grows while it is read stops at the limit.
    pub fn read_kind(path: impl AsRef<Path>, kind: &str) -> Result<Self, DataError> {
        let path = path.as_ref().to_path_buf();
        let refuse = |message: String| DataError { file: path.clone(), line: None, field: None, message };
        if let Ok(meta) = std::fs::metadata(&path) {
            if !meta.is_file() {
                return Err(refuse(format!(
                    "expected {kind}, a regular file, found {}; see examples/data/ for the bundled ones",
                    file_type_name(&meta)
                )));
            }
            if meta.len() > MAX_FILE_BYTES {
                return Err(refuse(too_large(meta.len(), kind)));
            }
        }
        let read = std::fs::File::open(&path).and_then(|f| {
            let mut bytes = Vec::new();
            std::io::Read::read_to_end(&mut std::io::Read::take(f, MAX_FILE_BYTES + 1), &mut bytes)?;
            Ok(bytes)
        });
        // Text that is not UTF-8 (a file saved in another encoding, or not text at all) is named
        // by its line and byte, where an editor can find it.
        let read = match read.map(String::from_utf8) {
            Ok(Ok(text)) => Ok(text),
            Err(e) => Err(e),
            Ok(Err(e)) => {
                let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
                let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
                let column = good.len() - good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1) + 1;
                return Err(DataError {
                    file: path,
                    line: Some(line),
                    field: None,
                    message: format!(
                        "byte {column} of the line is not UTF-8 text (a file saved in another encoding, or not \
                         text); expected {kind}"
                    ),
                });
            }
        };
        match read {
            Ok(text) if text.len() as u64 > MAX_FILE_BYTES => Err(refuse(too_large(text.len() as u64, kind))),
            // A byte-order mark (some editors write one) is not part of the data.
            Ok(text) => {
                Ok(Self { path, text: text.strip_prefix('\u{feff}').map(String::from).unwrap_or(text) })
            }
            Err(e) => Err(DataError {
                file: path,
                line: None,
                field: None,
                message: format!(
                    "cannot read the file ({e}); expected {kind}, see examples/data/ for the bundled ones"
                ),
            }),
        }
    }

    /// A data file from text already in memory (tests, or data embedded in a program).
    pub fn from_text(path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        Self { path: path.into(), text: text.into() }
    }

    /// The file's path, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The file's whole text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Deserialises the whole file into `T`; syntax and type errors come back with their line.
    /// An array of a field of fixed length must have that length (`strict`).
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, DataError> {
        let parsed = toml::Deserializer::parse(&self.text).and_then(|d| T::deserialize(strict::Strict(d)));
        parsed.map_err(|e| {
            let span = e.span();
            let message = e.message().trim().to_string();
            // A field missing from the top level comes with an empty span at the start of the
            // file (a table's own comes with its header): naming the key found there, and line
            // 1, would blame a field that is fine.
            let whole_file = span.as_ref().is_some_and(|s| s.start == 0 && s.end == 0);
            if whole_file && message.starts_with("missing field") {
                return DataError {
                    file: self.path.clone(),
                    line: None,
                    field: None,
                    message: format!("{message} at the top level of the file"),
                };
            }
            // toml says only "duplicate key": name it, from the text its span covers.
            let message = match &span {
                Some(s) if message == "duplicate key" => {
                    let key = self.text.get(s.clone()).unwrap_or("").trim();
                    format!("duplicate key `{key}`: it is given twice in its table; keep one")
                }
                _ => message,
            };
            DataError {
                file: self.path.clone(),
                line: span.as_ref().map(|s| self.line_at(s.start)),
                field: span.and_then(|s| self.field_at(s.start)),
                message,
            }
        })
    }

    /// An error about the field at `field_path` (dotted, with `[i]` for array items), pointing
    /// at its line. `message` says what was expected, and what was found.
    pub fn error(&self, field_path: &str, message: impl Into<String>) -> DataError {
        DataError {
            file: self.path.clone(),
            line: self.line_of(field_path),
            field: Some(field_path.to_string()),
            message: message.into(),
        }
    }

    /// 1-based line of the field at `field_path`, if the file has it.
    pub fn line_of(&self, field_path: &str) -> Option<usize> {
        let root = DeTable::parse(&self.text).ok()?;
        let mut table: &DeTable = root.get_ref();
        let mut span: Option<Range<usize>> = None;
        let mut segments = field_path.split('.').peekable();
        while let Some(segment) = segments.next() {
            let (key, index) = split_index(segment)?;
            let (found_key, value) = table.get_key_value(key)?;
            span = Some(found_key.span());
            let mut value: &Spanned<DeValue> = value;
            if let Some(i) = index {
                match value.get_ref() {
                    DeValue::Array(items) => value = items.get(i)?,
                    _ => return None,
                }
                span = Some(value.span());
            }
            if segments.peek().is_some() {
                match value.get_ref() {
                    DeValue::Table(t) => table = t,
                    _ => return None,
                }
            }
        }
        span.map(|s| self.line_at(s.start))
    }

    /// Dotted path of the innermost field whose key or value covers byte `offset`.
    fn field_at(&self, offset: usize) -> Option<String> {
        let root = DeTable::parse(&self.text).ok()?;
        let mut path = Vec::new();
        walk(root.get_ref(), offset, &mut path).then(|| path.join("."))
    }

    fn line_at(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text[..end].bytes().filter(|&b| b == b'\n').count() + 1
    }
}

fn split_index(segment: &str) -> Option<(&str, Option<usize>)> {
    match segment.split_once('[') {
        None => Some((segment, None)),
        Some((key, rest)) => Some((key, Some(rest.strip_suffix(']')?.parse().ok()?))),
    }
}

fn covers(span: &Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}

/// Pushes onto `path` the keys leading to the field at `offset`; true when found. Tables from a
/// `[header]` span only their header line, so their children are searched whatever the span.
fn walk(table: &DeTable, offset: usize, path: &mut Vec<String>) -> bool {
    for (key, value) in table {
        path.push(key.get_ref().to_string());
        if covers(&key.span(), offset) || walk_value(value, offset, path) || covers(&value.span(), offset) {
            return true;
        }
        path.pop();
    }
    false
}

fn walk_value(value: &Spanned<DeValue>, offset: usize, path: &mut Vec<String>) -> bool {
    match value.get_ref() {
        DeValue::Table(t) => walk(t, offset, path),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let before = path.last().cloned();
                if let Some(last) = path.last_mut() {
                    last.push_str(&format!("[{i}]"));
                }
                if walk_value(item, offset, path) || covers(&item.span(), offset) {
                    return true;
                }
                if let (Some(last), Some(b)) = (path.last_mut(), before) {
                    *last = b;
                }
            }
            false
        }
        _ => false,
    }
}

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

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("uas-data-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Issue 30, class 5: text that is not UTF-8 is named by line and byte (it said only
    /// "stream did not contain valid UTF-8"), and a duplicate key by its name (only "duplicate key").
    #[test]
    fn bad_encoding_and_duplicate_keys_say_where_and_which() {
        let dir = scratch("encoding");
        let path = dir.join("latin1.toml");
        std::fs::write(&path, b"name = \"x\"\nmass = 0.5\ntitle = \"caf\xe9\"\n").unwrap();
        let e = DataFile::read(&path).unwrap_err().to_string();
        assert!(e.contains("latin1.toml:3: byte 13 of the line is not UTF-8 text"), "{e}");
        let e = DataFile::from_text("d.toml", "mass = 0.5\n[rotor]\nspin = 1\nspin = 2\n")
            .parse::<toml::Table>()
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("d.toml:4"), "{e}");
        assert!(e.contains("duplicate key `spin`: it is given twice in its table; keep one"), "{e}");
    }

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

    #[test]
    fn a_fifo_a_device_and_a_directory_are_refused_without_opening_them() {
        let dir = scratch("fifo");
        let fifo = dir.join("data.toml");
        let _ = std::fs::remove_file(&fifo);
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        // Opening it would block this test for ever; the check must come first.
        let e = DataFile::read(&fifo).unwrap_err().to_string();
        assert!(e.contains("a FIFO") && e.contains("expected a TOML data file, a regular file"), "{e}");
        let e = DataFile::read("/dev/zero").unwrap_err().to_string();
        assert!(e.contains("a device"), "{e}");
        let e = DataFile::read(&dir).unwrap_err().to_string();
        assert!(e.contains("a directory"), "{e}");
    }

    #[test]
    fn a_file_above_the_limit_is_refused_with_its_size() {
        let path = scratch("large").join("big.toml");
        let f = std::fs::File::create(&path).unwrap();
        f.set_len(MAX_FILE_BYTES + 1).unwrap(); // sparse: no disk used
        let e = DataFile::read(&path).unwrap_err().to_string();
        assert!(e.contains("16777217 bytes") && e.contains("limit of 16 MiB"), "{e}");
        let missing = DataFile::read(path.with_file_name("missing.toml")).unwrap_err().to_string();
        assert!(missing.contains("cannot read the file"), "{missing}");
    }

    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct TwoTables {
        first: std::collections::BTreeMap<String, f64>,
        second: std::collections::BTreeMap<String, f64>,
    }

    #[test]
    fn a_missing_top_level_field_is_not_blamed_on_the_first_key() {
        let file = DataFile::from_text("two.toml", "[first]\na = 1.0\n");
        let e = file.parse::<TwoTables>().unwrap_err();
        assert_eq!((e.line, e.field.as_deref()), (None, None), "{e}");
        assert_eq!(e.to_string(), "two.toml: missing field `second` at the top level of the file");
    }

    #[test]
    fn a_count_out_of_its_range_names_the_field_and_the_range() {
        let file = DataFile::from_text("counts.toml", "title = \"x\"\ndegree = 100000\n");
        assert_eq!(count(&file, "degree", 7usize, 1..=30, "(the degree)").unwrap(), 7);
        let e = count(&file, "degree", 100000usize, 1..=30, "(the degree)").unwrap_err();
        assert_eq!(
            e.to_string(),
            "counts.toml:2: field `degree`: expected 1 to 30 (the degree), found 100000"
        );
        assert!(count(&file, "degree", 0u32, 1..=30, "steps").is_err());
    }

    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Demo {
        duration: f64,
        end: End,
        edge: Vec<Edge>,
    }
    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct End {
        position: f64,
    }
    #[derive(serde::Deserialize, Debug)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Edge {
        cost: f64,
    }

    const GOOD: &str =
        "duration = 1.0\n\n[end]\nposition = 2.0\n\n[[edge]]\ncost = 1\n\n[[edge]]\ncost = 5.0\n";

    #[test]
    fn lines_of_fields() {
        let f = DataFile::from_text("demo.toml", GOOD);
        assert_eq!(f.line_of("duration"), Some(1));
        assert_eq!(f.line_of("end.position"), Some(4));
        assert_eq!(f.line_of("edge[1].cost"), Some(10));
        assert_eq!(f.line_of("nope"), None);
        let e = f.error("end.position", "expected something else");
        assert_eq!(e.to_string(), "demo.toml:4: field `end.position`: expected something else");
    }

    #[test]
    fn type_error_has_line_and_field() {
        let f = DataFile::from_text("demo.toml", GOOD.replace("position = 2.0", "position = \"two\""));
        let e = f.parse::<Demo>().unwrap_err();
        assert_eq!(e.line, Some(4));
        assert_eq!(e.field.as_deref(), Some("end.position"));
        assert!(e.message.contains("expected"), "{e}");
    }

    #[test]
    fn unknown_field_is_named() {
        let f = DataFile::from_text("demo.toml", GOOD.replace("duration", "durration"));
        let e = f.parse::<Demo>().unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.message.contains("durration"), "{e}");
    }

    #[test]
    fn syntax_error_has_line() {
        let f = DataFile::from_text("demo.toml", GOOD.replace("cost = 5.0", "cost = = 5.0"));
        let e = f.parse::<Demo>().unwrap_err();
        assert_eq!(e.line, Some(10), "{e}");
    }

    #[test]
    fn missing_file() {
        let e = DataFile::read("/no/such/file.toml").unwrap_err();
        assert!(e.to_string().starts_with("/no/such/file.toml: cannot read"), "{e}");
    }
}
