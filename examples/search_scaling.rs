//! Report §4.8: how the cost of a grid search grows with the grid. Our A* (binary heap, arrays
//! indexed by cell) against the report's planner, whose open and closed lists are scanned in full
//! for every neighbour. Prints the work (expansions, list entries scanned), which is the same on
//! every machine; the figure adds the time measured on this run.
//!
//! ```text
//! cargo run --release --example search_scaling
//! ```

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use uas::cli;
use uas::search::{Planner, Scaling, connected_random_grid, run_planner, scaling_study};

/// Scaling of A* with the grid size, against the report's list-scanning planner.
#[derive(Parser)]
#[command(long_about = None)]
struct Args {
    #[command(flatten)]
    output: cli::FigureArgs,
}

const SIDES: [usize; 7] = [8, 16, 32, 64, 128, 256, 512];
const REPORT_MAX_SIDE: usize = 128;

/// Seconds per run of one planner, repeated until 20 ms have passed.
fn seconds_per_run(side: usize, planner: Planner) -> f64 {
    let g = connected_random_grid([side, side, 1], 30);
    let goal = g.cell(g.walls.len() - 1);
    let t0 = Instant::now();
    let mut runs = 0;
    while runs == 0 || t0.elapsed().as_secs_f64() < 0.02 {
        std::hint::black_box(run_planner(&g, [0, 0, 0], goal, planner));
        runs += 1;
    }
    t0.elapsed().as_secs_f64() / runs as f64
}

fn main() -> ExitCode {
    let _args = Args::parse();
    let args = _args;
    cli::run(|| -> Result<(), Box<dyn std::error::Error>> {
        // ANCHOR: main
        let rows = scaling_study(&SIDES, REPORT_MAX_SIDE);
        cli::print_answer(&Scaling(rows.clone()))?;
        // ANCHOR_END: main
        let cells = |side: usize| (side * side) as f64;
        let ours: Vec<(f64, f64)> = rows.iter().map(|r| (r.cells as f64, r.ours.expanded as f64)).collect();
        let theirs: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| r.report.as_ref().map(|p| (r.cells as f64, p.expanded as f64)))
            .collect();
        let scans: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| r.report.as_ref().map(|p| (r.cells as f64, p.scanned.unwrap_or(0) as f64)))
            .collect();
        let t_ours: Vec<(f64, f64)> =
            SIDES.iter().map(|&s| (cells(s), 1e3 * seconds_per_run(s, Planner::AStar))).collect();
        let t_report: Vec<(f64, f64)> = SIDES
            .iter()
            .filter(|&&s| s <= REPORT_MAX_SIDE)
            .map(|&s| (cells(s), 1e3 * seconds_per_run(s, Planner::ReportAStar)))
            .collect();
        let build = if cfg!(debug_assertions) { "debug build" } else { "release build" };
        let panels = vec![
            (
                "work [count]".to_string(),
                vec![
                    ("A* (ours): nodes expanded".to_string(), ours),
                    ("report: nodes expanded".to_string(), theirs),
                    ("report: list entries scanned".to_string(), scans),
                ],
            ),
            (
                format!("time per search [ms] ({build}, this machine)"),
                vec![("A* (ours)".to_string(), t_ours), ("report astar_3d (lists)".to_string(), t_report)],
            ),
        ];
        let path = args.output.figures.join("search_scaling.svg");
        uas::plot::draw_loglog(
            "Grid search cost against grid size (30 % walls)",
            "cells in the grid",
            &panels,
            &path,
        )?;
        cli::report_figure(&path);
        Ok(())
    })
}
