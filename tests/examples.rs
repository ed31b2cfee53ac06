//! The examples as a student runs them: each one prints exactly its pinned answer, and bad input
//! ends it with one clear message and exit code 2.

mod common;

use std::path::Path;

/// Every example that has a snapshot of its own name prints that snapshot's body, byte for byte,
/// so the book (which includes the snapshot) always shows what the program prints.
#[test]
fn every_example_prints_its_pinned_answer() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    let mut examples: Vec<_> = std::fs::read_dir(root.join("examples"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().to_str()?.strip_suffix(".rs").map(String::from))
        .collect();
    examples.sort();
    for name in examples {
        if !root.join("snapshots").join(format!("{name}.snap")).exists() {
            continue;
        }
        let figures = common::scratch_dir(&format!("figures_{name}"));
        let out = common::run_example(&name, &["--figures", figures.to_str().unwrap()]);
        assert!(out.status.success(), "example {name} failed:\n{}", String::from_utf8_lossy(&out.stderr));
        let printed = String::from_utf8(out.stdout).unwrap();
        assert_eq!(
            printed.trim_end(),
            common::snapshot_body(&name).trim_end(),
            "example {name} prints something other than snapshots/{name}.snap"
        );
        checked += 1;
    }
    assert!(checked >= 1, "no example has a pinned answer");
}

#[test]
fn quintic_rejects_bad_data_with_file_line_and_field() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("quintic.toml")).unwrap();
    let line = good.lines().position(|l| l.starts_with("duration")).unwrap() + 1;
    common::assert_bad_input(
        "quintic",
        "negative.toml",
        &good.replace("duration = 1.0", "duration = -2.0"),
        &[&format!("negative.toml:{line}: field `duration`"), "greater than 0"],
    );
    common::assert_bad_input(
        "quintic",
        "syntax.toml",
        &good.replace("duration = 1.0", "duration = "),
        &["syntax.toml:"],
    );
    common::assert_bad_input("quintic", "missing.toml", "", &["missing field `duration`"]);
}

#[test]
fn quintic_reports_a_missing_file() {
    let out = common::run_example("quintic", &["--data", "/no/such/file.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/file.toml: cannot read"));
}
