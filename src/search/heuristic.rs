//! Is the heuristic admissible (never above the true remaining cost h*(n)) and consistent
//! (h(u) ≤ c(u, v) + h(v) on every edge)? A* with a closed list returns an optimal path when
//! h is consistent; with an admissible but inconsistent h it still does if expanded nodes may
//! reopen (as ours may), at the price of re-expansions.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::fmt;

use serde::Serialize;

use crate::fixed::fixed;

use super::graph::Graph;

/// Slack below which a violation is taken for rounding.
const EPS: f64 = 1e-9;

/// The heuristic at one node against the true cost to the goal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NodeCheck {
    /// The node.
    pub node: usize,
    /// h(n).
    pub h: f64,
    /// h*(n), `None` if the goal cannot be reached from n.
    pub true_cost: Option<f64>,
    /// h(n) ≤ h*(n) (within rounding), or the goal is unreachable from n.
    pub admissible: bool,
}

/// An edge across which the heuristic is not consistent: h(from) > c + h(to).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EdgeViolation {
    /// The node the edge leaves.
    pub from: usize,
    /// The node it enters.
    pub to: usize,
    /// c, the edge cost.
    pub cost: f64,
    /// h(from).
    pub h_from: f64,
    /// h(to).
    pub h_to: f64,
    /// h(from) − c − h(to) > 0: by how much the triangle inequality fails.
    pub excess: f64,
}

/// Whether a graph's heuristic is admissible and consistent, node by node and edge by edge.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeuristicCheck {
    /// Node names.
    pub names: Vec<String>,
    /// The goal node.
    pub goal: usize,
    /// One check per node.
    pub nodes: Vec<NodeCheck>,
    /// Every edge that breaks consistency.
    pub inconsistent_edges: Vec<EdgeViolation>,
}

impl HeuristicCheck {
    /// Whether h ≤ h* at every node.
    pub fn admissible(&self) -> bool {
        self.nodes.iter().all(|n| n.admissible)
    }
    /// Whether no edge breaks h(u) ≤ c(u, v) + h(v) and h(goal) = 0.
    pub fn consistent(&self) -> bool {
        self.inconsistent_edges.is_empty() && self.nodes[self.goal].h.abs() <= EPS
    }
}

