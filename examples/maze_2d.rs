//! Report §4.7–4.8 and the route of §6.1 / §8.2.2: greedy best-first and A* on a 2D maze
//! (4-connected), next to the report's own planners, with the maze and the paths drawn, and the
//! step-by-step JSON the book's maze explorer replays.
//!
//! ```text
//! cargo run --example maze_2d
//! cargo run --example maze_2d -- --maze my-maze.txt --start 0,0,0 --goal 3,5,0
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::search::{Grid, compare_planners, endpoints, parse_cell};

/// Run greedy best-first and A* (ours and the report's) on a grid maze.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The maze, in the text format of the Path-planning chapter ('.', '#', 'S', 'G'; layers
    /// separated by '---').
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("maze-route.txt"))]
    maze: PathBuf,
    /// Start cell x,y or x,y,z (default: the file's 'S').
    #[arg(long, value_name = "X,Y[,Z]", value_parser = parse_cell, allow_hyphen_values = true)]
    start: Option<[i64; 3]>,
    /// Goal cell x,y or x,y,z (default: the file's 'G').
    #[arg(long, value_name = "X,Y[,Z]", value_parser = parse_cell, allow_hyphen_values = true)]
    goal: Option<[i64; 3]>,
    #[command(flatten)]
    output: cli::FigureArgs,
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let grid = Grid::load(&args.maze)?;
        let (start, goal) = endpoints(&grid, args.start, args.goal)?;
        let comparison = compare_planners(&grid, start, goal)?;
        cli::print_answer(&comparison)?;
        // ANCHOR_END: main
        let path = args.output.figures.join("maze_2d.svg");
        uas::plot::search::draw_maze_comparison(&grid, &comparison, &path)?;
        cli::report_figure(&path);
        // The book's maze explorer replays this JSON (pinned as maze_2d.json.snap); a 3D maze has none.
        if let Some(replay) = uas::plot::explorer::maze_replay(&grid, &comparison) {
            cli::write_json(&args.output.path("maze_2d.json"), &replay)?;
        }
        Ok(())
    })
}
