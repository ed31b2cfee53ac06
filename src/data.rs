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
//!
//! This file reads; [`checks`] holds the checks of meaning every reader shares (re-exported
//! here), `locate` finds the field at a byte offset, `strict` makes serde read arrays to their end.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

pub mod checks;
mod locate;
mod strict;

pub use checks::{
    MAX_COORDINATE, MAX_DATA_MAGNITUDE, MAX_RUNS, MIN_DATA_MAGNITUDE, check_names, coordinates, count,
    not_finite_word, positive, require_finite, shown,
};
use locate::{split_index, walk};

/// The crate's root folder, so `cargo run --example X` finds its data from any directory.
pub fn project_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A bundled exercise input: `examples/data/<name>` (also `uas::cli::bundled_data`, as the
/// examples name it).
pub fn bundled_data(name: &str) -> PathBuf {
    project_root().join("examples").join("data").join(name)
}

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

/// serde's messages name Rust's types ("invalid type: floating point `0.012`, expected u32"): a
/// reader of a data file is owed the kind of number meant (issue 30, class 5).
fn plain_types(message: &str) -> String {
    const TYPES: [(&str, &str); 12] = [
        ("expected usize", "expected a whole number of at least 0"),
        ("expected u64", "expected a whole number of at least 0"),
        ("expected u32", "expected a whole number of at least 0"),
        ("expected u16", "expected a whole number of at least 0"),
        ("expected u8", "expected a whole number of at least 0"),
        ("expected isize", "expected a whole number"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected i16", "expected a whole number"),
        ("expected i8", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
    ];
    let mut out = message.to_string();
    for (rust, plain) in TYPES {
        // Whole words only: "expected u8" must not match inside "expected u82".
        let mut from = 0;
        while let Some(i) = out[from..].find(rust).map(|i| i + from) {
            let end = i + rust.len();
            if out[end..].chars().next().is_some_and(|c| c.is_ascii_alphanumeric()) {
                from = end;
                continue;
            }
            out.replace_range(i..end, plain);
            from = i + plain.len();
        }
    }
    out
}

/// The largest data file read [bytes]: the bundled ones are a few kilobytes, and the longest
/// log a reader takes (100 000 rows of six numbers, `hardware::log::MAX_ROWS`) about 3.5 MB. A
/// file's whole text is parsed before its counts can be checked, so this bounds that work too
/// (issue 30, class 2: at 16 MiB a log of 600 000 rows took 14 s and 620 MB to be refused).
pub const MAX_FILE_BYTES: u64 = 4 * 1024 * 1024;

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

    /// Reads, with `load`, the file that this one names in `field` (`name`, relative to this
    /// file's folder). A file that cannot be read at all (missing, unreadable, not a regular file)
    /// is told at this file's line, which is where the name to fix is (issue 30, class 5: the
    /// message named only the missing file); an error inside the named file stays at its own line.
    pub fn load_named<T>(
        &self,
        field: &str,
        name: &Path,
        load: impl FnOnce(PathBuf) -> Result<T, DataError>,
    ) -> Result<T, DataError> {
        let path = self.path.parent().unwrap_or(Path::new(".")).join(name);
        load(path.clone()).map_err(|e| {
            if e.line.is_none() && e.field.is_none() && e.file == path {
                self.error(field, format!("names {}: {}", path.display(), e.message))
            } else {
                e
            }
        })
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
            let message = plain_types(&message);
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

/// A folder in the system's temporary folder for one unit test, removed when dropped, even when
/// the test fails (the unit tests left hundreds of folders in /tmp). Integration tests use
/// tests/common's `scratch_dir` under the target folder instead.
#[cfg(test)]
pub(crate) struct Scratch(std::path::PathBuf);

#[cfg(test)]
impl Scratch {
    /// A new empty folder named after the test and this process.
    pub(crate) fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("uas-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    /// `name` inside the folder.
    pub(crate) fn join(&self, name: &str) -> std::path::PathBuf {
        self.0.join(name)
    }
}

#[cfg(test)]
impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 30, class 5: text that is not UTF-8 is named by line and byte (it said only
    /// "stream did not contain valid UTF-8"), and a duplicate key by its name (only "duplicate key").
    #[test]
    fn bad_encoding_and_duplicate_keys_say_where_and_which() {
        let dir = Scratch::new("data-encoding");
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

    /// Issue 30, class 5: "expected u32" and "expected usize" named Rust's types.
    #[test]
    fn a_wrong_kind_of_number_is_named_in_plain_words() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct Counts {
            bisections: u32,
            degree: usize,
        }
        let e =
            DataFile::from_text("c.toml", "bisections = 0.012\ndegree = 3\n").parse::<Counts>().unwrap_err();
        assert!(
            e.message.contains("expected a whole number of at least 0") && !e.message.contains("u32"),
            "{e}"
        );
        let e = DataFile::from_text("c.toml", "bisections = 2\ndegree = -3\n").parse::<Counts>().unwrap_err();
        assert!(
            e.message.contains("expected a whole number of at least 0") && !e.message.contains("usize"),
            "{e}"
        );
        assert_eq!(e.line, Some(2), "{e}");
        assert_eq!(plain_types("expected u82, expected f64"), "expected u82, expected a number");
    }

    #[test]
    fn a_fifo_a_device_and_a_directory_are_refused_without_opening_them() {
        let dir = Scratch::new("data-fifo");
        let fifo = dir.join("data.toml");
        let _ = std::fs::remove_file(&fifo);
        assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        // Opening it would block this test for ever; the check must come first.
        let e = DataFile::read(&fifo).unwrap_err().to_string();
        assert!(e.contains("a FIFO") && e.contains("expected a TOML data file, a regular file"), "{e}");
        let e = DataFile::read("/dev/zero").unwrap_err().to_string();
        assert!(e.contains("a device"), "{e}");
        let e = DataFile::read(&dir.0).unwrap_err().to_string();
        assert!(e.contains("a directory"), "{e}");
    }

    #[test]
    fn a_file_above_the_limit_is_refused_with_its_size() {
        let dir = Scratch::new("data-large");
        let path = dir.join("big.toml");
        let f = std::fs::File::create(&path).unwrap();
        f.set_len(MAX_FILE_BYTES + 1).unwrap(); // sparse: no disk used
        let e = DataFile::read(&path).unwrap_err().to_string();
        assert!(e.contains("4194305 bytes") && e.contains("limit of 4 MiB"), "{e}");
        let missing = DataFile::read(path.with_file_name("missing.toml")).unwrap_err().to_string();
        assert!(missing.contains("cannot read the file"), "{missing}");
    }

    #[test]
    fn a_named_file_that_cannot_be_read_is_told_at_the_naming_line() {
        let file =
            DataFile::from_text("/tmp/uas-data-test/mission.toml", "title = \"t\"\nmaze = \"gone.txt\"\n");
        let e = file.load_named("maze", Path::new("gone.txt"), DataFile::read).unwrap_err().to_string();
        assert!(
            e.starts_with("/tmp/uas-data-test/mission.toml:2: field `maze`: names /tmp/uas-data-test/gone.txt: cannot read"),
            "{e}"
        );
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
