//! Shared by every chapter's test file: the snapshot settings that keep each pinned answer in
//! `snapshots/NAME.snap` with exactly three header lines, so the book can include the body with
//! `{{#include ../../snapshots/NAME.snap:4:}}`.
#![allow(dead_code, unused_macros, unused_imports)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn snapshot_settings() -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"));
    s.set_prepend_module_to_snapshot(false);
    s.set_omit_expression(true);
    s
}

/// Pins printed text as `snapshots/NAME.snap`: what the book shows. (In a class edition a graded
/// answer's snapshot holds digests: [`pin_graded`] compares with them.)
macro_rules! pin_text {
    ($name:expr, $text:expr) => {{
        let text = $text;
        if !common::pin_graded(&format!("{}.snap", $name), &format!("{}", text)) {
            common::snapshot_settings().bind(|| insta::assert_snapshot!($name, text))
        }
    }};
}

/// Pins a result as rounded JSON in `snapshots/NAME.json.snap`: what the CasADi checks read.
macro_rules! pin_json {
    ($name:expr, $value:expr) => {{ common::pin_json_value(concat!($name, ".json"), &uas::fixed::to_rounded_json(&$value)) }};
}

/// In a property test: `value` (an error, a distance) must be below `limit`. The failure prints
/// the measured expression and its value; proptest adds the inputs that fail.
macro_rules! prop_below {
    ($value:expr, $limit:expr) => {{
        let (value, limit) = ($value, $limit);
        proptest::prop_assert!(value < limit, "{} = {:e}, not below {:e}", stringify!($value), value, limit);
    }};
}

pub(crate) use {pin_json, pin_text, prop_below};

/// Pins a JSON value as `snapshots/NAME.snap` (NAME ends in `.json`), as insta writes it.
pub fn pin_json_value(name: &str, value: &serde_json::Value) {
    use insta::_macro_support::{SerializationFormat, serialize_value};
    if !pin_graded(&format!("{name}.snap"), &serialize_value(value, SerializationFormat::Json)) {
        snapshot_settings().bind(|| insta::assert_json_snapshot!(name, value))
    }
}

/// The body of a pinned snapshot (everything after the three header lines).
pub fn snapshot_body(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("snapshots").join(format!("{name}.snap"));
    let text =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    if graded_digests(&text).is_some() {
        panic!(
            "{NEEDS_THE_KEY} this test reads the text of snapshots/{name}.snap, which this class edition \
             holds as digests: the instructor's tree runs it"
        );
    }
    let mut parts = text.splitn(3, "---\n");
    let (_, _, body) = (parts.next(), parts.next(), parts.next().expect("snapshot has a header"));
    body.to_string()
}

/// What a test of a class edition says when it needs a graded answer's text, which only the
/// instructor's key holds: scripts/check.sh counts such a test apart, not as a failure.
pub const NEEDS_THE_KEY: &str = "[graded: needs the key]";

/// In a class edition (scripts/class_edition.py), a graded answer's snapshot holds one salted
/// digest per line instead of the line: `Some((salt, digests))` for such a snapshot's text.
pub fn graded_digests(text: &str) -> Option<(String, Vec<String>)> {
    let mut lines = text.split('\n');
    let (first, second) = (lines.next()?, lines.next()?);
    let salt = second.strip_prefix("graded-salt: ")?;
    if first != "---" || lines.next()? != "---" {
        return None;
    }
    let digests = lines.filter_map(|l| l.strip_prefix("graded ")).map(String::from).collect();
    Some((salt.to_string(), digests))
}

/// The digest of line `number` (from 1) of the snapshot `file`: scripts/class_edition.py's.
pub fn line_digest(salt: &str, file: &str, number: usize, line: &str) -> String {
    use sha2::{Digest, Sha256};
    let hash = Sha256::digest(format!("{salt}\n{file}\n{number}\n{line}").as_bytes());
    hash.iter().take(8).map(|b| format!("{b:02x}")).collect()
}

/// If `snapshots/FILE` is a graded answer's digests, checks `printed` against them (a panic names
/// the first line that differs, never a value) and returns true; false for an ordinary snapshot.
pub fn pin_graded(file: &str, printed: &str) -> bool {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("snapshots").join(file);
    let Some((salt, digests)) = std::fs::read_to_string(&path).ok().as_deref().and_then(graded_digests)
    else {
        return false;
    };
    // The check command's stale-snapshot check reads the references insta would have recorded.
    if let Some(refs) = std::env::var_os("INSTA_SNAPSHOT_REFERENCES_FILE") {
        use std::io::Write;
        if let Ok(mut f) = std::fs::OpenOptions::new().create(true).append(true).open(refs) {
            let _ = writeln!(f, "{}", path.display());
        }
    }
    let lines: Vec<&str> = printed.trim_end().lines().collect();
    for (i, (line, want)) in lines.iter().zip(&digests).enumerate() {
        assert!(
            line_digest(&salt, file, i + 1, line) == *want,
            "snapshots/{file}: line {} differs from the graded answer (this class edition keeps only \
             digests of the key's lines): yours is\n    {line}",
            i + 1
        );
    }
    assert!(
        lines.len() == digests.len(),
        "snapshots/{file}: {} lines printed where the graded answer has {}",
        lines.len(),
        digests.len()
    );
    true
}

/// The graded tasks of a class edition (class/edition.toml), none in the instructor's tree.
pub fn graded_tasks() -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("class").join("edition.toml");
    let Ok(text) = std::fs::read_to_string(path) else { return Vec::new() };
    let table: toml::Table =
        text.parse().expect("class/edition.toml is TOML (scripts/class_edition.py writes it)");
    table["class"]["graded"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|v| v.as_str().map(String::from))
        .collect()
}

