//! The named checks of every task of `exercises.toml`: small inputs worked by hand, each
//! assertion saying what the task asks in the task's own terms, so that a student's wrong
//! function first hears what is wrong, not a diff of a whole study. One module per chapter
//! (`tests/tasks/CHAPTER.rs`), one module per task inside it, named as the task:
//! `cargo test --test tasks pid_update::` runs the checks of `pid_update`, and
//! `scripts/task.sh check pid_update` reads them. The library's own functions pass every check;
//! the stub proof shows that each task's stub fails them.

#[path = "tasks/control.rs"]
mod control;
#[path = "tasks/hardware.rs"]
mod hardware;
#[path = "tasks/model.rs"]
mod model;
#[path = "tasks/rotation.rs"]
mod rotation;
#[path = "tasks/search.rs"]
mod search;
#[path = "tasks/simulation.rs"]
mod simulation;
#[path = "tasks/trajectory.rs"]
mod trajectory;

/// `got` within `tol` of `want`, or a failure naming the quantity in the task's words.
#[track_caller]
fn close(got: f64, want: f64, tol: f64, what: &str) {
    let within = if tol == 0.0 { "exactly".to_string() } else { format!("within {tol:e}") };
    assert!((got - want).abs() <= tol, "{what}: got {}, expected {} ({within})", short(got), short(want));
}

/// A number as a reader writes it: at most 9 decimals, no trailing zeros (0.2, not 0.20000000000000018).
fn short(v: f64) -> String {
    let s = format!("{v:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}
