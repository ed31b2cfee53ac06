//! Nasty input, as a new user would give it (issue 16): every data reader and every example,
//! fed a bundled file with one value replaced by a nasty one (NaN, ±inf, 1e308, 0, -1, a
//! string, an array, …) or a whole-file nasty (empty, BOM, non-UTF-8, truncated).
//!
//! A reader must never panic, and must return either data or a [`DataError`] that starts with
//! the file's path; where it returns data, its entry point must print no NaN and no inf. An
//! example must end within a time bound with exit code 0 or 2, never panic, and print no NaN or
//! inf. The case budget is fixed (proptest, no regression files written), so the check command
//! runs it every time; a new chapter joins by adding its reader to [`readers`] (in
//! tests/nasty_input/readers.rs) and its example to [`EXAMPLES`].

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

use uas::cli::bundled_data;

/// Values that replace one number of a bundled file.
const NASTY: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e300",
    "1e-308",
    "0",
    "0.0",
    "-0.0",
    "-1",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999",
    "\"\"",
    "\"seven\"",
    "[1.0, 2.0]",
];

/// Cases per reader: small and fixed, so the check command stays fast.
const CASES: u32 = 32;

/// A fixed seed, so the check command is reproducible; `NASTY_SEED=N` tries other cases, and
/// `NASTY_SCALE=K` runs K times the budget (for a longer hunt by hand).
fn config(cases: u32) -> Config {
    let env =
        |name: &str, default: u64| std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    Config {
        cases: cases * env("NASTY_SCALE", 1) as u32,
        failure_persistence: None,
        max_shrink_iters: 64,
        rng_seed: RngSeed::Fixed(env("NASTY_SEED", 16)),
        ..Config::default()
    }
}

/// Byte ranges of the numbers in a TOML text: values after `=`, `[` or `,`, outside comments
/// and strings.
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let mut found = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let bytes = line.as_bytes();
        let mut in_string = false;
        let mut prev_sig = b'\n';
        let mut i = 0;
        while i < bytes.len() {
            let b = bytes[i];
            if in_string {
                if b == b'"' {
                    in_string = false;
                    prev_sig = b'"';
                }
                i += 1;
                continue;
            }
            match b {
                b'"' => in_string = true,
                b'#' => break,
                b'0'..=b'9' | b'-' | b'+' if matches!(prev_sig, b'=' | b'[' | b',') => {
                    let start = i;
                    while i < bytes.len()
                        && matches!(bytes[i], b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E' | b'_')
                    {
                        i += 1;
                    }
                    if bytes[start..i].iter().any(u8::is_ascii_digit) {
                        found.push(offset + start..offset + i);
                    }
                    prev_sig = b'0';
                    continue;
                }
                b' ' | b'\t' | b'\r' | b'\n' => {}
                _ => prev_sig = b,
            }
            i += 1;
        }
        offset += line.len();
    }
    found
}

/// What a case feeds a reader.
#[derive(Debug, Clone)]
enum Nasty {
    /// Number `index` (modulo how many there are) replaced by `NASTY[value]`.
    Value {
        index: usize,
        value: usize,
    },
    Empty,
    Bom,
    /// A byte that is not UTF-8, inserted at a fraction of the file.
    NotUtf8 {
        at: usize,
    },
    /// The file cut at a fraction of its length.
    Truncated {
        at: usize,
    },
}

fn nasty_strategy() -> impl Strategy<Value = Nasty> {
    prop_oneof![
        8 => (0..10_000usize, 0..NASTY.len()).prop_map(|(index, value)| Nasty::Value { index, value }),
        1 => Just(Nasty::Empty),
        1 => Just(Nasty::Bom),
        1 => (0..10_000usize).prop_map(|at| Nasty::NotUtf8 { at }),
        1 => (0..10_000usize).prop_map(|at| Nasty::Truncated { at }),
    ]
}

