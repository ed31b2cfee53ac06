//! A search on the course map, step by step, printed in the report's kind of table: the node
//! taken and its parent, each successor and what happened to it, the frontier in the order it
//! will be taken, the closed (expanded) nodes with their parents and the terminal nodes.

use std::fmt;

use serde::Serialize;

use crate::fixed::fixed;

use super::SearchSpace;
use super::engine::{Frontier, Order, Outcome, SearchResult, Step, search};
use super::graph::Graph;

/// The algorithms of report §4.1–4.5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Algorithm {
    /// Depth-first, lowest number first (§4.1.1).
    DfsLowest,
    /// Depth-first, highest number first (§4.1.2).
    DfsHighest,
    /// Breadth-first (§4.2).
    Bfs,
    /// Dijkstra / uniform-cost (§4.3).
    Dijkstra,
    /// Greedy best-first (§4.4).
    Greedy,
    /// A* (§4.5).
    AStar,
}

impl Algorithm {
    /// Every algorithm, in the report's order.
    pub const ALL: [Algorithm; 6] = [
        Algorithm::DfsLowest,
        Algorithm::DfsHighest,
        Algorithm::Bfs,
        Algorithm::Dijkstra,
        Algorithm::Greedy,
        Algorithm::AStar,
    ];

    /// The heading of the algorithm's trace, with its report section.
    pub fn title(&self) -> &'static str {
        match self {
            Algorithm::DfsLowest => "Depth-first search, lowest number first (report §4.1.1)",
            Algorithm::DfsHighest => "Depth-first search, highest number first (report §4.1.2)",
            Algorithm::Bfs => "Breadth-first search (report §4.2)",
            Algorithm::Dijkstra => "Dijkstra / uniform-cost search (report §4.3)",
            Algorithm::Greedy => "Greedy best-first search (report §4.4)",
            Algorithm::AStar => "A* search (report §4.5)",
        }
    }

    /// A short name for tables.
    pub fn short(&self) -> &'static str {
        match self {
            Algorithm::DfsLowest => "DFS lowest",
            Algorithm::DfsHighest => "DFS highest",
            Algorithm::Bfs => "BFS",
            Algorithm::Dijkstra => "Dijkstra",
            Algorithm::Greedy => "greedy",
            Algorithm::AStar => "A*",
        }
    }

    /// The frontier policy that makes the search loop this algorithm.
    pub fn frontier(&self) -> Frontier {
        match self {
            Algorithm::DfsLowest => Frontier::Stack(Order::Lowest),
            Algorithm::DfsHighest => Frontier::Stack(Order::Highest),
            Algorithm::Bfs => Frontier::Queue,
            Algorithm::Dijkstra => Frontier::dijkstra(),
            Algorithm::Greedy => Frontier::greedy(),
            Algorithm::AStar => Frontier::astar(),
        }
    }
}

/// A traced search on a graph, ready to print.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trace {
    /// The algorithm run.
    pub algorithm: Algorithm,
    /// Node names.
    pub names: Vec<String>,
    /// h at each node.
    #[serde(serialize_with = "crate::fixed::shown::one_each")]
    pub heuristic: Vec<f64>,
    /// The start node.
    pub start: usize,
    /// The goal node.
    pub goal: usize,
    /// What the frontier is called: "stack", "queue" or "open list".
    pub container: &'static str,
    /// What the frontier value is called: "layer", "g", "h" or "f".
    pub value_name: &'static str,
    /// Every step, in order.
    pub steps: Vec<Step>,
    /// The path found and the counts.
    pub result: SearchResult,
}

/// The closed set and the terminal nodes after one step (see [`Trace::bookkeeping`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bookkeeping {
    /// Expanded nodes with the parent they were expanded from, in the order they were closed.
    pub closed: Vec<(usize, Option<usize>)>,
    /// Expanded nodes none of whose successors went into the frontier.
    pub terminal: Vec<usize>,
}

/// Runs `algorithm` on `graph` from its start to its goal, recording every step.
pub fn trace(graph: &Graph, algorithm: Algorithm) -> Trace {
    let frontier = algorithm.frontier();
    let mut steps = Vec::new();
    let result = search(graph, graph.start, graph.goal, &frontier, Some(&mut steps));
    Trace {
        algorithm,
        names: (0..graph.node_count()).map(|i| graph.name(i)).collect(),
        heuristic: graph.heuristic.clone(),
        start: graph.start,
        goal: graph.goal,
        container: frontier.container_name(),
        value_name: frontier.value_name(),
        steps,
        result,
    }
}

impl Trace {
    /// Expanded nodes in the order they were expanded (a reopened node appears once per expansion).
    pub fn expansion_order(&self) -> Vec<usize> {
        self.steps.iter().filter(|s| !s.goal).map(|s| s.node).collect()
    }

    /// Expanded nodes none of whose successors went into the frontier.
    pub fn terminal_nodes(&self) -> Vec<usize> {
        self.steps
            .iter()
            .filter(|s| !s.goal && !s.successors.iter().any(|g| g.outcome.inserted()))
            .map(|s| s.node)
            .collect()
    }

