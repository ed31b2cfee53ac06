//! Path planning (book chapter "Path planning", report Part IV).
//!
//! - [`engine`]: one search loop; depth-first, breadth-first, Dijkstra, greedy best-first and A*
//!   differ only in the [`Frontier`] policy. The loop is generic over a [`SearchSpace`], so the
//!   course graph and the grid mazes share it.
//! - [`graph`]: the 24-node course map, read from TOML with clear errors.
//! - [`trace`]: step-by-step traces of §4.1–4.5 in the report's kind of table.
//! - [`exercises`]: one function per exercise of §4.1–4.5 (`dijkstra_trace`, …), the one the book
//!   names and a student may replace with a search of their own.
//! - [`heuristic`]: is a map's heuristic admissible and consistent (§4.5–4.6)?
//! - [`grid`]: grid mazes (2D 4-connected, 3D 6-connected) read from text, as a [`SearchSpace`].
//! - [`maze`]: the planners of §4.7–4.8 on those grids, the report's list-based MATLAB planners
//!   next to ours, and the scaling study.

pub mod engine;
pub mod exercises;
pub mod graph;
pub mod grid;
pub mod heuristic;
pub mod maze;
pub mod rules;
pub mod trace;

pub use engine::{Frontier, Order, Outcome, SearchResult, Step, search};
pub use exercises::{astar_trace, bfs_trace, dfs_trace, dijkstra_trace, greedy_trace};
pub use graph::Graph;
pub use grid::{Cell, Grid, GridError, GridSpace};
pub use heuristic::{HeuristicCheck, check_heuristic};
pub use maze::{
    MazeComparison, Planner, PlannerRun, PlannerTrace, Scaling, ScalingRow, compare_planners,
    connected_random_grid, endpoints, parse_cell, run_planner, scaling_study, trace_planner,
};
pub use trace::{Algorithm, Bookkeeping, Trace, summary_table, trace};

/// Anything the search loop can walk: nodes are numbered `0..node_count()`.
pub trait SearchSpace {
    /// How many nodes the space has.
    fn node_count(&self) -> usize;
    /// Calls `visit(successor, edge cost)` for each successor, always in the same order.
    fn successors(&self, node: usize, visit: impl FnMut(usize, f64));
    /// h(n): the estimate of the remaining cost to the goal.
    fn heuristic(&self, node: usize) -> f64;
    /// A name for traces.
    fn name(&self, node: usize) -> String;
}
