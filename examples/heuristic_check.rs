//! Report §4.5–4.6: is the course heuristic admissible and consistent? Compares h(n) with the
//! true remaining cost h*(n) at every node and checks h(u) ≤ c(u, v) + h(v) on every edge; draws
//! the map with every algorithm's path.
//!
//! ```text
//! cargo run --example heuristic_check
//! cargo run --example heuristic_check -- --graph my-map.toml
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::search::{Algorithm, Graph, check_heuristic, trace};

/// Check a map's heuristic for admissibility and consistency.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The map (see examples/data/course-graph.toml).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("course-graph.toml"))]
    graph: PathBuf,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let graph = Graph::load(&args.graph)?;
        cli::print_answer(&check_heuristic(&graph))?;
        // ANCHOR_END: main
        let traces: Vec<_> = Algorithm::ALL.iter().map(|&a| (a.short(), trace(&graph, a))).collect();
        let panels: Vec<(&str, &uas::search::Trace)> = traces.iter().map(|(n, t)| (*n, t)).collect();
        let path = args.output.figures.join("heuristic_check.svg");
        if uas::plot::search::draw_graph_paths(
            &graph,
            &panels,
            "The course map (assumed layout): the path each search finds",
            &path,
        )? {
            cli::report_figure(&path);
        }
        Ok(())
    })
}