    /// The nodes taken from the frontier, layer by layer: the search tree as the trace draws it.
    ///
    /// **Task** `tree_layers` (`scripts/task.sh start tree_layers`). Each step of `self.steps` takes
    /// one node (`node`) from the frontier, at its depth `layer` (edges from the start: 0 for the
    /// start, one more than its parent's). Return one list per layer, from layer 0 to the deepest
    /// layer any step has, both included: list k holds the nodes of the steps whose `layer` is k,
    /// in the order they were taken. Every step counts, the goal's too (it is taken, though not
    /// expanded), and a node taken twice is listed twice. A depth no step has gets an empty list,
    /// so that the index of a list is its layer (a search tree leaves none: a node of depth k was
    /// reached from one of depth k − 1); no steps at all, one empty list. Breadth-first search
    /// takes the layers one after the other, depth-first search jumps between them: that is the
    /// difference the two traces show. Checked by `tests/tasks/search.rs` and the layers of the
    /// pinned breadth-first and depth-first traces.
    pub fn layers(&self) -> Vec<Vec<usize>> {
        let max = self.steps.iter().map(|s| s.layer).max().unwrap_or(0);
        (0..=max)
            .map(|layer| self.steps.iter().filter(|s| s.layer == layer).map(|s| s.node).collect())
            .collect()
    }

    /// After each step: the closed set as (node, parent) in the order it grew, and the terminal
    /// nodes, as the text lists them (one function, so the text and the JSON trace agree).
    ///
    /// **Task** `closed_and_terminal` (`scripts/task.sh start closed_and_terminal`). Return one
    /// `Bookkeeping` per step of `self.steps`, in order, each holding the lists as they stand after
    /// that step:
    /// - `closed`: the expanded nodes with the parent they were expanded from, `(node, parent)`, in
    ///   the order they were expanded. The goal step adds nothing (the goal is taken, not
    ///   expanded). A reopened node expanded again from another parent is listed once more; from
    ///   the same parent, not again.
    /// - `terminal`: the expanded nodes none of whose successors went into the frontier
    ///   ([`Outcome::inserted`] false for every one of them, or no successors at all), in the
    ///   order they were expanded.
    ///
    /// Checked by `tests/tasks/search.rs` and the closed and terminal lists of the pinned
    /// depth-first trace.
    pub fn bookkeeping(&self) -> Vec<Bookkeeping> {
        let mut closed: Vec<(usize, Option<usize>)> = Vec::new();
        let mut terminal: Vec<usize> = Vec::new();
        let mut out = Vec::with_capacity(self.steps.len());
        for s in &self.steps {
            if !s.goal {
                if !s.successors.iter().any(|g| g.outcome.inserted()) {
                    terminal.push(s.node);
                }
                // A reopened node reached from another parent is listed once more.
                if !closed.contains(&(s.node, s.parent)) {
                    closed.push((s.node, s.parent));
                }
            }
            out.push(Bookkeeping { closed: closed.clone(), terminal: terminal.clone() });
        }
        out
    }

    /// The lines (1-based, first and last) of each step's block in the printed trace, and then of
    /// the closing summary: what a page highlights while it replays the trace.
    pub fn text_lines(&self) -> (Vec<(usize, usize)>, (usize, usize)) {
        let text = self.to_string();
        let lines: Vec<&str> = text.lines().collect();
        let mut steps = Vec::new();
        for (i, line) in lines.iter().enumerate() {
            // Only a step heading starts with "step " at the margin; every other row is indented.
            if line.starts_with("step ") {
                let end = (i..lines.len()).find(|&j| lines[j].is_empty()).unwrap_or(lines.len());
                steps.push((i + 1, end));
            }
        }
        let summary_start = steps.last().map_or(3, |&(_, end)| end + 2);
        (steps, (summary_start, lines.len()))
    }

    fn priority(&self) -> bool {
        self.container == "open list"
    }

    fn describe(&self, s: &Step) -> String {
        let parent = s.parent.map_or("-".to_string(), |p| self.names[p].clone());
        let h = self.heuristic[s.node];
        match self.value_name {
            "layer" => format!("parent {parent}, layer {}, g {}", s.layer, fixed(s.g, 1)),
            "g" => format!("parent {parent}, g {}", fixed(s.g, 1)),
            "h" => format!("parent {parent}, h {}, g {}", fixed(h, 1), fixed(s.g, 1)),
            _ => format!(
                "parent {parent}, g {}, h {}, {} {}",
                fixed(s.g, 1),
                fixed(h, 1),
                self.value_name,
                fixed(s.value, 1)
            ),
        }
    }

    fn value(&self, v: f64) -> String {
        if self.priority() { fixed(v, 1).to_string() } else { format!("{v:.0}") }
    }
}