/// The graded task whose blank body (`todo!("TASK")`) a failure's message shows, if any: in a
/// class edition such a test waits for the student, it has not failed.
pub fn waiting_on(message: &str) -> Option<String> {
    graded_tasks().into_iter().find(|t| message.contains(&format!("not yet implemented: {t}")))
}

/// Builds (if needed) and runs an example with arguments, as a student would.
pub fn run_example(name: &str, args: &[&str]) -> Output {
    Command::new(example_binary(name)).args(args).output().expect("example runs")
}

/// The path of an example's binary, built with cargo's own lock so parallel tests are safe.
/// Built once per test process (a build with nothing to do still waits for cargo's lock, and the
/// tests ask for binaries hundreds of times), and not at all when `UAS_EXAMPLES_BUILT` is set:
/// scripts/check.sh sets it right after it built every example.
pub fn example_binary(name: &str) -> PathBuf {
    static BUILT: std::sync::Mutex<std::collections::BTreeSet<String>> =
        std::sync::Mutex::new(std::collections::BTreeSet::new());
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if std::env::var_os("UAS_EXAMPLES_BUILT").is_none() && !built.contains(name) {
        let status = Command::new(env!("CARGO"))
            .args(["build", "--quiet", "--example", name])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .status()
            .expect("cargo runs");
        assert!(status.success(), "building example {name} failed");
        built.insert(name.to_string());
    }
    drop(built);
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    target.join("debug").join("examples").join(format!("{name}{}", std::env::consts::EXE_SUFFIX))
}

/// A scratch folder for figures and bad data files, unique per test.
pub fn scratch_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Runs `example --data FILE` on a broken data file and checks what a student sees: exit code 2,
/// no panic, no answer on stdout, and every string of `expect` in the message.
pub fn assert_bad_input(example: &str, file_name: &str, text: &str, expect: &[&str]) {
    assert_bad_input_with(example, "--data", file_name, text, expect)
}

/// As [`assert_bad_input`], for an example whose data flag has another name (`--graph FILE`).
pub fn assert_bad_input_with(example: &str, flag: &str, file_name: &str, text: &str, expect: &[&str]) {
    let dir = scratch_dir(&format!("bad_{example}_{file_name}"));
    let path = dir.join(file_name);
    std::fs::write(&path, text).unwrap();
    let out = run_example(example, &[flag, path.to_str().unwrap(), "--figures", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{example} should exit 2 on bad input; stderr:\n{stderr}");
    assert!(!stderr.contains("panicked"), "{example} panicked:\n{stderr}");
    for e in expect {
        assert!(stderr.contains(e), "{example}: stderr lacks {e:?}:\n{stderr}");
    }
    assert!(out.stdout.is_empty(), "{example} printed an answer for bad input");
}

/// proptest's settings for every property test of the answer key: `cases` random cases, and no
/// regression files (a failing case is printed, never written next to the tests, where it would
/// be an untracked file in a student's checkout).
pub fn property_config(cases: u32) -> proptest::test_runner::Config {
    proptest::test_runner::Config {
        cases,
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}

/// A computed value against the expected one, within `tolerance`, with a message that names the
/// quantity (`coefficient a4: expected -15, got -14 …`), not only two bare numbers.
#[track_caller]
pub fn assert_close(what: &str, got: f64, expected: f64, tolerance: f64) {
    assert!(
        (got - expected).abs() <= tolerance,
        "{what}: expected {expected}, got {got} (they differ by {:.3e}, more than {tolerance:e})",
        (got - expected).abs()
    );
}

/// What a test that pins a value of the course report says when the bundled data no longer gives
/// it: these tests check the report on its own data (`examples/data/FILE`), and an instructor
/// who changes that file on purpose changes them with it. The pinned answers follow the data
/// by themselves (`scripts/regenerate.sh`).
pub fn report_note(what: &str, data_file: &str) -> String {
    format!(
        "{what} is the course report's value on examples/data/{data_file}. If you changed that file on \
         purpose, this test (it checks the report, not your data) no longer applies: update or delete it."
    )
}

/// A value of the course report, checked on the bundled data: the message names the quantity,
/// the report's value, what the data gives now, and [`report_note`].
#[track_caller]
pub fn assert_report<T: PartialEq + std::fmt::Debug>(what: &str, got: T, report: T, data_file: &str) {
    assert!(
        got == report,
        "{what}: the report gives {report:?}, the data gives {got:?}.\n{}",
        report_note(what, data_file)
    );
}

/// A value of our answer on the bundled data that a page states in words (an erratum's "11
/// expansions, not 10", the nodes a heuristic overestimates): the message names the quantity,
/// what the data gives now and what the page and this test expect, so that an instructor who
/// changed `examples/data/FILE` on purpose knows to update the sentence with the test.
#[track_caller]
pub fn assert_data<T: PartialEq + std::fmt::Debug>(what: &str, got: T, expected: T, data_file: &str) {
    assert!(
        got == expected,
        "{what}: the data gives {got:?}, the book's text and this test expect {expected:?}.\n\
         If you changed examples/data/{data_file} on purpose, update the sentence of the page this \
         names and this test with it."
    );
}

/// As [`assert_report`], for a float within `tolerance`.
#[track_caller]
pub fn assert_report_close(what: &str, got: f64, report: f64, tolerance: f64, data_file: &str) {
    assert!(
        (got - report).abs() <= tolerance,
        "{what}: the report gives {report}, the data gives {}.\n{}",
        (got * 1e9).round() / 1e9, // 25.8, not its round-off 25.800000000000004
        report_note(what, data_file)
    );
}
