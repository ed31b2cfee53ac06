//! One search loop for every algorithm of the chapter. What differs between depth-first,
//! breadth-first, Dijkstra, greedy best-first and A* is only the frontier: which node it gives
//! back next, and whether a cheaper way to a node already seen replaces the old one.
//!
//! Conventions (the counts a trace reports depend on them):
//! - **Goal test on removal.** The goal is recognised when it is taken from the frontier, not when
//!   it is generated. It is not expanded: `expanded` counts the nodes whose successors were
//!   generated, and does not include the goal.
//! - **Successor order.** Successors come in the space's order (for the course map: ascending
//!   node number). A stack pushes them so that the lowest (or, with [`Order::Highest`], the
//!   highest) is on top; a queue appends them in order.
//! - **Ties** in a priority frontier: smaller key first; equal keys (equal to 1e-9) prefer the
//!   larger g (the deeper node, as `pathfinding::astar` does), then the lower node number.
//! - **Duplicates.** A stack pushes any successor not yet expanded (an older entry for the same
//!   node is then superseded, as in recursive DFS); a queue and a priority frontier without
//!   improvement add a node only the first time it is seen. A priority frontier with improvement
//!   (Dijkstra, A*) replaces a node's entry when a strictly cheaper g is found, and **reopens** an
//!   expanded node in that case (only an inconsistent heuristic makes that happen in A*).
//! - **generated** counts every insertion into the frontier, the start's included.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, VecDeque};

use super::SearchSpace;
use super::rules::quantise;
pub use super::rules::{
    Candidate, NO_PARENT, Outcome, Seen, is_stale, open_list_order, path_cost, relax, stack_push, walk_back,
};

/// Which successor a depth-first search takes first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// The lowest-numbered successor is taken first (pushed last).
    Lowest,
    /// The highest-numbered successor is taken first.
    Highest,
}

// ANCHOR: frontier
/// The frontier policy: the only thing that changes between the algorithms.
#[derive(Debug, Clone, Copy)]
pub enum Frontier<K = fn(f64, f64, usize) -> f64> {
    /// Last in, first out: depth-first search.
    Stack(Order),
    /// First in, first out: breadth-first search.
    Queue,
    /// Smallest `key(g, h, node)` first. `improve`: a strictly cheaper g replaces a node's entry
    /// and reopens an expanded node.
    Priority {
        /// The priority of a node from (g, h, node); smallest first.
        key: K,
        /// What the trace calls the key ("g", "h" or "f").
        key_name: &'static str,
        /// Whether a strictly cheaper g replaces an entry and reopens an expanded node.
        improve: bool,
    },
}

fn key_g(g: f64, _h: f64, _n: usize) -> f64 {
    g
}
fn key_h(_g: f64, h: f64, _n: usize) -> f64 {
    h
}
fn key_f(g: f64, h: f64, _n: usize) -> f64 {
    g + h
}

impl Frontier {
    /// Dijkstra / uniform-cost search: priority g.
    pub fn dijkstra() -> Self {
        Frontier::Priority { key: key_g, key_name: "g", improve: true }
    }
    /// Greedy best-first: priority h, no updates.
    pub fn greedy() -> Self {
        Frontier::Priority { key: key_h, key_name: "h", improve: false }
    }
    /// A*: priority f = g + h, with updates and reopening.
    pub fn astar() -> Self {
        Frontier::Priority { key: key_f, key_name: "f", improve: true }
    }
}
// ANCHOR_END: frontier

impl<K> Frontier<K> {
    /// What the trace calls the frontier.
    pub fn container_name(&self) -> &'static str {
        match self {
            Frontier::Stack(_) => "stack",
            Frontier::Queue => "queue",
            Frontier::Priority { .. } => "open list",
        }
    }
    /// The value shown next to each frontier entry.
    pub fn value_name(&self) -> &'static str {
        match self {
            Frontier::Stack(_) | Frontier::Queue => "layer",
            Frontier::Priority { key_name, .. } => key_name,
        }
    }
}

/// One successor as the trace shows it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Generated {
    /// The successor.
    pub node: usize,
    /// g of the successor by this way: the parent's g plus the edge cost.
    #[serde(serialize_with = "crate::fixed::shown::one")]
    pub g: f64,
    /// The frontier value: layer for stack and queue, the key for a priority frontier.
    #[serde(serialize_with = "crate::fixed::shown::one")]
    pub value: f64,
    /// What happened to it.
    pub outcome: Outcome,
}

