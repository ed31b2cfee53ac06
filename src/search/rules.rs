//! The rules of one search step, each a small function a student writes (the tasks of the Path
//! planning chapter): what happens to a successor (`relax`, `stack_push`), which open-list entry
//! comes out first (`open_list_order`) and which is left over (`is_stale`), and the path from the
//! parents (`walk_back`) and what it costs (`path_cost`). The loop that calls them is
//! [`super::engine::search`].

use std::cmp::Ordering;

use super::SearchSpace;
use super::engine::Order;

/// What happened to one successor of an expanded node.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Outcome {
    /// Put into the frontier for the first time.
    New,
    /// Pushed on the stack again (its older entry is superseded).
    Repushed,
    /// Already in the frontier; a strictly cheaper g replaced the old one.
    Improved {
        /// The g it had.
        #[serde(serialize_with = "crate::fixed::shown::one")]
        old_g: f64,
    },
    /// Already expanded; a strictly cheaper g reopened it.
    Reopened {
        /// The g it was expanded with.
        #[serde(serialize_with = "crate::fixed::shown::one")]
        old_g: f64,
    },
    /// Already in the frontier, and this way is not cheaper (or the policy never updates).
    InFrontier {
        /// The g of the entry already there (kept).
        #[serde(serialize_with = "crate::fixed::shown::one")]
        g: f64,
    },
    /// Already expanded, and not reopened.
    Expanded,
}

impl Outcome {
    /// Whether the successor went into the frontier.
    pub fn inserted(&self) -> bool {
        matches!(self, Outcome::New | Outcome::Repushed | Outcome::Improved { .. } | Outcome::Reopened { .. })
    }
}

/// Where a node stands when a successor of the expanded node reaches it: what [`relax`] and
/// [`stack_push`] decide from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Seen {
    /// Never reached before.
    Unseen,
    /// Waiting in the frontier, with the g of its entry (on a stack: of its latest entry).
    Open {
        /// Its g.
        g: f64,
    },
    /// Already expanded, with the g it was expanded with.
    Closed {
        /// Its g.
        g: f64,
    },
}

/// What a queue or a priority frontier does with one successor reached with path cost `g`.
///
/// **Task** `relax` (`scripts/task.sh start relax`). The successor stands as `seen`; `g` is the
/// cost of the new way to it, g(parent) + c(parent, successor). Return
/// - `New` when it was never seen: it goes into the frontier;
/// - with `improve` (Dijkstra and A*), when the new way is strictly cheaper than the g it has:
///   `Improved { old_g }` if it waits in the frontier (its entry is replaced), `Reopened { old_g }`
///   if it was expanded (it goes back into the frontier; with costs ≥ 0 only an inconsistent
///   heuristic makes that happen);
/// - otherwise nothing changes: `InFrontier { g }` with the g of the entry that stays, or
///   `Expanded`. Without `improve` (breadth-first, greedy) a node is never replaced.
///
/// "Strictly cheaper" is decided on the grid of 1e-9 that the priority keys use
/// (`quantise(g) < quantise(old_g)`): 1.1 + 2.2 and 3.3 are a tie, and a tie keeps the older
/// entry. Checked by `tests/tasks/search.rs` and the pinned traces of Dijkstra and A*.
pub fn relax(seen: Seen, g: f64, improve: bool) -> Outcome {
    match seen {
        Seen::Unseen => Outcome::New,
        Seen::Open { g: old_g } if improve && quantise(g) < quantise(old_g) => Outcome::Improved { old_g },
        Seen::Closed { g: old_g } if improve && quantise(g) < quantise(old_g) => Outcome::Reopened { old_g },
        Seen::Open { g: old_g } => Outcome::InFrontier { g: old_g },
        Seen::Closed { .. } => Outcome::Expanded,
    }
}

/// Whether an entry taken from the frontier (or listed in its snapshot) is left over: its node
/// is expanded, or a cheaper entry has replaced it. A heap cannot take an entry out from the
/// middle, so a replaced one stays in it until it comes out, and is skipped then.
///
/// **Task** `stale_entry` (`scripts/task.sh start stale_entry`). The entry's node stands as
/// `seen` now; `g` is the path cost the entry was pushed with; `improve` is the frontier's rule
/// (true for Dijkstra and A*, whose entries [`relax`] replaces). Return `true` when the entry is
/// stale and must be skipped: the node is `Closed` (expanded already, by this entry or another),
/// or, with `improve`, it is `Open` with a g other than the entry's (a cheaper way replaced this
/// entry; compare the two exactly: the g the node has is the pushed g of the entry that
/// replaced it). Otherwise `false`: the entry is live, and without `improve` (stack, queue,
/// greedy) an entry of an open node always is. `Unseen` cannot come out of a frontier (a node
/// is seen from its first push on): `false`. Checked by `tests/tasks/search.rs` and every pinned
/// trace of the chapter, whose loop skips with it and whose open lists list only live entries.
pub fn is_stale(seen: Seen, g: f64, improve: bool) -> bool {
    match seen {
        Seen::Closed { .. } => true,
        Seen::Open { g: current } => improve && g != current,
        Seen::Unseen => false,
    }
}

