//! What every example program shares: where the bundled data and the figures live, and how a
//! failure ends the program (one clear message on stderr, exit code 2, never a panic).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Exit code of an example given bad input (the same code clap uses for a bad argument).
pub const EXIT_BAD_INPUT: u8 = 2;

/// The crate's root folder, so `cargo run --example X` finds its data from any directory.
pub fn project_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A bundled exercise input: `examples/data/<name>`.
pub fn bundled_data(name: &str) -> PathBuf {
    project_root().join("examples").join("data").join(name)
}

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
    #[arg(long, value_name = "DIR", default_value_os_t = default_figure_dir())]
    pub figures: PathBuf,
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
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            eprintln!("(fix the input, or run with --help to see what the program takes)");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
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
