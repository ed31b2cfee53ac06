//! What the book's step-through explorers replay: a search trace with everything a page shows at
//! each step already computed here (closed set, terminal nodes, the rows of the text trace), and
//! the layout the figures draw the map with. The page holds no search logic and no layout logic:
//! it draws these numbers, so it cannot disagree with the pinned answer.

use serde::Serialize;

use crate::search::engine::{FrontierEntry, SearchResult, Step};
use crate::search::maze::PlannerTrace;
use crate::search::{Graph, Grid, MazeComparison, Planner, Trace};

use super::search::{MapLayout, map_layout};

/// One traced search on the course map, ready for the explorer (see [`graph_replay`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GraphReplay {
    /// The heading of the text trace (its first line starts with it).
    pub title: &'static str,
    /// Node names, by node number.
    pub names: Vec<String>,
    /// h at each node, as the text shows it.
    #[serde(serialize_with = "crate::fixed::shown::one_each")]
    pub heuristic: Vec<f64>,
    /// The start node.
    pub start: usize,
    /// The goal node.
    pub goal: usize,
    /// "stack", "queue" or "open list".
    pub container: &'static str,
    /// "layer", "g", "h" or "f".
    pub value_name: &'static str,
    /// The frontier before the first step: the start alone, with its value.
    pub initial_frontier: Vec<FrontierEntry>,
    /// Every step, with its bookkeeping.
    pub steps: Vec<ReplayStep>,
    /// The path found and the counts.
    pub result: SearchResult,
    /// The lines (1-based, first and last) of the text trace's closing summary.
    pub summary_lines: (usize, usize),
    /// The map as the figures draw it; `None` when the data has no positions.
    pub layout: Option<MapLayout>,
}

/// One step as the explorer shows it: the trace's step, the closed set and terminal nodes after
/// it, and where the step's block sits in the text trace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayStep {
    /// The step as the search recorded it.
    #[serde(flatten)]
    pub step: Step,
    /// Expanded nodes with their parents, in the order they were closed.
    pub closed: Vec<(usize, Option<usize>)>,
    /// Expanded nodes that added nothing to the frontier.
    pub terminal: Vec<usize>,
    /// The step's block in the text trace: first and last line, 1-based.
    pub lines: (usize, usize),
}

/// The replay of `trace` on `graph`: the JSON the search examples write and the book inlines.
pub fn graph_replay(graph: &Graph, trace: &Trace) -> GraphReplay {
    let (lines, summary_lines) = trace.text_lines();
    let steps = trace
        .steps
        .iter()
        .zip(trace.bookkeeping())
        .zip(lines)
        .map(|((step, book), lines)| ReplayStep {
            step: step.clone(),
            closed: book.closed,
            terminal: book.terminal,
            lines,
        })
        .collect();
    // The search takes the start first, so the first step holds its frontier value.
    let initial_frontier = trace
        .steps
        .first()
        .map(|s| FrontierEntry { node: s.node, parent: None, value: s.value })
        .into_iter()
        .collect();
    GraphReplay {
        title: trace.algorithm.title(),
        names: trace.names.clone(),
        heuristic: trace.heuristic.clone(),
        start: trace.start,
        goal: trace.goal,
        container: trace.container,
        value_name: trace.value_name,
        initial_frontier,
        steps,
        result: trace.result.clone(),
        summary_lines,
        layout: map_layout(graph),
    }
}

/// The planners the maze explorer steps through side by side: greedy, A* and the report's "A*".
pub const MAZE_PLANNERS: [Planner; 3] = [Planner::Greedy, Planner::AStar, Planner::ReportAStar];

/// A planner comparison on a 2D maze, step by step (see [`maze_replay`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MazeReplay {
    /// Cells along x and y (a 2D maze: one layer).
    pub dims: [usize; 2],
    /// The rows of the maze from y = ny − 1 at the top to y = 0, `#` a wall, `.` free.
    pub rows: Vec<String>,
    /// The start cell (grid index: x + nx·y).
    pub start: usize,
    /// The goal cell.
    pub goal: usize,
    /// One run per planner of [`MAZE_PLANNERS`], with its label.
    pub runs: Vec<LabelledRun>,
}

/// One planner's steps and the name the tables give it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LabelledRun {
    /// As the comparison table names the planner.
    pub label: &'static str,
    /// The steps.
    #[serde(flatten)]
    pub trace: PlannerTrace,
}

/// The replay of the maze explorer; `None` for a 3D maze (the explorer draws one layer).
pub fn maze_replay(grid: &Grid, comparison: &MazeComparison) -> Option<MazeReplay> {
    if grid.nz != 1 {
        return None;
    }
    let rows = (0..grid.ny)
        .rev()
        .map(|y| (0..grid.nx).map(|x| if grid.is_wall([x, y, 0]) { '#' } else { '.' }).collect())
        .collect();
    let runs = MAZE_PLANNERS
        .iter()
        .map(|&p| LabelledRun {
            label: p.label(),
            trace: crate::search::maze::trace_planner(grid, comparison.start, comparison.goal, p),
        })
        .collect();
    Some(MazeReplay {
        dims: [grid.nx, grid.ny],
        rows,
        start: grid.index(comparison.start),
        goal: grid.index(comparison.goal),
        runs,
    })
}
