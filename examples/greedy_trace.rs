//! Report §4.4: greedy best-first search on the course map, traced step by
//! step from the start to the goal, the map figure with the path found, and the JSON trace the
//! book's step-through explorer replays.
//!
//! ```text
//! cargo run --example greedy_trace                        # the course map
//! cargo run --example greedy_trace -- --graph my-map.toml  # your own map
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::search::{Graph, greedy_trace};

/// Trace a search on a graph (report Part IV) and draw the path on the map.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The map: a TOML file with `nodes`, `start`, `goal`, `[heuristic]`, `[[edge]]`
    /// and optionally `[position]` (see examples/data/course-graph.toml).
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
        let traced = greedy_trace(&graph);
        cli::print_answer(&traced)?;
        // ANCHOR_END: main
        let path = args.output.figures.join("greedy_trace.svg");
        if uas::plot::search::draw_trace(&graph, traced.algorithm, &traced, &path)? {
            cli::report_figure(&path);
        }
        // The step-through explorer of the book replays this JSON (pinned as greedy_trace.json.snap).
        let replay = uas::plot::explorer::graph_replay(&graph, &traced);
        cli::write_json(&args.output.path("greedy_trace.json"), &replay)?;
        Ok(())
    })
}