fn apply(original: &str, nasty: &Nasty) -> Vec<u8> {
    let at = |fraction: usize| fraction * original.len() / 10_000;
    match nasty {
        Nasty::Value { index, value } => {
            let spots = numbers(original);
            assert!(!spots.is_empty(), "no number found in the bundled file");
            let r = spots[index % spots.len()].clone();
            format!("{}{}{}", &original[..r.start], NASTY[*value], &original[r.end..]).into_bytes()
        }
        Nasty::Empty => Vec::new(),
        Nasty::Bom => [b"\xEF\xBB\xBF".as_slice(), original.as_bytes()].concat(),
        Nasty::NotUtf8 { at: f } => {
            let mut bytes = original.as_bytes().to_vec();
            bytes.insert(at(*f), 0xFF);
            bytes
        }
        Nasty::Truncated { at: f } => original.as_bytes()[..at(*f)].to_vec(),
    }
}

/// Maze text nasties: one cell replaced by a nasty character, or a line cut or doubled.
fn apply_maze(original: &str, nasty: &Nasty) -> Vec<u8> {
    match nasty {
        Nasty::Value { index, value } => {
            let cells: Vec<usize> = original
                .lines()
                .scan(0, |off, l| {
                    let start = *off;
                    *off += l.len() + 1;
                    Some((start, l))
                })
                .filter(|(_, l)| !l.starts_with(';') && !l.starts_with("---"))
                .flat_map(|(s, l)| (0..l.len()).map(move |i| s + i))
                .collect();
            let at = cells[index % cells.len()];
            let with = [
                "x", "", " ", "\t", "S", "G", "#", ".", "---", "\n", "\n---\n", "é", "SS", ";", "..", "\r",
                "0",
            ][*value % 17];
            format!("{}{}{}", &original[..at], with, &original[at + 1..]).into_bytes()
        }
        other => apply(original, other),
    }
}

#[path = "nasty_input/readers.rs"]
mod readers;
use readers::{Reader, readers};

/// The bundled mazes, trajectories and gains, copied beside a scratch file: a mission names
/// them relative to itself.
fn with_mazes(dir: &Path) {
    for maze in [
        "maze-route.txt",
        "maze-3d.txt",
        "min_snap.toml",
        "aggressive_maze_corridors.toml",
        "min_snap_hoops.toml",
        "acceptance.toml",
    ] {
        std::fs::copy(bundled_data(maze), dir.join(maze)).unwrap();
    }
}

fn finite_text(text: &str) -> bool {
    !text.contains("NaN") && !text.contains("inf")
}

