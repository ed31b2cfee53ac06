//! What every example program shares: where the bundled data and the figures live, and how a
//! failure ends the program (one clear message on stderr, exit code 2, never a panic).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit code of an example given bad input (the same code clap uses for a bad argument).
pub const EXIT_BAD_INPUT: u8 = 2;

// Where the bundled data is: the library's own (data.rs); the examples name it from here.
pub use crate::data::{bundled_data, project_root};

/// Where figures go unless `--figures DIR` says otherwise: `target/figures/`, so that running an
/// example by hand, with data of your own, never puts a figure into the book beside an answer
/// it does not show. The book's figures are drawn by `scripts/book.sh` (and the check command)
/// from the bundled data, into `book/src/figures/`.
pub fn default_figure_dir() -> PathBuf {
    project_root().join("target").join("figures")
}

/// The argument every example shares: where its figures go. Flattened into each example's own
/// arguments (`#[command(flatten)]`), so the option, its default and its help are written once.
#[derive(Debug, Clone, clap::Args)]
pub struct FigureArgs {
    /// Folder for the figures this program draws, each named after the program (default:
    /// target/figures/ in the project).
    #[arg(long, value_name = "DIR", default_value_os_t = default_figure_dir(), value_parser = figure_folder)]
    pub figures: PathBuf,
}

/// `--figures` checked before any work: a folder, or one that can be made. A path to a file
/// failed only after the answer was printed; now it is refused first (exit code 2).
fn figure_folder(value: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(value);
    if path.exists() && !path.is_dir() {
        return Err(format!(
            "{value} is not a folder: expected a folder for the figures (it is made if missing)"
        ));
    }
    std::fs::create_dir_all(&path)
        .map_err(|e| format!("cannot make the folder {value} for the figures ({e})"))?;
    Ok(path)
}

/// An output file's path checked before any work (`value_parser = cli::output_file`): not a
/// folder, not a device, in a folder that exists, and writable. `--responses` pointing at a
/// folder or at /dev/full failed only after the whole answer was printed (issue 30, class 5).
pub fn output_file(value: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(value);
    if let Ok(meta) = std::fs::metadata(&path) {
        if meta.is_dir() {
            return Err(format!("{value} is a folder: expected the name of a file to write"));
        }
        if !meta.is_file() {
            return Err(format!(
                "{value} is not a regular file (a device or a pipe?): expected a file to write"
            ));
        }
    }
    let folder = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !folder.is_dir() {
        return Err(format!(
            "the folder {} does not exist: make it first, or write elsewhere",
            folder.display()
        ));
    }
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(&path)
        .map_err(|e| format!("cannot write {value} ({e})"))?;
    Ok(path)
}

/// The arguments every mission of the Simulation chapter shares: the cascade's gains and the
/// vehicle (the maze simulator's), flattened like [`FigureArgs`].
#[derive(Debug, Clone, clap::Args)]
pub struct MissionArgs {
    /// The controller's gains.
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("maze-cascade.toml"))]
    pub controller: PathBuf,
    /// The vehicle.
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("maze-vehicle.toml"))]
    pub vehicle: PathBuf,
}

/// The inputs of a flight of the lab's Crazyflie, shared by the Hardware chapter's `crazyflie`
/// and `onboard_vs_cascade` so that both take the same names, defaults and bounds.
#[derive(Debug, Clone, clap::Args)]
pub struct FlightArgs {
    /// The calibration and route (§7.1).
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("mocap_calibration.toml"))]
    pub data: PathBuf,
    /// Our cascade's gains and loop settings (§7.2).
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("acceptance.toml"))]
    pub gains: PathBuf,
    /// The firmware's thrust map (§7.2).
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("thrust_pwm.toml"))]
    pub thrust: PathBuf,
    /// The aircraft.
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("crazyflie-with-markers.toml"))]
    pub vehicle: PathBuf,
    /// The flight area (the cage), the take-off and the landing.
    #[arg(long, value_name = "FILE", default_value_os_t = bundled_data("flight_plan.toml"))]
    pub plan: PathBuf,
    /// [s] spent on each waypoint (0.5 to 60).
    #[arg(long, default_value_t = 3.0)]
    pub segment: f64,
    /// [Hz] of the attitude setpoints (above 2, at most 500: the firmware's bounds).
    #[arg(long, default_value_t = 50.0)]
    pub rate: f64,
}