/// What depth-first search does with the successors of the node it expands, in the order they go
/// onto the stack.
///
/// **Task** `stack_push` (`scripts/task.sh start stack_push`). `successors` are `(node, edge cost)`
/// in the space's order (on the course map: ascending node number); `seen(node)` says where a node
/// stands. Return every successor once, as `(node, edge cost, outcome)`, in the order they are
/// pushed: the entry pushed last is taken first, so with [`Order::Lowest`] the first successor of
/// the list must be pushed last (the list reversed), with [`Order::Highest`] the last one (the
/// list as it is). The outcome of each: `New` if it was never seen, `Repushed` if it is on the
/// stack already (pushed again, its older entry is superseded), `Expanded` if it was expanded
/// (it stays in the list, in its place, but is not pushed). Checked by `tests/tasks/search.rs` and
/// the pinned depth-first trace.
pub fn stack_push(
    successors: &[(usize, f64)],
    order: Order,
    seen: impl Fn(usize) -> Seen,
) -> Vec<(usize, f64, Outcome)> {
    let outcome = |v: usize| match seen(v) {
        Seen::Unseen => Outcome::New,
        Seen::Open { .. } => Outcome::Repushed,
        Seen::Closed { .. } => Outcome::Expanded,
    };
    let pushes = successors.iter().map(|&(v, c)| (v, c, outcome(v)));
    match order {
        Order::Lowest => pushes.rev().collect(),
        Order::Highest => pushes.collect(),
    }
}

/// The marker of "no parent" in a parent array: the start's.
pub const NO_PARENT: u32 = u32::MAX;

/// The path from the start to `goal`, read back along the parents.
///
/// **Task** `walk_back` (`scripts/task.sh start walk_back`). `parent[n]` is the node n was
/// reached from when it was expanded, or [`NO_PARENT`] for the start (node numbers are `u32`
/// here). Follow the parents from `goal` until `NO_PARENT` and return the nodes from the start to
/// the goal, both included (just `[goal]` when the goal is the start). The parents of nodes off the
/// path are there too: they must not appear. Checked by `tests/tasks/search.rs` and the pinned
/// breadth-first trace.
pub fn walk_back(parent: &[u32], goal: usize) -> Vec<usize> {
    let mut path = vec![goal];
    let mut p = parent[goal];
    while p != NO_PARENT {
        path.push(p as usize);
        p = parent[p as usize];
    }
    path.reverse();
    path
}

/// What a path costs: the sum of its edge costs, whatever the search that found it ranked by.
///
/// **Task** `path_cost` (`scripts/task.sh start path_cost`). `path` lists nodes of `space`, from
/// the start to the goal; each step u → v must be an edge: v is one of u's successors, as
/// `space.successors(u, visit)` lists them with `visit(v, cost)`. Return `Some` of the sum of the
/// costs of its edges, added from the start on (0 for a path of one node, the start that is the
/// goal); if u lists v more than once, count the cheapest of those edges. `None` when a step is
/// not an edge of the space, and for an empty list (no path). Checked by `tests/tasks/search.rs`
/// and every pinned trace of the chapter: its cost line is this sum of the path it prints.
pub fn path_cost<S: SearchSpace>(space: &S, path: &[usize]) -> Option<f64> {
    if path.is_empty() {
        return None;
    }
    let mut total = 0.0;
    for pair in path.windows(2) {
        let mut cheapest: Option<f64> = None;
        space.successors(pair[0], |v, c| {
            if v == pair[1] && cheapest.is_none_or(|best| c < best) {
                cheapest = Some(c);
            }
        });
        total += cheapest?;
    }
    Some(total)
}

/// An entry of a priority frontier as [`open_list_order`] compares them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The node.
    pub node: usize,
    /// Its path cost g.
    pub g: f64,
    /// Its priority key: g, h or f = g + h.
    pub key: f64,
}

/// Which of two entries a priority frontier gives back first.
///
/// **Task** `open_list_order` (`scripts/task.sh start open_list_order`). Return `Less` when `a`
/// is taken before `b`, `Greater` when `b` is taken before `a` (`Equal` only for the same node with
/// the same key and g): the smaller key first; on equal keys the larger g (the deeper node); on
/// equal keys and g the lower node number. Keys and g are compared on the grid of 1e-9
/// (`quantise`), so that 1.1 + 2.2 and 3.3 are equal. Checked by `tests/tasks/search.rs` and the
/// pinned traces of greedy search and A*.
pub fn open_list_order(a: &Candidate, b: &Candidate) -> Ordering {
    quantise(a.key).cmp(&quantise(b.key)).then(quantise(b.g).cmp(&quantise(a.g))).then(a.node.cmp(&b.node))
}

/// Keys are compared on a grid of 1e-9, so that 1.1 + 2.2 and 3.3 tie as a person expects.
///
/// The same as `(x * 1e9).round() as i64` (the unit test below compares them), without the call
/// into the maths library that `f64::round` makes on x86-64: the open list calls this four times
/// per comparison. From 0.5 to 2^52, adding ±0.5 to y is exact and the cast truncates towards
/// zero; below 0.5 the answer is 0; from 2^52 on, every double is a whole number already.
pub(crate) fn quantise(x: f64) -> i64 {
    let y = x * 1e9;
    if y.abs() < 0.5 {
        0
    } else if y.abs() < 4_503_599_627_370_496.0 {
        (y + 0.5_f64.copysign(y)) as i64
    } else {
        y as i64
    }
}