/// The first stretch of Rust debug text in what a program printed (issue 30's class 3: a stop
/// was printed as `Stopped { t: 4.078, reason: Contact { … } }`): a struct's `Name { field: `,
/// or `Some(`. A reader is owed a sentence with rounded numbers.
fn debug_text(text: &str) -> Option<String> {
    if let Some(i) = text.find("Some(") {
        return Some(text[i..].chars().take(60).collect());
    }
    let b = text.as_bytes();
    for (i, _) in text.match_indices(" { ") {
        let name_start = text[..i].rfind(|c: char| !c.is_alphanumeric() && c != '_').map_or(0, |j| j + 1);
        let name = &text[name_start..i];
        let field: String = text[i + 3..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        let after = i + 3 + field.len();
        if name.starts_with(|c: char| c.is_ascii_uppercase())
            && !field.is_empty()
            && field.starts_with(|c: char| c.is_ascii_lowercase())
            && b.get(after) == Some(&b':')
        {
            return Some(text[name_start..].chars().take(60).collect());
        }
    }
    None
}

fn check_reader(name: &str, file: &str, reader: Reader, cases: u32) -> Result<(), String> {
    let dir = common::scratch_dir(&format!("nasty_{}", name.replace(' ', "_")));
    with_mazes(&dir);
    let original = std::fs::read_to_string(bundled_data(file)).unwrap();
    let maze = file.ends_with(".txt");
    let mut runner = TestRunner::new(config(cases));
    let n = std::cell::Cell::new(0);
    let result = runner.run(&nasty_strategy(), |nasty| {
        n.set(n.get() + 1);
        let path: PathBuf = dir.join(format!("case{}.{}", n.get(), if maze { "txt" } else { "toml" }));
        let bytes = if maze { apply_maze(&original, &nasty) } else { apply(&original, &nasty) };
        std::fs::write(&path, &bytes).unwrap();
        let outcome = catch_unwind(AssertUnwindSafe(|| reader(&path)));
        let shown = String::from_utf8_lossy(&bytes);
        let outcome = match outcome {
            Ok(outcome) => outcome,
            Err(payload) => {
                let message = payload
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                if common::waiting_on(&message).is_some() {
                    // A class edition: the reader's program goes through a graded task still blank.
                    return Ok(());
                }
                return Err(TestCaseError::fail(format!(
                    "{name}: panicked ({message}) on {nasty:?}:\n{shown}"
                )));
            }
        };
        match outcome {
            Err(e) => prop_assert!(
                e.to_string().starts_with(&path.display().to_string()),
                "{name}: the error does not start with the file's path: {e}"
            ),
            Ok(Ok(answer)) => {
                prop_assert!(
                    finite_text(&answer),
                    "{name}: prints NaN or inf for {nasty:?}:\n{answer}\nfile:\n{shown}"
                );
                prop_assert!(
                    debug_text(&answer).is_none(),
                    "{name}: prints Rust debug text for {nasty:?}: `{}`",
                    debug_text(&answer).unwrap_or_default()
                );
            }
            Ok(Err(refusal)) => prop_assert!(finite_text(&refusal) || !refusal.is_empty()),
        }
        Ok(())
    });
    result.map_err(|e| format!("{name} ({file}): {e}"))
}

#[test]
fn debug_text_is_told_from_prose() {
    let stop = "no touchdown: Stopped { t: 4.078, reason: Contact { obstacle: \"the netting\" } }";
    assert!(debug_text(stop).is_some_and(|d| d.starts_with("Stopped { t:")), "a struct's Debug: {stop}");
    assert!(debug_text("largest gap Some(0.3)").is_some(), "an Option's Debug");
    for prose in
        ["a set { a, b } of cells", "the flight stopped at t = 4.08 s: it touched the netting", "{ x: 1 }"]
    {
        assert_eq!(debug_text(prose), None, "prose, not debug text: {prose}");
    }
}

#[test]
fn every_reader_survives_nasty_values() {
    let t0 = Instant::now();
    // Panics are caught and reported as failures; keep stderr readable.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let failures: Vec<String> = readers()
        .into_iter()
        .filter_map(|(name, file, reader, cases)| check_reader(name, file, reader, cases).err())
        .collect();
    std::panic::set_hook(hook);
    assert!(failures.is_empty(), "{} readers fail:\n{}", failures.len(), failures.join("\n\n"));
    eprintln!("readers: {:.1} s", t0.elapsed().as_secs_f64());
}

/// Issue 30, class 4: an array given one item more than its field takes is refused, naming the
/// field (or one whose length must match it), or changes the answer (a list of any length); it was
/// silently cut to its length
/// (`inertia = [3e-6, 3e-6, 1e-5, 1]` flew as the diagonal it started with). Every short inline
/// array of numbers (2 to 4 items: where the fixed lengths are) of every reader's bundled file
/// gets its last item repeated.
#[test]
fn an_extra_item_in_a_fixed_length_array_is_never_dropped() {
    let t0 = Instant::now();
    let array = regex_lite_array();
    let mut failures = Vec::new();
    let mut tried = 0;
    for (name, file, reader, _) in readers() {
        if file.ends_with(".txt") {
            continue;
        }
        let dir = common::scratch_dir(&format!("extra_item_{}", name.replace(' ', "_")));
        with_mazes(&dir);
        let original = std::fs::read_to_string(bundled_data(file)).unwrap();
        let path = dir.join(file);
        std::fs::write(&path, &original).unwrap();
        let Ok(Ok(answer)) = reader(&path) else { continue };
        for (line_no, line) in original.lines().enumerate() {
            let Some((start, end, last)) = array(line) else { continue };
            let longer = format!("{}, {last}{}", &line[..end], &line[end..]);
            let text: String = original
                .lines()
                .enumerate()
                .map(|(i, l)| if i == line_no { longer.clone() } else { l.to_string() } + "\n")
                .collect();
            std::fs::write(&path, text).unwrap();
            tried += 1;
            match reader(&path) {
                // Refused, naming a line and a field (this one, or one whose length must match it).
                Err(e) if e.line.is_some() && e.field.is_some() => {}
                Err(e) => failures
                    .push(format!("{name}: {file}:{}: refused without a line and field: {e}", line_no + 1)),
                Ok(Ok(changed)) if changed == answer => failures.push(format!(
                    "{name}: {file}:{}: `{}` with an extra item gives the same answer: the item was dropped",
                    line_no + 1,
                    line[start..].trim()
                )),
                Ok(_) => {}
            }
        }
    }
    assert!(tried > 20, "only {tried} arrays tried");
    assert!(failures.is_empty(), "{} arrays drop an extra item:\n{}", failures.len(), failures.join("\n"));
    eprintln!("extra items: {tried} arrays in {:.1} s", t0.elapsed().as_secs_f64());
}

/// Issue 30, class 5: a data file that names another (a maze, a trajectory, gains) and names
/// one that is missing is told at its own line and field, where the name to fix is; the message
/// named only the missing file. Every reader of the table is tried on every quoted `.toml` or
/// `.txt` name of its bundled file, so a new reader that names files inherits the check.
#[test]
fn a_missing_named_file_is_told_where_it_is_named() {
    let mut failures = Vec::new();
    let mut tried = 0;
    for (name, file, reader, _) in readers() {
        if file.ends_with(".txt") {
            continue;
        }
        let dir = common::scratch_dir(&format!("named_file_{}", name.replace(' ', "_")));
        with_mazes(&dir);
        let original = std::fs::read_to_string(bundled_data(file)).unwrap();
        let path = dir.join(file);
        for (line_no, line) in original.lines().enumerate() {
            let Some(value) =
                line.split('#').next().and_then(|code| code.split_once('=')).map(|(_, v)| v.trim())
            else {
                continue;
            };
            if !(value.starts_with('"') && (value.ends_with(".toml\"") || value.ends_with(".txt\""))) {
                continue;
            }
            let edited: String = original
                .lines()
                .enumerate()
                .map(|(i, l)| if i == line_no { l.replacen(value, "\"no-such-file.toml\"", 1) } else { l.to_string() } + "\n")
                .collect();
            std::fs::write(&path, edited).unwrap();
            tried += 1;
            let at = format!("{}:{}: field `", path.display(), line_no + 1);
            match reader(&path) {
                Err(e) if e.to_string().starts_with(&at) && e.to_string().contains("no-such-file.toml") => {}
                Err(e) => failures.push(format!("{name}: {file}:{}: {e}", line_no + 1)),
                Ok(_) => failures.push(format!("{name}: {file}:{}: a missing file was read", line_no + 1)),
            }
        }
    }
    assert!(tried >= 4, "only {tried} named files tried");
    assert!(failures.is_empty(), "{} named files told elsewhere:\n{}", failures.len(), failures.join("\n"));
    eprintln!("named files: {tried} names tried");
}

/// `key = [a, b(, c(, d))]` of numbers on one line: (where the value starts, where its `]` is,
/// the last item), for the test above.
fn regex_lite_array() -> impl Fn(&str) -> Option<(usize, usize, String)> {
    |line: &str| {
        let code = line.split('#').next().unwrap_or("");
        let eq = code.find('=')?;
        let open = eq + code[eq..].find('[')?;
        if code[eq + 1..open].trim() != "" {
            return None;
        }
        let close = open + code[open..].find(']')?;
        let items: Vec<&str> = code[open + 1..close].split(',').map(str::trim).collect();
        let numeric = items.iter().all(|i| i.parse::<f64>().is_ok());
        (numeric && (2..=4).contains(&items.len()))
            .then(|| (eq + 1, close, items[items.len() - 1].to_string()))
    }
}

/// Every example and the flag its data file goes through (`None`: it reads no file).
const EXAMPLES: &[(&str, Option<(&str, &str)>)] = &[
    ("acceptance", Some(("--data", "acceptance.toml"))),
    ("aggressive_maze", Some(("--data", "aggressive_maze.toml"))),
    ("airframes", Some(("--vehicle", "crazyflie.toml"))),
    ("attitude_step", Some(("--data", "attitude_step.toml"))),
    ("astar_trace", Some(("--graph", "course-graph.toml"))),
    ("bfs_trace", Some(("--graph", "course-graph.toml"))),
    ("bspline", Some(("--data", "bspline.toml"))),
    ("cascade_steps", Some(("--data", "cascade_steps.toml"))),
    ("dfs_trace", Some(("--graph", "course-graph.toml"))),
    ("dijkstra_trace", Some(("--graph", "course-graph.toml"))),
    ("euler_quaternion", Some(("--data", "euler_quaternion.toml"))),
    ("euler_rates", Some(("--data", "euler_rates.toml"))),
    ("flat_attitude", Some(("--data", "flat_attitude.toml"))),
    ("gimbal_lock", Some(("--data", "gimbal_lock.toml"))),
    ("greedy_trace", Some(("--graph", "course-graph.toml"))),
    ("heuristic_check", Some(("--graph", "course-graph.toml"))),
    ("hoops", Some(("--data", "hoops.toml"))),
    ("hover_linear", Some(("--data", "open_loop.toml"))),
    ("maze_2d", Some(("--maze", "maze-route.txt"))),
    ("maze_3d", Some(("--maze", "maze-3d.txt"))),
    ("maze_flight", Some(("--data", "maze_flight.toml"))),
    ("maze_flight_3d", Some(("--data", "maze_flight_3d.toml"))),
    ("min_snap", Some(("--data", "min_snap.toml"))),
    ("min_snap_hoops", Some(("--data", "min_snap_hoops.toml"))),
    ("mocap_calibration", Some(("--data", "mocap_calibration.toml"))),
    ("model_terms", Some(("--data", "model_terms.toml"))),
    ("onboard_vs_cascade", Some(("--data", "mocap_calibration.toml"))),
    ("op_counts", None),
    ("open_loop", Some(("--vehicle", "vehicle.toml"))),
    ("position_step", Some(("--data", "position_step.toml"))),
    ("quaternion_compose", Some(("--data", "quaternion_compose.toml"))),
    ("quintic", Some(("--data", "quintic.toml"))),
    ("search_scaling", None),
    ("thrust_pwm", Some(("--data", "thrust_pwm.toml"))),
    ("vector_to_vector", Some(("--data", "vector_to_vector.toml"))),
    ("ziegler_nichols", Some(("--data", "ziegler_nichols.toml"))),
    ("zxz_matrix", Some(("--data", "zxz_matrix.toml"))),
];

/// An example's run may take this long; past it, it is a hang.
const TIME_BOUND: Duration = Duration::from_secs(20);

/// Runs a built example binary, killing it past [`TIME_BOUND`]. `None` means it hung.
fn run_bounded(binary: &Path, args: &[&str]) -> Option<(Option<i32>, String, String)> {
    let mut child = Command::new(binary)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("example starts");
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let read_out = std::thread::spawn(move || {
        let mut s = Vec::new();
        std::io::Read::read_to_end(&mut out, &mut s).ok();
        s
    });
    let read_err = std::thread::spawn(move || {
        let mut s = Vec::new();
        std::io::Read::read_to_end(&mut err, &mut s).ok();
        s
    });
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = String::from_utf8_lossy(&read_out.join().unwrap()).into_owned();
            let err = String::from_utf8_lossy(&read_err.join().unwrap()).into_owned();
            return Some((status.code(), out, err));
        }
        if t0.elapsed() > TIME_BOUND {
            child.kill().ok();
            child.wait().ok();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A whole number far beyond any count an exercise needs (a degree, a number of samples or of
/// bisection steps): a count of this size must be refused, not run (a min-snap degree of 100000
/// ran with no end).
const HUGE_COUNT: &str = "1000000000";

/// The fixed nasty files every example is run on: the whole-file nasties; at the first, the
/// middle and the last number of its bundled file, NaN, 1e308 and -1e308; at the first, the middle
/// and the last whole number, [`HUGE_COUNT`].
fn example_cases(original: &str) -> Vec<(String, Vec<u8>)> {
    let mut cases = vec![
        ("empty".to_string(), apply(original, &Nasty::Empty)),
        ("bom".to_string(), apply(original, &Nasty::Bom)),
        ("not_utf8".to_string(), apply(original, &Nasty::NotUtf8 { at: 5_000 })),
        ("truncated".to_string(), apply(original, &Nasty::Truncated { at: 5_000 })),
    ];
    let n = numbers(original).len();
    for index in [0, n / 2, n.saturating_sub(1)] {
        for value in ["nan", "1e308", "-1e308"] {
            let value_index = NASTY.iter().position(|v| *v == value).unwrap();
            let nasty = Nasty::Value { index, value: value_index };
            cases.push((format!("{value}_at_{index}"), apply(original, &nasty)));
        }
    }
    let whole: Vec<_> = numbers(original)
        .into_iter()
        .filter(|r| original[r.clone()].bytes().all(|b| b.is_ascii_digit()))
        .collect();
    if !whole.is_empty() {
        let mut picks = vec![0, whole.len() / 2, whole.len() - 1];
        picks.dedup();
        for i in picks {
            let r = whole[i].clone();
            let text = format!("{}{HUGE_COUNT}{}", &original[..r.start], &original[r.end..]);
            cases.push((format!("huge_count_at_{i}"), text.into_bytes()));
        }
    }
    cases
}

/// A JSON trace an example wrote beside its figures (what the book's explorers replay) that does
/// not parse, if there is one.
fn unreadable_json(dir: &Path) -> Option<String> {
    let entries = std::fs::read_dir(dir).ok()?;
    for path in entries.filter_map(|e| e.ok()).map(|e| e.path()) {
        if path.extension().is_some_and(|x| x == "json") {
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            if serde_json::from_str::<serde_json::Value>(&text).is_err() {
                return Some(format!("{} is not JSON", path.display()));
            }
        }
    }
    None
}

#[test]
fn every_example_survives_nasty_files() {
    let t0 = Instant::now();
    let mut failures = Vec::new();
    for (example, data) in EXAMPLES {
        let binary = common::example_binary(example);
        let dir = common::scratch_dir(&format!("nasty_example_{example}"));
        with_mazes(&dir);
        let figures = dir.join("figures");
        let figures = figures.to_str().unwrap();
        let cases = match data {
            None => vec![(String::from("defaults"), None)],
            Some((flag, file)) => {
                let original = std::fs::read_to_string(bundled_data(file)).unwrap();
                let maze = file.ends_with(".txt");
                let mut cases: Vec<(String, Option<Vec<u8>>)> = if maze {
                    (0..6)
                        .map(|i| {
                            let nasty = Nasty::Value { index: i * 37, value: i * 3 };
                            (format!("cell_{i}"), Some(apply_maze(&original, &nasty)))
                        })
                        .collect()
                } else {
                    example_cases(&original).into_iter().map(|(n, b)| (n, Some(b))).collect()
                };
                if maze {
                    cases.push(("empty".into(), Some(Vec::new())));
                    cases.push(("bom".into(), Some(apply(&original, &Nasty::Bom))));
                }
                let _ = flag;
                cases
            }
        };
        for (case, bytes) in cases {
            let mut args = vec!["--figures", figures];
            let path =
                dir.join(format!("{case}.{}", data.map_or("toml", |d| d.1.rsplit('.').next().unwrap())));
            let path_text = path.to_str().unwrap().to_string();
            if let (Some((flag, _)), Some(bytes)) = (data, &bytes) {
                std::fs::write(&path, bytes).unwrap();
                args.extend([*flag, path_text.as_str()]);
            }
            match run_bounded(&binary, &args) {
                None => failures.push(format!("{example} {case}: no answer within {TIME_BOUND:?}")),
                Some((code, out, err)) => {
                    if err.contains("panicked") {
                        failures.push(format!("{example} {case}: panicked:\n{err}"));
                    } else if code != Some(0) && code != Some(2) {
                        failures.push(format!("{example} {case}: exit code {code:?}:\n{err}"));
                    } else if code == Some(0) && !finite_text(&out) {
                        failures.push(format!("{example} {case}: printed NaN or inf:\n{out}"));
                    } else if let Some(debug) = debug_text(&out).or_else(|| debug_text(&err)) {
                        failures.push(format!("{example} {case}: printed Rust debug text, `{debug}`"));
                    } else if code == Some(2) && !err.contains("error: ") {
                        failures.push(format!("{example} {case}: exit 2 without a message:\n{err}"));
                    }
                    if code == Some(0) {
                        failures.extend(
                            unreadable_json(Path::new(figures)).map(|e| format!("{example} {case}: {e}")),
                        );
                    }
                }
            }
        }
    }
    eprintln!("examples: {:.1} s", t0.elapsed().as_secs_f64());
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n\n"));
}

/// Values that replace a command-line number (issue 30's class 1: `--compare 0` panicked,
/// `--compare 18446744073709551615` overflowed a capacity, `--segment 1e300` printed 301 digits).
const NASTY_ARGUMENTS: &[&str] = &[
    "0",
    "-1",
    "-0",
    "nan",
    "inf",
    "-inf",
    "1e300",
    "1e-300",
    "18446744073709551615",
    "99999999999999999999",
    "seven",
    "",
];

/// The options of an example's `--help` that take a value other than a path: `--NAME <VALUE>`.
fn value_options(help: &str) -> Vec<String> {
    help.lines()
        .filter_map(|line| {
            let line = line.trim_start();
            let (flag, rest) = line.split_once(' ')?;
            let value = rest.strip_prefix('<')?.split('>').next()?;
            (flag.starts_with("--") && !matches!(value, "FILE" | "DIR" | "URI")).then(|| flag.to_string())
        })
        .collect()
}

/// Every option of every example that takes a number, fed each of [`NASTY_ARGUMENTS`]: the
/// options are read from the example's own `--help`, so a new option joins by itself. Each run
/// ends within the time bound with exit code 0 or 2 (a refusal says `error:` and prints the
/// value as a file would write it, never a number of more than 20 characters), and prints no
/// NaN, inf or Rust debug text.
#[test]
fn every_example_survives_nasty_command_line_numbers() {
    let mut failures = Vec::new();
    let mut tried = 0;
    for (example, _) in EXAMPLES {
        let binary = common::example_binary(example);
        let help = run_bounded(&binary, &["--help"]).map(|(_, out, _)| out).unwrap_or_default();
        let figures = common::scratch_dir(&format!("nasty_arguments_{example}")).join("figures");
        let figures = figures.to_str().unwrap();
        for option in value_options(&help) {
            for value in NASTY_ARGUMENTS {
                tried += 1;
                let case = format!("{example} {option} {value:?}");
                match run_bounded(&binary, &["--figures", figures, &option, value]) {
                    None => failures.push(format!("{case}: no answer within {TIME_BOUND:?}")),
                    Some((code, out, err)) => {
                        let long_number = err.split(|c: char| c.is_whitespace() || c == ',').any(|w| {
                            w.len() > 20 && w.chars().all(|c| c.is_ascii_digit() || c == '.' || c == '-')
                        });
                        if err.contains("panicked") {
                            failures.push(format!("{case}: panicked:\n{err}"));
                        } else if code != Some(0) && code != Some(2) {
                            failures.push(format!("{case}: exit code {code:?}:\n{err}"));
                        } else if code == Some(2) && !err.contains("error") {
                            failures.push(format!("{case}: exit 2 without a message:\n{err}"));
                        } else if long_number {
                            failures
                                .push(format!("{case}: the message prints a number digit by digit:\n{err}"));
                        } else if code == Some(0) && !finite_text(&out) {
                            failures.push(format!("{case}: printed NaN or inf:\n{out}"));
                        } else if let Some(debug) = debug_text(&out).or_else(|| debug_text(&err)) {
                            failures.push(format!("{case}: printed Rust debug text, `{debug}`"));
                        }
                    }
                }
            }
        }
    }
    assert!(tried > 0, "no example has an option that takes a number: the --help parsing is broken");
    assert!(failures.is_empty(), "{} of {tried} failures:\n{}", failures.len(), failures.join("\n\n"));
}

#[test]
fn value_options_are_read_from_help() {
    let help = "Options:\n      --data <FILE>    The data\n      --compare <DEGREE>  Degrees\n  \
                --segment <SEGMENT>  [s]\n      --dry-run    no value\n  -h, --help  Print help\n";
    assert_eq!(value_options(help), ["--compare", "--segment"]);
}

/// A data path that is not a regular file (issue 30's class 2): a FIFO blocked every reader for
/// ever, `/dev/zero` grew without end. Every example that reads a file refuses each at once, with
/// exit code 2 and a message saying what the path is.
#[test]
fn every_example_refuses_a_fifo_a_device_and_a_directory() {
    let mut failures = Vec::new();
    let dir = common::scratch_dir("nasty_not_regular");
    let fifo = dir.join("pipe.toml");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success(), "mkfifo");
    let fifo = fifo.to_str().unwrap().to_string();
    let folder = dir.to_str().unwrap().to_string();
    for (example, data) in EXAMPLES {
        let Some((flag, _)) = data else { continue };
        let binary = common::example_binary(example);
        for (path, what) in
            [(fifo.as_str(), "a FIFO"), ("/dev/zero", "a device"), (folder.as_str(), "a directory")]
        {
            match run_bounded(&binary, &[flag, path, "--figures", folder.as_str()]) {
                None => failures.push(format!("{example} {flag} {path}: no answer within {TIME_BOUND:?}")),
                Some((code, _, err)) => {
                    if code != Some(2) || !err.contains(what) || !err.contains("a regular file") {
                        failures.push(format!(
                            "{example} {flag} {path}: exit {code:?}, expected 2 and '{what}':\n{err}"
                        ));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n\n"));
}

/// `--figures` naming a file (issue 30, class 5) failed only after the answer was printed: every
/// example now refuses it first, with exit code 2 and nothing on stdout.
#[test]
fn every_example_refuses_a_file_as_its_figure_folder() {
    let mut failures = Vec::new();
    let file = common::scratch_dir("nasty_figures").join("not-a-folder.svg");
    std::fs::write(&file, "x").unwrap();
    let file = file.to_str().unwrap().to_string();
    for (example, _) in EXAMPLES {
        match run_bounded(&common::example_binary(example), &["--figures", file.as_str()]) {
            None => failures.push(format!("{example}: no answer within {TIME_BOUND:?}")),
            Some((code, out, err)) => {
                if code != Some(2) || !out.is_empty() || !err.contains("is not a folder") {
                    failures.push(format!("{example}: exit {code:?}, stdout {} bytes:\n{err}", out.len()));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n\n"));
}

/// Issue 30, class 5: a loop setting the closed-loop runner refuses (a log step longer than the
/// horizon, an integrator step that makes 10¹⁰ steps) was refused by the runner, in a message with
/// no file, line or field. Every example whose file has a `[loop]` now refuses both where they are
/// read: `FILE:LINE: field \`loop.NAME\``.
#[test]
fn every_loop_setting_the_runner_refuses_names_its_line() {
    let mut failures = Vec::new();
    let mut tried = 0;
    for (example, data) in EXAMPLES {
        let Some((flag, file)) = data else { continue };
        let original = std::fs::read_to_string(bundled_data(file)).unwrap();
        if !original.lines().any(|l| l.trim() == "[loop]") {
            continue;
        }
        let binary = common::example_binary(example);
        let dir = common::scratch_dir(&format!("loop_settings_{example}"));
        with_mazes(&dir);
        let figures = dir.join("figures");
        for (key, value) in [("log_step", "1e6"), ("integrator_step", "1e-9")] {
            let Some(line) = original.lines().position(|l| l.starts_with(&format!("{key} ="))) else {
                failures.push(format!("{example}: its file has a [loop] without `{key}`"));
                continue;
            };
            tried += 1;
            let text: Vec<String> = original
                .lines()
                .enumerate()
                .map(|(i, l)| if i == line { format!("{key} = {value}") } else { l.to_string() })
                .collect();
            let path = dir.join(format!("{key}.toml"));
            std::fs::write(&path, text.join("\n") + "\n").unwrap();
            let args = ["--figures", figures.to_str().unwrap(), flag, path.to_str().unwrap()];
            let expect = format!("{key}.toml:{}: field `loop.{key}`", line + 1);
            match run_bounded(&binary, &args) {
                None => failures.push(format!("{example} {key} = {value}: no answer within {TIME_BOUND:?}")),
                Some((code, _, err)) if code != Some(2) || !err.contains(&expect) => failures.push(format!(
                    "{example} {key} = {value}: exit {code:?}, expected `{expect}` in:\n{err}"
                )),
                Some(_) => {}
            }
        }
    }
    assert!(tried >= 10, "only {tried} loop settings tried: has [loop] moved?");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n\n"));
}