/// h*(n) for every node: Dijkstra from the goal over the reversed edges.
///
/// **Task** `true_costs` (`scripts/task.sh start true_costs`). Return, for every node n of
/// `graph` (in node order), the cost of the cheapest path from n to `graph.goal` along the edges
/// of `graph.adjacency` (`adjacency[u]` holds `(v, cost)` for each edge u → v; an undirected graph
/// lists each edge both ways, a directed one only its own way), `Some(0.0)` for the goal itself
/// and `None` for a node from which the goal cannot be reached. Costs are finite and ≥ 0. One
/// search from the goal over the reversed edges gives them all. Checked by `tests/tasks/search.rs`
/// and the pinned heuristic check.
pub fn true_costs_to_goal(graph: &Graph) -> Vec<Option<f64>> {
    let n = graph.names.len();
    let mut reverse = vec![Vec::new(); n];
    for u in 0..n {
        for &(v, c) in &graph.adjacency[u] {
            reverse[v].push((u, c));
        }
    }
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    dist[graph.goal] = 0.0;
    heap.push(Reverse((Ordered(0.0), graph.goal)));
    while let Some(Reverse((Ordered(d), u))) = heap.pop() {
        if d > dist[u] {
            continue;
        }
        for &(v, c) in &reverse[u] {
            if d + c < dist[v] {
                dist[v] = d + c;
                heap.push(Reverse((Ordered(d + c), v)));
            }
        }
    }
    dist.into_iter().map(|d| d.is_finite().then_some(d)).collect()
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Ordered(f64);
impl Eq for Ordered {}
impl PartialOrd for Ordered {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Ordered {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

// ANCHOR: check_heuristic_signature
/// Checks the graph's heuristic against the true costs and along every edge.
pub fn check_heuristic(graph: &Graph) -> HeuristicCheck {
    // ANCHOR_END: check_heuristic_signature
    let truth = true_costs_to_goal(graph);
    let nodes = (0..graph.names.len())
        .map(|i| {
            let h = graph.heuristic[i];
            NodeCheck { node: i, h, true_cost: truth[i], admissible: truth[i].is_none_or(|t| h <= t + EPS) }
        })
        .collect();
    HeuristicCheck {
        names: graph.names.clone(),
        goal: graph.goal,
        nodes,
        inconsistent_edges: inconsistent_edges(graph),
    }
}

/// Every edge across which the graph's heuristic is not consistent.
///
/// **Task** `consistency` (`scripts/task.sh start consistency`). The heuristic h =
/// `graph.heuristic` is consistent across the edge u → v of cost c when h(u) ≤ c + h(v). Return an
/// `EdgeViolation` for every edge where it is not, i.e. where the excess h(u) − c − h(v) is above
/// the rounding slack `EPS` (1e-9), with that excess; an excess of `EPS` or less is no violation.
/// The edges are those of `graph.adjacency` (`adjacency[u]` holds `(v, cost)`; an undirected
/// graph lists each edge both ways, and each direction is checked on its own), listed by u
/// ascending, then in the order of `adjacency[u]`. Checked by `tests/tasks/search.rs` and the
/// pinned heuristic check.
pub fn inconsistent_edges(graph: &Graph) -> Vec<EdgeViolation> {
    let mut violations = Vec::new();
    for u in 0..graph.names.len() {
        for &(v, c) in &graph.adjacency[u] {
            let excess = graph.heuristic[u] - c - graph.heuristic[v];
            if excess > EPS {
                violations.push(EdgeViolation {
                    from: u,
                    to: v,
                    cost: c,
                    h_from: graph.heuristic[u],
                    h_to: graph.heuristic[v],
                    excess,
                });
            }
        }
    }
    violations
}

impl fmt::Display for HeuristicCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |i: usize| self.names[i].as_str();
        writeln!(
            f,
            "heuristic h(n) against the true cost h*(n) to {} (Dijkstra from the goal)",
            name(self.goal)
        )?;
        writeln!(f, "node      h(n)   h*(n)   h*-h   admissible")?;
        for n in &self.nodes {
            let (t, slack) = match n.true_cost {
                Some(t) => (fixed(t, 1).to_string(), fixed(t - n.h, 1).to_string()),
                None => ("unreachable".into(), "-".into()),
            };
            writeln!(
                f,
                "{:<6} {:>7} {:>7} {:>6}   {}",
                name(n.node),
                fixed(n.h, 1),
                t,
                slack,
                if n.admissible { "yes" } else { "NO" }
            )?;
        }
        let bad: Vec<&str> = self.nodes.iter().filter(|n| !n.admissible).map(|n| name(n.node)).collect();
        writeln!(f)?;
        writeln!(
            f,
            "admissible: {}",
            if bad.is_empty() {
                "yes, h(n) <= h*(n) at every node".to_string()
            } else {
                format!("NO, h(n) > h*(n) at {}", bad.join(" "))
            }
        )?;
        // `get`: a student's replacement may return no rows at all; print what there is.
        if let Some(goal) = self.nodes.get(self.goal).filter(|g| g.h.abs() > EPS) {
            writeln!(f, "h(goal) = {} is not 0", fixed(goal.h, 1))?;
        }
        if self.inconsistent_edges.is_empty() {
            writeln!(f, "consistent: yes, h(u) <= c(u,v) + h(v) on every edge")?;
        } else {
            writeln!(
                f,
                "consistent: NO, h(u) > c(u,v) + h(v) on {} directed edges:",
                self.inconsistent_edges.len()
            )?;
            for e in &self.inconsistent_edges {
                writeln!(
                    f,
                    "  {:<4} -> {:<4} h {:>5} > c {:>4} + h {:>5} by {}",
                    name(e.from),
                    name(e.to),
                    fixed(e.h_from, 1),
                    fixed(e.cost, 1),
                    fixed(e.h_to, 1),
                    fixed(e.excess, 1)
                )?;
            }
        }
        Ok(())
    }
}
