//! A progress line on stderr for a computation that runs long: an integration with a tight
//! tolerance or a stiff airframe can take minutes, and a program that prints nothing for minutes
//! looks hung. Quiet for the first seconds (every bundled exercise finishes before), then a line
//! about once a second (every five when stderr is not a terminal). stdout, the pinned answer, is
//! never touched, and nothing is shown unless a program turned it on ([`enable`], which
//! `cli::run` does): tests and other users of the library see nothing.

use std::io::{IsTerminal, Write};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

static ENABLED: AtomicBool = AtomicBool::new(false);

/// Turns progress lines on for this program.
pub fn enable() {
    ENABLED.store(true, Ordering::Relaxed);
}

/// How long a computation stays quiet: 2 s, or `UAS_PROGRESS_AFTER` seconds (a test sets 0).
fn quiet_for() -> Duration {
    static AFTER: OnceLock<Duration> = OnceLock::new();
    *AFTER.get_or_init(|| {
        let seconds = std::env::var("UAS_PROGRESS_AFTER").ok().and_then(|s| s.parse::<f64>().ok());
        Duration::from_secs_f64(seconds.filter(|s| s.is_finite() && *s >= 0.0).unwrap_or(2.0))
    })
}

/// Looks at the clock only every this many calls: a step of an integrator is far cheaper than
/// reading the time.
const CALLS_PER_LOOK: u32 = 256;

/// The progress of one computation, from 0 to a known total (simulated seconds, steps, …).
pub struct Progress {
    what: &'static str,
    unit: &'static str,
    started: Instant,
    next: Duration,
    calls: u32,
    shown: bool,
}

impl Progress {
    /// A computation called `what` (“integrating”), counted in `unit` (“s”).
    pub fn new(what: &'static str, unit: &'static str) -> Self {
        Self { what, unit, started: Instant::now(), next: quiet_for(), calls: 0, shown: false }
    }

    /// `done` of `total` so far; shows a line when one is due.
    #[inline]
    pub fn at(&mut self, done: f64, total: f64) {
        self.calls = self.calls.wrapping_add(1);
        if self.calls % CALLS_PER_LOOK == 0 && ENABLED.load(Ordering::Relaxed) {
            self.look(done, total);
        }
    }

    #[cold]
    fn look(&mut self, done: f64, total: f64) {
        let elapsed = self.started.elapsed();
        if elapsed < self.next {
            return;
        }
        let terminal = std::io::stderr().is_terminal();
        self.next = elapsed + Duration::from_secs(if terminal { 1 } else { 5 });
        self.shown = true;
        let line = line(self.what, self.unit, done, total, elapsed);
        let mut err = std::io::stderr().lock();
        // A line that cannot be shown is no reason to stop the computation.
        let _ = if terminal { write!(err, "\r{line}   ") } else { writeln!(err, "{line}") };
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if self.shown {
            let end = if std::io::stderr().is_terminal() { "\n" } else { "" };
            eprintln!("{end}  {}: done after {:.1} s", self.what, self.started.elapsed().as_secs_f64());
        }
    }
}

/// The progress line: `  integrating: 3.21 of 10.00 s (32 %), 4.0 s so far`.
fn line(what: &str, unit: &str, done: f64, total: f64, elapsed: Duration) -> String {
    let percent = if total > 0.0 { (100.0 * done / total).clamp(0.0, 100.0) } else { 0.0 };
    format!(
        "  {what}: {} of {} {unit} ({percent:.0} %), {:.1} s so far",
        short(done),
        short(total),
        elapsed.as_secs_f64()
    )
}

/// Two decimals, or three significant digits for values that two decimals would show as 0.00
/// (a stiff airframe's horizon is milliseconds).
fn short(v: f64) -> String {
    if v == 0.0 || (0.01..1e5).contains(&v.abs()) { format!("{v:.2}") } else { format!("{v:.2e}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_says_how_far_and_how_long() {
        let l = line("integrating", "s", 3.21, 10.0, Duration::from_millis(4000));
        assert_eq!(l, "  integrating: 3.21 of 10.00 s (32 %), 4.0 s so far");
        assert!(line("x", "s", 1.0, 0.0, Duration::ZERO).contains("(0 %)"));
        let stiff = line("integrating", "s", 1.2e-4, 3.1e-3, Duration::from_secs(7));
        assert_eq!(stiff, "  integrating: 1.20e-4 of 3.10e-3 s (4 %), 7.0 s so far");
    }
}
