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

/// Huge values are refused where they are read, with their line, before any formula squares
/// them into inf or NaN (issue 16, defects 1 and 5: a panic for k = 1e300, `z = NaN m` for
/// m = 1e300). The bound is one rule for every number of every data file.
#[test]
fn huge_values_are_refused_with_their_line() {
    let good = std::fs::read_to_string(uas::cli::bundled_data("vehicle.toml")).unwrap();
    for (key, example) in
        [("mass", "open_loop"), ("thrust_coefficient", "open_loop"), ("thrust_coefficient", "hover_linear")]
    {
        let line = good.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        let bad: String = good
            .lines()
            .map(|l| if l.starts_with(key) { format!("{key} = 1e300") } else { l.to_string() })
            .collect::<Vec<_>>()
            .join("\n");
        common::assert_bad_input_with(
            example,
            "--vehicle",
            &format!("{key}.toml"),
            &bad,
            &[&format!("{key}.toml:{line}: field `{key}`"), "found 1e300"],
        );
    }
}

/// A byte-order mark, which some editors write, is not part of the data (issue 16, defect 6).
#[test]
fn a_byte_order_mark_is_ignored() {
    let dir = common::scratch_dir("bom");
    for (example, flag, file) in
        [("quintic", "--data", "quintic.toml"), ("maze_2d", "--maze", "maze-route.txt")]
    {
        let good = std::fs::read_to_string(uas::cli::bundled_data(file)).unwrap();
        let path = dir.join(file);
        std::fs::write(&path, format!("\u{feff}{good}")).unwrap();
        let out =
            common::run_example(example, &[flag, path.to_str().unwrap(), "--figures", dir.to_str().unwrap()]);
        assert!(out.status.success(), "{example}: {}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(
            String::from_utf8(out.stdout).unwrap().trim_end(),
            common::snapshot_body(example).trim_end()
        );
    }
}
