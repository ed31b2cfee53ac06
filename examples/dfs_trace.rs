//! Report §4.1: depth-first search on the course map, lowest or highest number first, traced step by
//! step from the start to the goal, the map figure with the path found, and the JSON trace the
//! book's step-through explorer replays.
//!
//! ```text
//! cargo run --example dfs_trace                        # lowest number first (§4.1.1)
//! cargo run --example dfs_trace -- --order highest     # highest number first (§4.1.2)
//! cargo run --example dfs_trace -- --graph my-map.toml # your own map
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::search::{Algorithm, Graph, Order, dfs_trace};

/// Trace a search on a graph (report Part IV) and draw the path on the map.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The map: a TOML file with `nodes`, `start`, `goal`, `[heuristic]`, `[[edge]]`
    /// and optionally `[position]` (see examples/data/course-graph.toml).
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("course-graph.toml"))]
    graph: PathBuf,
    /// Which successor to stack on top: the lowest-numbered or the highest-numbered.
    #[arg(long, value_enum, default_value_t = Which::Lowest)]
    order: Which,
    #[command(flatten)]
    output: cli::FigureArgs,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Which {
    Lowest,
    Highest,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let graph = Graph::load(&args.graph)?;
        let order = match args.order {
            Which::Lowest => Order::Lowest,
            Which::Highest => Order::Highest,
        };
        let traced = dfs_trace(&graph, order);
        cli::print_answer(&traced)?;
        // ANCHOR_END: main
        // The figure shows both orders side by side, whichever one was printed.
        let (low, high) = (dfs_trace(&graph, Order::Lowest), dfs_trace(&graph, Order::Highest));
        let panels = [(Algorithm::DfsLowest.short(), &low), (Algorithm::DfsHighest.short(), &high)];
        let path = args.output.figures.join("dfs_trace.svg");
        if uas::plot::search::draw_graph_paths(
            &graph,
            &panels,
            "Depth-first search, lowest and highest number first (report §4.1)",
            &path,
        )? {
            cli::report_figure(&path);
        }
        // The explorer replays the order printed (pinned as dfs_trace[_highest].json.snap).
        let json = match args.order {
            Which::Lowest => "dfs_trace.json",
            Which::Highest => "dfs_trace_highest.json",
        };
        cli::write_json(&args.output.path(json), &uas::plot::explorer::graph_replay(&graph, &traced))?;
        Ok(())
    })
}