impl fmt::Display for Trace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = |i: usize| self.names[i].as_str();
        writeln!(f, "{}: {} to {}", self.algorithm.title(), name(self.start), name(self.goal))?;
        writeln!(
            f,
            "frontier: {} (listed next first), value shown: {}; goal test when taken from the {}",
            self.container, self.value_name, self.container
        )?;
        let books = self.bookkeeping();
        let width = self.names.iter().map(String::len).max().unwrap_or(2);
        for (i, (s, book)) in self.steps.iter().zip(&books).enumerate() {
            writeln!(f)?;
            let goal = if s.goal { "  GOAL, not expanded" } else { "" };
            writeln!(f, "step {:>2}  take {} ({}){goal}", i + 1, name(s.node), self.describe(s))?;
            for g in &s.successors {
                let what = match g.outcome {
                    Outcome::New => "new".to_string(),
                    Outcome::Repushed => "pushed again (older entry superseded)".to_string(),
                    Outcome::Improved { old_g } => format!("updated (was g {})", fixed(old_g, 1)),
                    Outcome::Reopened { old_g } => format!("reopened (was g {})", fixed(old_g, 1)),
                    Outcome::InFrontier { g } => {
                        format!("- (already in the {} with g {})", self.container, fixed(g, 1))
                    }
                    Outcome::Expanded => "- (already expanded)".to_string(),
                };
                let shown = if g.outcome.inserted() {
                    match self.value_name {
                        "layer" => format!("layer {:<3} g {:>5}", self.value(g.value), fixed(g.g, 1)),
                        "g" => format!("g {:>5}", fixed(g.g, 1)),
                        v => format!("g {:>5}  {v} {:>5}", fixed(g.g, 1), fixed(g.value, 1)),
                    }
                } else {
                    String::new()
                };
                writeln!(f, "            {:<width$}  {:<22} {what}", name(g.node), shown)?;
            }
            let closed: Vec<String> =
                book.closed.iter().map(|&(n, p)| format!("{}({})", name(n), p.map_or("-", name))).collect();
            let terminal: Vec<&str> = book.terminal.iter().map(|&n| name(n)).collect();
            let frontier: Vec<String> =
                s.frontier.iter().map(|e| format!("{}({})", name(e.node), self.value(e.value))).collect();
            writeln!(
                f,
                "          {}: {}",
                self.container,
                if frontier.is_empty() { "-".into() } else { frontier.join(" ") }
            )?;
            writeln!(f, "          closed: {}", closed.join(" "))?;
            writeln!(
                f,
                "          terminal: {}",
                if terminal.is_empty() { "-".into() } else { terminal.join(" ") }
            )?;
        }
        writeln!(f)?;
        let r = &self.result;
        match &r.path {
            Some(path) => {
                writeln!(f, "goal {} taken at step {}", name(self.goal), self.steps.len())?;
                writeln!(f, "expanded nodes: {} (the goal not counted)", r.expanded)?;
                writeln!(
                    f,
                    "generated (insertions into the {}, start included): {}",
                    self.container, r.generated
                )?;
                if r.reopened > 0 {
                    writeln!(f, "reopened nodes: {}", r.reopened)?;
                }
                let p: Vec<&str> = path.iter().map(|&i| name(i)).collect();
                writeln!(f, "path: {}", p.join(" → "))?;
                writeln!(f, "path length: {} edges, cost {}", path.len() - 1, fixed(r.cost, 3))?;
            }
            None => {
                writeln!(
                    f,
                    "no path: the {} ran empty after {} expansions; {} is unreachable",
                    self.container,
                    r.expanded,
                    name(self.goal)
                )?;
            }
        }
        if !self.priority() {
            writeln!(f, "layers of the search tree (nodes taken from the {}):", self.container)?;
            for (layer, nodes) in self.layers().iter().enumerate() {
                let nodes: Vec<&str> = nodes.iter().map(|&n| name(n)).collect();
                writeln!(f, "  {layer:>2}: {}", nodes.join(" "))?;
            }
        }
        Ok(())
    }
}

/// Every algorithm of §4.1–4.5 on one map, side by side: the numbers behind the comparisons of
/// §4.1.3, §4.2.2 and §4.6.
pub fn summary_table(graph: &Graph) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "{:<12} {:>8} {:>9} {:>12} {:>6} {:>8}  path\n",
        "algorithm", "expanded", "generated", "max frontier", "edges", "cost"
    ));
    for a in Algorithm::ALL {
        let t = trace(graph, a);
        let r = &t.result;
        let (edges, cost, path) = match &r.path {
            Some(p) => (
                (p.len() - 1).to_string(),
                fixed(r.cost, 1).to_string(),
                p.iter().map(|&i| graph.names[i].as_str()).collect::<Vec<_>>().join(" "),
            ),
            None => ("-".into(), "-".into(), "no path".into()),
        };
        out.push_str(&format!(
            "{:<12} {:>8} {:>9} {:>12} {:>6} {:>8}  {path}\n",
            a.short(),
            r.expanded,
            r.generated,
            r.max_frontier,
            edges,
            cost
        ));
    }
    out
}
