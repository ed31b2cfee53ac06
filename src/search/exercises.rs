//! One function per exercise of §4.1–4.5, the one its page names and a student may replace:
//! [`dfs_trace`], [`bfs_trace`], [`dijkstra_trace`], [`greedy_trace`] and [`astar_trace`]. Each
//! returns the whole traced search (every step with its successors and frontier, the path, the
//! counts) that its example prints and its pinned answer holds.
//!
//! The library's own versions are one line each: the shared loop of [`engine`](super::engine)
//! with the algorithm's frontier. A replacement may be a loop of its own, written for that one
//! algorithm; it only has to return the same [`Trace`]. `scripts/answer.sh dijkstra_trace` then
//! says whether it is the pinned one, and which lines (steps) differ.

use super::engine::Order;
use super::graph::Graph;
use super::trace::{Algorithm, Trace, trace};

// ANCHOR: dfs_trace
/// §4.1: depth-first search from the map's start to its goal, stacking the successors so that the
/// lowest-numbered ([`Order::Lowest`], §4.1.1) or the highest-numbered (§4.1.2) is taken first.
///
/// ```
/// use uas::search::{Graph, Order, dfs_trace};
/// let graph = Graph::load(uas::cli::bundled_data("course-graph.toml")).unwrap();
/// let traced = dfs_trace(&graph, Order::Lowest);
/// assert_eq!(traced.result.path.as_ref().map(|p| p.first() == Some(&graph.start)), Some(true));
/// ```
pub fn dfs_trace(graph: &Graph, order: Order) -> Trace {
    match order {
        Order::Lowest => trace(graph, Algorithm::DfsLowest),
        Order::Highest => trace(graph, Algorithm::DfsHighest),
    }
}
// ANCHOR_END: dfs_trace

// ANCHOR: bfs_trace
/// §4.2: breadth-first search, layer by layer (the fewest edges, whatever they cost).
pub fn bfs_trace(graph: &Graph) -> Trace {
    trace(graph, Algorithm::Bfs)
}
// ANCHOR_END: bfs_trace

// ANCHOR: dijkstra
/// §4.3: Dijkstra's (uniform-cost) search: the open node of smallest path cost g first.
///
/// ```
/// use uas::search::{Graph, dijkstra_trace};
/// let graph = Graph::load(uas::cli::bundled_data("course-graph.toml")).unwrap();
/// let traced = dijkstra_trace(&graph);
/// assert!(traced.result.cost > 0.0 && traced.steps.len() > 1);
/// ```
pub fn dijkstra_trace(graph: &Graph) -> Trace {
    trace(graph, Algorithm::Dijkstra)
}
// ANCHOR_END: dijkstra

// ANCHOR: greedy_trace
/// §4.4: greedy best-first search: the open node of smallest heuristic h first.
pub fn greedy_trace(graph: &Graph) -> Trace {
    trace(graph, Algorithm::Greedy)
}
// ANCHOR_END: greedy_trace

// ANCHOR: astar_trace
/// §4.5: A*: the open node of smallest f = g + h first.
pub fn astar_trace(graph: &Graph) -> Trace {
    trace(graph, Algorithm::AStar)
}
// ANCHOR_END: astar_trace
