//! The examples as a student runs them: each one prints exactly its pinned answer, and bad input
//! ends it with one clear message and exit code 2.

mod common;

use std::path::Path;

/// The lines where `printed` and `pinned` differ, numbered as in the program's output, at most
/// `limit` of them: what a student reads when their answer is not the pinned one (instead of two
/// escaped strings thousands of characters long).
fn line_diff(pinned: &str, printed: &str, limit: usize) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (pinned.lines().collect(), printed.lines().collect());
    let mut out = Vec::new();
    let mut differing = 0;
    for i in 0..a.len().max(b.len()) {
        let (expected, got) = (a.get(i).copied(), b.get(i).copied());
        if expected == got {
            continue;
        }
        differing += 1;
        if out.len() < 2 * limit {
            out.push(format!("  line {:>3} pinned : {}", i + 1, expected.unwrap_or("(no line)")));
            out.push(format!("  line {:>3} printed: {}", i + 1, got.unwrap_or("(no line)")));
        }
    }
    if differing > limit {
        out.push(format!("  … and {} more differing lines", differing - limit));
    }
    out.join("\n")
}

/// Every example that has a snapshot of its own name prints that snapshot's body, byte for byte,
/// so the book (which includes the snapshot) always shows what the program prints. Every example
/// is tried; the failure lists each one that differs, and the lines where it differs.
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
    let mut failures = Vec::new();
    for name in examples {
        if !root.join("snapshots").join(format!("{name}.snap")).exists() {
            continue;
        }
        let figures = common::scratch_dir(&format!("figures_{name}"));
        let out = common::run_example(&name, &["--figures", figures.to_str().unwrap()]);
        checked += 1;
        let stderr = String::from_utf8_lossy(&out.stderr);
        if let Some(task) = common::waiting_on(&stderr) {
            // A class edition: the program goes through a graded task its student has not written.
            eprintln!("{name}: waits for graded task {task} (not started)");
            continue;
        }
        if !out.status.success() {
            failures.push(format!("example {name} failed:\n{stderr}"));
            continue;
        }
        let printed = String::from_utf8_lossy(&out.stdout).into_owned();
        let file = format!("{name}.snap");
        let snapshot = std::fs::read_to_string(root.join("snapshots").join(&file)).unwrap_or_default();
        if common::graded_digests(&snapshot).is_some() {
            // A class edition's graded answer: its digests name the first line that differs.
            if let Err(e) = std::panic::catch_unwind(|| common::pin_graded(&file, &printed)) {
                let message = e.downcast_ref::<String>().cloned().unwrap_or_default();
                failures.push(format!("`cargo run --example {name}`: {message}"));
            }
            continue;
        }
        let pinned = common::snapshot_body(&name);
        if printed.trim_end() != pinned.trim_end() {
            failures.push(format!(
                "`cargo run --example {name}` prints something other than its pinned answer, snapshots/{name}.snap:\n{}",
                line_diff(pinned.trim_end(), printed.trim_end(), 8)
            ));
        }
    }
    assert!(checked >= 1, "no example has a pinned answer");
    assert!(
        failures.is_empty(),
        "{} example(s) differ from the answer key:\n\n{}\n\nIf you are checking your own implementation: the pinned lines are the answer. If you changed an exercise's data on purpose, regenerate the answers (the book's \"For instructors: maintaining it\" page says how) and review the diff.",
        failures.len(),
        failures.join("\n\n")
    );
}

/// The one check of every printed answer (no NaN, no infinity) holds for every program only if
/// every program prints through it.
#[test]
fn every_pinned_example_prints_through_print_answer() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut bypassing = Vec::new();
    for entry in std::fs::read_dir(root.join("examples")).unwrap().filter_map(|e| e.ok()) {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(stem) = name.strip_suffix(".rs") else { continue };
        if !root.join("snapshots").join(format!("{stem}.snap")).exists() {
            continue;
        }
        let source = std::fs::read_to_string(entry.path()).unwrap();
        // Progress and figure notes go to stderr (eprintln!), which the answer does not include.
        let source = source.replace("eprintln!(", "").replace("eprint!(", "");
        if !source.contains("cli::print_answer(")
            || source.contains("print!(")
            || source.contains("println!(")
        {
            bypassing.push(stem.to_string());
        }
    }
    bypassing.sort();
    assert!(bypassing.is_empty(), "examples printing their answer without cli::print_answer: {bypassing:?}");
}

/// A long integration shows how far it has come on stderr, and the answer on stdout is untouched.
/// `UAS_PROGRESS_AFTER=0` shows the line at once (by default a run stays quiet for 2 s, longer
/// than any bundled exercise takes).
#[test]
fn long_runs_show_progress_on_stderr_only() {
    let figures = common::scratch_dir("progress_open_loop");
    for (example, what) in [("open_loop", "integrating: "), ("position_step", "flying: ")] {
        let out = std::process::Command::new(common::example_binary(example))
            .args(["--figures", figures.to_str().unwrap()])
            .env("UAS_PROGRESS_AFTER", "0")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{example} failed:\n{err}");
        assert!(
            err.contains(what) && err.contains(" s so far") && err.contains("done after"),
            "{example}: {err}"
        );
        assert_eq!(
            String::from_utf8_lossy(&out.stdout).trim_end(),
            common::snapshot_body(example).trim_end()
        );
    }
}

#[test]
fn the_line_diff_names_the_lines_that_differ() {
    let d = line_diff("a\nb\nc", "a\nB\nc\nd", 8);
    assert_eq!(
        d,
        "  line   2 pinned : b\n  line   2 printed: B\n  line   4 pinned : (no line)\n  line   4 printed: d"
    );
}

/// The bundled quintic file with its `duration` line's value replaced by `value`: whatever the
/// duration an instructor has set, the broken file differs from it in that one value.
fn quintic_with_duration(value: &str) -> (String, usize) {
    let good = std::fs::read_to_string(uas::cli::bundled_data("quintic.toml")).unwrap();
    let index = good
        .lines()
        .position(|l| l.trim_start().starts_with("duration"))
        .expect("quintic.toml has a duration line");
    let text: Vec<String> = good
        .lines()
        .enumerate()
        .map(|(i, l)| if i == index { format!("duration = {value}") } else { l.to_string() })
        .collect();
    (text.join("\n") + "\n", index + 1)
}

#[test]
fn quintic_rejects_bad_data_with_file_line_and_field() {
    let (negative, line) = quintic_with_duration("-2.0");
    common::assert_bad_input(
        "quintic",
        "negative.toml",
        &negative,
        &[&format!("negative.toml:{line}: field `duration`"), "greater than 0"],
    );
    common::assert_bad_input("quintic", "syntax.toml", &quintic_with_duration("").0, &["syntax.toml:"]);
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

/// `cargo run --example dfs_trace | head`: the reader closes the pipe after a few lines; the
/// example must end quietly (issue 13: it panicked with a broken pipe).
#[test]
fn an_example_piped_into_head_ends_quietly() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(common::example_binary("dfs_trace"))
        .args(["--figures", common::scratch_dir("piped_dfs").to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("example starts");
    // The reading end is closed before the example prints (it loads and searches first), as
    // when `head` has already exited: its first print meets a closed pipe.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}