/// One entry of the frontier, in the order the frontier will give them back (next first).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrontierEntry {
    /// The node.
    pub node: usize,
    /// The node it was reached from; `None` for the start.
    pub parent: Option<usize>,
    /// Its frontier value: layer, or the priority key.
    #[serde(serialize_with = "crate::fixed::shown::one")]
    pub value: f64,
}

/// One step of a traced search: a node taken from the frontier. Serialised (for the book's
/// explorers) with the decimals the text trace prints, so both show the same digits.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Step {
    /// The node taken.
    pub node: usize,
    /// The node it was reached from; `None` for the start.
    pub parent: Option<usize>,
    /// g: the cost of the path to it.
    #[serde(serialize_with = "crate::fixed::shown::one")]
    pub g: f64,
    /// Its depth: edges from the start.
    pub layer: usize,
    /// The node's frontier value when it was taken.
    #[serde(serialize_with = "crate::fixed::shown::one")]
    pub value: f64,
    /// Whether this is the goal (taken, not expanded).
    pub goal: bool,
    /// Its successors, in the order they were generated (empty for the goal).
    pub successors: Vec<Generated>,
    /// The frontier after this step, next first.
    pub frontier: Vec<FrontierEntry>,
}

/// What a search found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SearchResult {
    /// Start to goal, `None` if the frontier ran empty first.
    pub path: Option<Vec<usize>>,
    /// Path cost (sum of edge costs); 0 when there is no path.
    #[serde(serialize_with = "crate::fixed::shown::three")]
    pub cost: f64,
    /// Nodes whose successors were generated (the goal is not).
    pub expanded: usize,
    /// Insertions into the frontier, the start's included.
    pub generated: usize,
    /// Expanded nodes that reopened (see the conventions).
    pub reopened: usize,
    /// Largest number of distinct nodes waiting in the frontier at once (superseded and stale
    /// entries not counted): the memory the frontier needs.
    pub max_frontier: usize,
}

const UNSEEN: u8 = 0;
const OPEN: u8 = 1;
const CLOSED: u8 = 2;

#[derive(Debug, Clone, Copy)]
struct Entry {
    node: u32,
    parent: u32,
    depth: u32,
    g: f64,
}

/// Where node `v` stands, from the loop's arrays.
fn seen(state: &[u8], best_g: &[f64], v: usize) -> Seen {
    match state[v] {
        UNSEEN => Seen::Unseen,
        OPEN => Seen::Open { g: best_g[v] },
        _ => Seen::Closed { g: best_g[v] },
    }
}

/// An entry of a traced search's open list, ordered by the task's [`open_list_order`] itself.
#[derive(Debug, Clone, Copy)]
struct Ranked {
    key: f64,
    entry: Entry,
}

impl Ranked {
    fn candidate(&self) -> Candidate {
        Candidate { node: self.entry.node as usize, g: self.entry.g, key: self.key }
    }
}

