//! Minimum-snap QPs, set-up included (building the matrices, clarabel's set-up and solve):
//! the report's §6.4 maze (3 segments) and a 10-segment, 3-axis, degree-7 zigzag
//! (`benches/min_snap_ten.toml`).
//!
//! `cargo bench --bench trajectory`; `python3 benches/min_snap_vs_casadi.py` runs this and the
//! same QPs with CasADi's qpOASES in the same run, and records the table for the book.

use divan::black_box;
use uas::trajectory::{MinSnapFile, MinSnapProblem, min_snap};

fn load(path: std::path::PathBuf) -> MinSnapProblem {
    MinSnapFile::load(path).expect("benchmark data is valid").problem
}

/// Read once: the timings are of the QP, not of reading the data files.
fn problems() -> &'static (MinSnapProblem, MinSnapProblem) {
    static DATA: std::sync::OnceLock<(MinSnapProblem, MinSnapProblem)> = std::sync::OnceLock::new();
    DATA.get_or_init(|| {
        let root = uas::cli::project_root();
        (load(uas::cli::bundled_data("min_snap.toml")), load(root.join("benches").join("min_snap_ten.toml")))
    })
}

// ANCHOR: bench
#[divan::bench]
fn maze_3_segments() -> f64 {
    let (t, _) = min_snap(black_box(&problems().0)).expect("solves");
    t.coefficients[0][0][3]
}

#[divan::bench]
fn zigzag_10_segments() -> f64 {
    let (t, _) = min_snap(black_box(&problems().1)).expect("solves");
    t.coefficients[0][0][3]
}
// ANCHOR_END: bench

fn main() {
    divan::main();
}
