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

/// One case of the B-spline explorer (report §5.2): a degree and knot vector, the recursion tree
/// of every basis function as the answer prints it, and each function the trees name, sampled
/// for the plot. The page steps through `rows` and draws the sampled values: no recursion in it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BSplineCase {
    /// How the page names the case.
    pub label: String,
    /// The degree p (order p + 1).
    pub degree: usize,
    /// The knot vector.
    pub knots: Vec<f64>,
    /// Where the functions are sampled: evenly over the whole knot vector.
    pub u: Vec<f64>,
    /// Every tree's rows, tree after tree, each with its caption.
    pub rows: Vec<BSplineRow>,
    /// B_{k,d}(u) at each `u`, keyed "k,d", for every function a row names.
    pub functions: std::collections::BTreeMap<String, Vec<f64>>,
}

/// One row of a recursion tree with what the page says about it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BSplineRow {
    /// The row as the answer prints it.
    #[serde(flatten)]
    pub row: crate::trajectory::bspline::TreeRow,
    /// Its function's key in [`BSplineCase::functions`].
    pub key: String,
    /// "B_{k,d}(u), non-zero on [a, b)", with the decimals of the printed tree.
    pub caption: String,
}

/// Samples of each function the explorer plots.
const BSPLINE_SAMPLES: usize = 64;

/// One explorer case for `degree` and `knots` (at least degree + 2 knots, non-decreasing: the
/// checks of [`BSpline::new`](crate::trajectory::bspline::BSpline::new)).
pub fn bspline_case(label: String, degree: usize, knots: &[f64]) -> BSplineCase {
    use crate::fixed::fixed;
    use crate::trajectory::bspline::{basis, recursion_tree, tree_rows};
    if knots.len() < degree + 2 {
        // Not a spline (a student's replacement may return no knots): an explorer with nothing to show.
        let (knots, u, rows, functions) = (knots.to_vec(), Vec::new(), Vec::new(), Default::default());
        return BSplineCase { label, degree, knots, u, rows, functions };
    }
    let (lo, hi) = (knots[0], knots[knots.len() - 1]);
    let u: Vec<f64> =
        (0..=BSPLINE_SAMPLES).map(|i| lo + (hi - lo) * i as f64 / BSPLINE_SAMPLES as f64).collect();
    let count = knots.len() - degree - 1;
    let rows: Vec<BSplineRow> = (0..count)
        .flat_map(|k| tree_rows(&recursion_tree(knots, k, degree + 1)))
        .map(|row| BSplineRow {
            key: format!("{},{}", row.index, row.order),
            caption: format!(
                "B_{{{},{}}}(u), non-zero on [{}, {})",
                row.index,
                row.order,
                fixed(row.support[0], 2),
                fixed(row.support[1], 2)
            ),
            row,
        })
        .collect();
    let functions = rows
        .iter()
        .map(|r| (r.key.clone(), u.iter().map(|&x| basis(knots, r.row.index, r.row.order - 1, x)).collect()))
        .collect();
    BSplineCase { label, degree, knots: knots.to_vec(), u, rows, functions }
}

/// The explorer's cases: the report's example and the figure's clamped spline (both from the data
/// file, so an edited file changes them), and the uniform quadratic on knots 0…7 that the basis
/// tables pin beside them.
pub fn bspline_replay(
    example: &crate::trajectory::bspline::BSpline,
    illustration: &crate::trajectory::bspline::BSpline,
) -> Vec<BSplineCase> {
    let label = |what: &str, degree: usize, knots: &[f64]| {
        let k: Vec<String> = knots.iter().map(|v| crate::fixed::fixed(*v, 2).to_string()).collect();
        format!("{what}: degree {degree}, knots [{}]", k.join(", "))
    };
    let uniform: Vec<f64> = (0..8).map(f64::from).collect();
    vec![
        bspline_case(
            label("the report's example", example.degree, &example.knots),
            example.degree,
            &example.knots,
        ),
        bspline_case(
            label("the figure's clamped spline", illustration.degree, &illustration.knots),
            illustration.degree,
            &illustration.knots,
        ),
        bspline_case(label("a uniform quadratic", 2, &uniform), 2, &uniform),
    ]
}