impl PartialEq for Ranked {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Ranked {}
impl PartialOrd for Ranked {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Ranked {
    /// "Greater" pops first from the max-heap: the entry [`open_list_order`] takes first.
    fn cmp(&self, other: &Self) -> Ordering {
        open_list_order(&other.candidate(), &self.candidate())
    }
}

/// An entry of an untraced search's open list (the grid mazes, the benchmark): the order of
/// [`open_list_order`], with the key and g put on its grid of 1e-9 once, when pushed, so that a
/// comparison is of integers only. The entry holds no parent and no depth: the loop's `parent`
/// array has the node's (set when pushed), and only a trace shows the depth.
#[derive(Debug, Clone, Copy)]
struct Keyed {
    key: i64,
    rounded_g: i64,
    g: f64,
    node: u32,
}

impl Keyed {
    fn new(key: f64, g: f64, node: u32) -> Self {
        Keyed { key: quantise(key), rounded_g: quantise(g), g, node }
    }
}

impl PartialEq for Keyed {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Keyed {}
impl PartialOrd for Keyed {
    #[inline]
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Keyed {
    /// "Greater" pops first: the smaller key, then the larger g, then the lower node, as
    /// [`open_list_order`] (a unit test below compares the two).
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        (other.key, self.rounded_g, other.node).cmp(&(self.key, other.rounded_g, self.node))
    }
}

enum Store {
    Stack(Vec<Entry>),
    Queue(VecDeque<Entry>),
    Heap(BinaryHeap<Ranked>),
    Keyed(BinaryHeap<Keyed>),
}

impl Store {
    /// The next entry. One from a [`Keyed`] open list has no parent and no depth (see there).
    fn pop(&mut self) -> Option<Entry> {
        match self {
            Store::Stack(s) => s.pop(),
            Store::Queue(q) => q.pop_front(),
            Store::Heap(h) => h.pop().map(|r| r.entry),
            Store::Keyed(h) => h.pop().map(|k| Entry { node: k.node, parent: NO_PARENT, depth: 0, g: k.g }),
        }
    }
}

/// Searches `space` from `start` to `goal` with the given frontier policy. With `trace`, every
/// step is recorded (the frontier is copied at each step: for small maps only).
///
/// Any [`SearchSpace`] will do: here a square 0–1–3, 0–2–3 where the way through 2 is cheaper,
/// though its first edge looks worse.
///
/// ```
/// use uas::search::{Frontier, SearchSpace, search};
///
/// struct Square;
/// impl SearchSpace for Square {
///     fn node_count(&self) -> usize { 4 }
///     fn successors(&self, node: usize, mut visit: impl FnMut(usize, f64)) {
///         let edges = [(0, 1, 1.0), (0, 2, 2.0), (1, 3, 5.0), (2, 3, 1.0)];
///         for &(u, v, c) in &edges {
///             if u == node { visit(v, c) }
///             if v == node { visit(u, c) }
///         }
///     }
///     fn heuristic(&self, node: usize) -> f64 { [3.0, 3.0, 1.0, 0.0][node] }
///     fn name(&self, node: usize) -> String { format!("s{node}") }
/// }
///
/// let r = search(&Square, 0, 3, &Frontier::astar(), None);
/// assert_eq!(r.path, Some(vec![0, 2, 3]));
/// assert_eq!(r.cost, 3.0);
/// // breadth-first: the fewest edges, a tie here, broken by successor order
/// let bfs: Frontier = Frontier::Queue;
/// let r = search(&Square, 0, 3, &bfs, None);
/// assert_eq!(r.path, Some(vec![0, 1, 3]));
/// assert_eq!(r.cost, 6.0);
/// ```
pub fn search<S, K>(
    space: &S,
    start: usize,
    goal: usize,
    frontier: &Frontier<K>,
    mut trace: Option<&mut Vec<Step>>,
) -> SearchResult
where
    S: SearchSpace,
    K: Fn(f64, f64, usize) -> f64,
{
    let n = space.node_count();
    let mut state = vec![UNSEEN; n];
    let mut best_g = vec![f64::INFINITY; n];
    let mut parent = vec![NO_PARENT; n];
    let key_of = |g: f64, node: usize| -> f64 {
        match frontier {
            Frontier::Priority { key, .. } => key(g, space.heuristic(node), node),
            _ => 0.0,
        }
    };
    // A traced search (the small maps of the book) calls `open_list_order` for every
    // comparison; an untraced one (the grid mazes) rounds each entry's key and g once (see `Keyed`).
    // Both take the entries in the same order.
    let mut store = match frontier {
        Frontier::Stack(_) => Store::Stack(Vec::new()),
        Frontier::Queue => Store::Queue(VecDeque::new()),
        Frontier::Priority { .. } if trace.is_some() => Store::Heap(BinaryHeap::new()),
        Frontier::Priority { .. } => Store::Keyed(BinaryHeap::new()),
    };
    let improve = matches!(frontier, Frontier::Priority { improve: true, .. });
    let push = |store: &mut Store, e: Entry| match store {
        Store::Stack(s) => s.push(e),
        Store::Queue(q) => q.push_back(e),
        Store::Heap(h) => h.push(Ranked { key: key_of(e.g, e.node as usize), entry: e }),
        Store::Keyed(h) => h.push(Keyed::new(key_of(e.g, e.node as usize), e.g, e.node)),
    };

    let mut result =
        SearchResult { path: None, cost: 0.0, expanded: 0, generated: 1, reopened: 0, max_frontier: 1 };
    push(&mut store, Entry { node: start as u32, parent: NO_PARENT, depth: 0, g: 0.0 });
    state[start] = OPEN;
    best_g[start] = 0.0;
    let mut open_nodes: usize = 1;
    let mut scratch: Vec<(usize, f64)> = Vec::new();

    // ANCHOR: loop
    while let Some(e) = store.pop() {
        let u = e.node as usize;
        // Stale entries: already expanded, or superseded by a cheaper one.
        if is_stale(seen(&state, &best_g, u), e.g, improve) {
            continue;
        }
        state[u] = CLOSED;
        open_nodes -= 1;
        best_g[u] = e.g;
        if let Frontier::Stack(_) = frontier {
            // A stack's entry keeps its parent; the node learns it when it is taken. The other
            // frontiers set it when they push.
            parent[u] = e.parent;
        }
        let mut step = trace.as_ref().map(|_| Step {
            node: u,
            parent: (parent[u] != NO_PARENT).then_some(parent[u] as usize),
            g: e.g,
            layer: e.depth as usize,
            value: match frontier {
                Frontier::Priority { .. } => key_of(e.g, u),
                _ => e.depth as f64,
            },
            goal: u == goal,
            successors: Vec::new(),
            frontier: Vec::new(),
        });
        if u == goal {
            let path = walk_back(&parent, u);
            // The cost is the sum of the path's edges, as `SearchResult::cost` says. A walk-back
            // is always made of the space's edges; were it not, the goal's g stands (never NaN).
            result.cost = path_cost(space, &path).unwrap_or(e.g);
            result.path = Some(path);
            if let (Some(t), Some(s)) = (trace.as_mut(), step) {
                t.push(Step { frontier: snapshot(&store, &state, &best_g, improve, &key_of), ..s });
            }
            return result;
        }
        result.expanded += 1;

        scratch.clear();
        space.successors(u, |v, c| scratch.push((v, c)));
        // A stack decides for all successors at once (the entry pushed last is taken first);
        // a queue or a priority frontier relaxes them one by one, in order.
        let stacked = match frontier {
            Frontier::Stack(order) => Some(stack_push(&scratch, *order, |v| seen(&state, &best_g, v))),
            _ => None,
        };
        for k in 0..stacked.as_ref().map_or(scratch.len(), Vec::len) {
            let (v, c, outcome) = match &stacked {
                Some(pushes) => pushes[k],
                None => {
                    let (v, c) = scratch[k];
                    (v, c, relax(seen(&state, &best_g, v), e.g + c, improve))
                }
            };
            let g = e.g + c;
            if outcome.inserted() {
                result.generated += 1;
                open_nodes += usize::from(state[v] != OPEN);
                state[v] = OPEN;
                best_g[v] = g;
                if !matches!(frontier, Frontier::Stack(_)) {
                    parent[v] = e.node;
                }
                if let Outcome::Reopened { .. } = outcome {
                    result.reopened += 1;
                }
                push(&mut store, Entry { node: v as u32, parent: e.node, depth: e.depth + 1, g });
            }
            if let Some(s) = step.as_mut() {
                let value = match frontier {
                    Frontier::Priority { .. } => key_of(g, v),
                    _ => (e.depth + 1) as f64,
                };
                s.successors.push(Generated { node: v, g, value, outcome });
            }
        }
        // ANCHOR_END: loop
        result.max_frontier = result.max_frontier.max(open_nodes);
        if let (Some(t), Some(mut s)) = (trace.as_mut(), step) {
            if let Frontier::Stack(Order::Lowest) = frontier {
                s.successors.reverse(); // show them in ascending order
            }
            s.frontier = snapshot(&store, &state, &best_g, improve, &key_of);
            t.push(s);
        }
    }
    result
}

/// The live frontier entries in the order they will be taken.
fn snapshot(
    store: &Store,
    state: &[u8],
    best_g: &[f64],
    improve: bool,
    key_of: &impl Fn(f64, usize) -> f64,
) -> Vec<FrontierEntry> {
    let entry = |e: &Entry, value: f64| FrontierEntry {
        node: e.node as usize,
        parent: (e.parent != NO_PARENT).then_some(e.parent as usize),
        value,
    };
    let live = |e: &Entry| !is_stale(seen(state, best_g, e.node as usize), e.g, improve);
    match store {
        Store::Stack(s) => {
            let mut listed = std::collections::HashSet::new();
            s.iter()
                .rev()
                .filter(|e| live(e) && listed.insert(e.node))
                .map(|e| entry(e, e.depth as f64))
                .collect()
        }
        Store::Queue(q) => q.iter().filter(|e| live(e)).map(|e| entry(e, e.depth as f64)).collect(),
        Store::Keyed(_) => unreachable!("a traced search keeps a `Ranked` open list"),
        Store::Heap(h) => {
            let mut ranked: Vec<Ranked> = h.iter().filter(|r| live(&r.entry)).copied().collect();
            ranked.sort_by(|a, b| b.cmp(a));
            ranked.iter().map(|r| entry(&r.entry, key_of(r.entry.g, r.entry.node as usize))).collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Candidate, Frontier, Keyed, Order, open_list_order, quantise, search};
    use crate::search::{Grid, GridSpace};

    #[test]
    fn keyed_entries_come_out_in_the_order_of_open_list_order() {
        // On and around the grid of 1e-9, so that keys, g or both tie.
        let values =
            [0.0, 4e-10, 6e-10, 1e-9, 1.0, 1.1 + 2.2, 3.3, 3.3 + 4e-10, -2.0, 1e12, f64::INFINITY, f64::NAN];
        let mut entries = Vec::new();
        for key in values {
            for g in values {
                for node in [0, 1, 7] {
                    entries.push((key, g, node));
                }
            }
        }
        for &(key_a, g_a, node_a) in &entries {
            for &(key_b, g_b, node_b) in &entries {
                let a = Candidate { node: node_a as usize, g: g_a, key: key_a };
                let b = Candidate { node: node_b as usize, g: g_b, key: key_b };
                // The greater `Keyed` entry is taken first.
                let keyed = Keyed::new(key_b, g_b, node_b).cmp(&Keyed::new(key_a, g_a, node_a));
                assert_eq!(keyed, open_list_order(&a, &b), "{a:?} against {b:?}");
            }
        }
    }

    #[test]
    fn traced_and_untraced_searches_find_the_same() {
        let frontiers: [Frontier; 6] = [
            Frontier::Stack(Order::Lowest),
            Frontier::Stack(Order::Highest),
            Frontier::Queue,
            Frontier::dijkstra(),
            Frontier::greedy(),
            Frontier::astar(),
        ];
        for seed in 1..=20 {
            let grid = Grid::random([14, 12, if seed % 2 == 0 { 1 } else { 3 }], 30, seed);
            let goal = grid.walls.len() - 1;
            let space = GridSpace { grid: &grid, goal };
            for frontier in &frontiers {
                let mut steps = Vec::new();
                let traced = search(&space, 0, goal, frontier, Some(&mut steps));
                assert_eq!(search(&space, 0, goal, frontier, None), traced, "seed {seed}, {frontier:?}");
            }
        }
    }

    /// Doubles around `x`, `n` steps of one unit in the last place either way.
    fn around(x: f64, n: i64) -> impl Iterator<Item = f64> {
        (-n..=n).map(move |k| f64::from_bits((x.to_bits() as i64 + k) as u64))
    }

    #[test]
    fn quantise_is_the_rounded_multiple_of_1e_9() {
        let mut xs: Vec<f64> =
            vec![0.0, -0.0, 1.1 + 2.2, 3.3, f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 1e300, -1e300];
        // Every half-way point of the grid at every magnitude, the edges of the fast path
        // (y = 0.5 and y = 2^52) and the largest costs a data file can hold.
        for e in -10..=13 {
            for m in [0.5, 1.5, 2.5, 7.5, 123.5, 999.5] {
                for sign in [1.0, -1.0] {
                    xs.extend(around(sign * m * 10f64.powi(e) * 1e-9, 300));
                }
            }
        }
        for sign in [1.0, -1.0] {
            xs.extend(around(sign * 0.5e-9, 3000));
            xs.extend(around(sign * 4_503_599_627_370_496.0e-9, 3000));
            xs.extend(around(sign * 9_007_199_254_740_992.0e-9, 300));
        }
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = f64::from_bits(state);
            if x.is_finite() {
                xs.push(x);
                xs.push((state % 1_000_000) as f64 * 0.1 - 50_000.0);
            }
        }
        for x in xs {
            assert_eq!(quantise(x), (x * 1e9).round() as i64, "quantise({x:e})");
        }
    }
}