impl FlightArgs {
    /// The bounds of `--segment` and `--rate`, checked before any file is read.
    pub fn check(&self) -> Result<(), String> {
        if let Some(problem) = crate::hardware::wire::setpoint_rate_problem(self.rate) {
            return Err(problem);
        }
        if !(self.segment >= 0.5 && self.segment <= 60.0) {
            return Err(format!(
                "expected --segment from 0.5 to 60 s, found {}",
                crate::data::shown(self.segment)
            ));
        }
        Ok(())
    }
}

impl FigureArgs {
    /// Where the figure `file` goes.
    pub fn path(&self, file: &str) -> PathBuf {
        self.figures.join(file)
    }
}

/// Runs an example's body. An `Err` prints `error: …` and a hint, and exits with code 2. Output
/// piped into a reader that stops early (`cargo run --example dfs_trace | head`) ends the program
/// quietly, as `head` users expect, instead of a panic about a broken pipe.
pub fn run<E: std::fmt::Display>(body: impl FnOnce() -> Result<(), E>) -> ExitCode {
    quiet_on_broken_pipe();
    crate::progress::enable();
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            eprintln!("(fix the input, or run with --help to see what the program takes)");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

/// Prints an example's answer on stdout, once it is known to hold no NaN and no infinity: the
/// one check every program's output goes through, whatever computed it. Inputs are checked where
/// they are read, but a combination of sound values can still overflow (a huge gain times a huge
/// time); then the program stops with exit code 2 and says which line of its answer went wrong,
/// instead of printing `NaN` as if it were a result.
pub fn print_answer(answer: &impl std::fmt::Display) -> Result<(), NotFinite> {
    let text = answer.to_string();
    if let Some((line, content)) = first_not_finite(&text) {
        return Err(NotFinite { line, content: content.trim().to_string() });
    }
    print!("{text}");
    Ok(())
}

/// An answer that holds NaN or an infinity, refused by [`print_answer`].
#[derive(Debug, Clone, PartialEq)]
pub struct NotFinite {
    /// The line of the answer (from 1).
    pub line: usize,
    /// What that line reads.
    pub content: String,
}

impl std::fmt::Display for NotFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the answer is not a finite number at line {} of the output (`{}`): the input drives a computation beyond what double precision holds; use less extreme values in the data file",
            self.line, self.content
        )
    }
}

impl std::error::Error for NotFinite {}

/// The first line (numbered from 1) of `text` that prints a NaN or an infinity, as Rust formats
/// them (`NaN`, `inf`, `-inf`), as a word of its own.
pub fn first_not_finite(text: &str) -> Option<(usize, &str)> {
    text.lines().enumerate().find_map(|(i, line)| crate::data::not_finite_word(line).map(|_| (i + 1, line)))
}

/// Prints where a figure was written, on stderr so stdout stays exactly the pinned answer.
pub fn report_figure(path: &Path) {
    let shown = path.strip_prefix(project_root()).unwrap_or(path);
    eprintln!("figure written to {}", shown.display());
}

/// Writes a result as rounded JSON ([`to_rounded_json`](crate::fixed::to_rounded_json), the
/// form its snapshot pins) beside the figures, and says where on stderr: stdout stays the answer.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), std::io::Error> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let text =
        serde_json::to_string_pretty(&crate::fixed::to_rounded_json(value)).expect("JSON values print");
    std::fs::write(path, text + "\n")
        .map_err(|e| std::io::Error::new(e.kind(), format!("{}: cannot write: {e}", path.display())))?;
    let shown = path.strip_prefix(project_root()).unwrap_or(path);
    eprintln!("trace written to {}", shown.display());
    Ok(())
}

/// `print!` panics when stdout is a closed pipe; that is the reader's choice, not an error.
fn quiet_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.contains("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(0);
        }
        default(info);
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_answer_with_nan_or_inf_is_refused_with_its_line() {
        assert_eq!(first_not_finite("a = 1.000\nb = 2.5\n"), None);
        assert_eq!(first_not_finite("a = 1.000\nz = NaN m\n"), Some((2, "z = NaN m")));
        assert_eq!(first_not_finite("x   -inf  y"), Some((1, "x   -inf  y")));
        assert_eq!(first_not_finite("peak at 1e5, inflow, Infeasible corridor"), None);
        let e = print_answer(&"cost 1.0\ncost inf\n").unwrap_err();
        assert_eq!((e.line, e.content.as_str()), (2, "cost inf"));
        assert!(e.to_string().contains("line 2 of the output (`cost inf`)"), "{e}");
    }
}
