//! Report §4.7–4.8 in 3D: greedy best-first and A* on a 6-connected maze from corner to
//! corner, next to the report's own planners, with each layer and the paths drawn.
//!
//! ```text
//! cargo run --example maze_3d
//! cargo run --example maze_3d -- --maze my-maze.txt --start 0,0,0 --goal 3,5,0
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use uas::cli;
use uas::search::{Grid, GridError, Planner, compare_planners};

/// Run greedy best-first and A* (ours and the report's) on a grid maze.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    /// The maze, in the text format of the Path-planning chapter ('.', '#', 'S', 'G'; layers
    /// separated by '---').
    #[arg(long, value_name = "FILE", default_value_os_t = cli::bundled_data("maze-3d.txt"))]
    maze: PathBuf,
    /// Start cell x,y or x,y,z (default: the file's 'S').
    #[arg(long, value_name = "X,Y[,Z]", value_parser = parse_cell, allow_hyphen_values = true)]
    start: Option<[i64; 3]>,
    /// Goal cell x,y or x,y,z (default: the file's 'G').
    #[arg(long, value_name = "X,Y[,Z]", value_parser = parse_cell, allow_hyphen_values = true)]
    goal: Option<[i64; 3]>,
    /// Folder for the figure maze_3d.svg.
    #[arg(long, value_name = "DIR", default_value_os_t = cli::default_figure_dir())]
    figures: PathBuf,
}

fn parse_cell(text: &str) -> Result<[i64; 3], String> {
    let parts: Result<Vec<i64>, _> = text.split(',').map(|p| p.trim().parse::<i64>()).collect();
    match parts.map_err(|e| e.to_string())?.as_slice() {
        [x, y] => Ok([*x, *y, 0]),
        [x, y, z] => Ok([*x, *y, *z]),
        _ => Err(format!("expected x,y or x,y,z (whole numbers), found {text:?}")),
    }
}

fn main() -> ExitCode {
    let args = Args::parse();
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let mut grid = Grid::load(&args.maze)?;
        let as_signed = |c: [usize; 3]| c.map(|v| v as i64);
        let start = args
            .start
            .or(grid.start.map(as_signed))
            .ok_or(GridError::Missing { which: "start", mark: 'S' })?;
        let goal =
            args.goal.or(grid.goal.map(as_signed)).ok_or(GridError::Missing { which: "goal", mark: 'G' })?;
        let comparison = compare_planners(&grid, start, goal)?;
        print!("{comparison}");
        // ANCHOR_END: main
        (grid.start, grid.goal) = (Some(comparison.start), Some(comparison.goal));
        let runs: Vec<(&str, Option<&[usize]>)> = comparison
            .runs
            .iter()
            .filter(|r| r.planner != Planner::ReportGreedy)
            .map(|r| (r.planner.label(), r.path.as_deref()))
            .collect();
        let path = args.figures.join("maze_3d.svg");
        let title = if grid.nz == 1 {
            "2D maze: greedy, A* and the report's A* variant"
        } else {
            "3D maze, corner to corner, layer by layer"
        };
        uas::plot::search::draw_maze(&grid, &runs, title, &path)?;
        cli::report_figure(&path);
        Ok(())
    })
}
