//! The course map of report §4.1–4.6: named nodes, weighted edges, a heuristic h(n) to the goal
//! and (for the figure only) node positions, read from a TOML data file with errors that name the
//! file, the line and the field.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde::Deserialize;

use crate::data::{DataError, DataFile, require_finite};

use super::SearchSpace;

/// A weighted graph with a heuristic, as the search chapter uses it. Nodes are numbered in the
/// order of the file's `nodes` list: "lowest number first" means earliest in that list.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    /// Node names, in the file's order (the node numbers).
    pub names: Vec<String>,
    /// `adjacency[u]` holds `(v, cost)`, sorted by `v`.
    pub adjacency: Vec<Vec<(usize, f64)>>,
    /// h(n): the estimate of the cost from n to the goal.
    pub heuristic: Vec<f64>,
    /// Drawing positions (assumed: the report has no coordinates); `None` if the file has none.
    pub positions: Option<Vec<(f64, f64)>>,
    /// The start node.
    pub start: usize,
    /// The goal node.
    pub goal: usize,
    /// Whether the edges are one-way; otherwise each is both ways.
    pub directed: bool,
    /// Every edge once, as in the file: `(u, v, cost)`.
    pub edges: Vec<(usize, usize, f64)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGraph {
    nodes: Vec<String>,
    start: String,
    goal: String,
    #[serde(default)]
    directed: bool,
    heuristic: Option<BTreeMap<String, f64>>,
    position: Option<BTreeMap<String, Vec<f64>>>,
    #[serde(default)]
    edge: Vec<RawEdge>,
    #[allow(dead_code)]
    constraints: Option<toml::Table>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEdge {
    between: Vec<String>,
    cost: Option<f64>,
    #[allow(dead_code)]
    status: Option<String>,
    #[allow(dead_code)]
    note: Option<String>,
}

/// How sure an edge's cost is, as the course graph's header defines the words (informative only:
/// no search reads it).
pub const EDGE_STATUSES: [&str; 4] = ["certain", "inferred", "assumed", "probable"];

/// The largest graph a file may describe: every search prints each step of its trace, so a
/// bigger map gives no readable answer. With each cost at most
/// [`MAX_DATA_MAGNITUDE`](crate::data::MAX_DATA_MAGNITUDE), no path cost can overflow.
pub const MAX_NODES: usize = 10_000;
/// See [`MAX_NODES`].
pub const MAX_EDGES: usize = 100_000;

impl Graph {
    /// Reads and checks a graph file (see `examples/data/course-graph.toml` for the format).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        Self::from_file(&DataFile::read(path)?)
    }

    /// Checks a graph file already read: every node named once, every edge between two known
    /// nodes with a finite cost ≥ 0 and no edge twice, a heuristic value ≥ 0 for every node.
    pub fn from_file(file: &DataFile) -> Result<Self, DataError> {
        let raw: RawGraph = file.parse()?;
        if raw.nodes.is_empty() {
            return Err(file.error("nodes", "expected a list of at least one node name, found an empty list"));
        }
        if raw.nodes.len() > MAX_NODES || raw.edge.len() > MAX_EDGES {
            return Err(file.error(
                if raw.nodes.len() > MAX_NODES { "nodes" } else { "edge" },
                format!(
                    "expected at most {MAX_NODES} nodes and {MAX_EDGES} edges (the traces print every step), \
                     found {} nodes and {} edges",
                    raw.nodes.len(),
                    raw.edge.len()
                ),
            ));
        }
        let mut index = HashMap::new();
        for (i, name) in raw.nodes.iter().enumerate() {
            if name.trim().is_empty() {
                return Err(file.error(&format!("nodes[{i}]"), "expected a node name, found an empty string"));
            }
            // The book inlines the traces as JSON in a <script> element: a `<` in a name could
            // close it ("</script>") and break the page's explorer.
            if name.contains(['<', '>', '&']) {
                return Err(file.error(
                    &format!("nodes[{i}]"),
                    format!("expected a node name without <, > or &, found `{name}`"),
                ));
            }
            if index.insert(name.clone(), i).is_some() {
                return Err(file.error(
                    &format!("nodes[{i}]"),
                    format!("node `{name}` is listed twice; expected each node once"),
                ));
            }
        }
        let known = |field: &str, name: &str| -> Result<usize, DataError> {
            index.get(name).copied().ok_or_else(|| {
                file.error(field, format!("unknown node `{name}`; expected one of the names in `nodes`"))
            })
        };
        let start = known("start", &raw.start)?;
        let goal = known("goal", &raw.goal)?;

        let n = raw.nodes.len();
        let mut adjacency = vec![Vec::new(); n];
        let mut edges = Vec::new();
        let mut seen: HashMap<(usize, usize), usize> = HashMap::new();
        for (i, e) in raw.edge.iter().enumerate() {
            let field = format!("edge[{i}]");
            // Issue 30, class 6: any word was taken; the file's header defines these four.
            if let Some(status) = &e.status {
                if !EDGE_STATUSES.contains(&status.as_str()) {
                    return Err(file.error(
                        &format!("{field}.status"),
                        format!(
                            "expected one of {EDGE_STATUSES:?} (see the file's header), found {status:?}"
                        ),
                    ));
                }
            }
            if e.between.len() != 2 {
                return Err(file.error(
                    &format!("{field}.between"),
                    format!("expected two node names, found {}", e.between.len()),
                ));
            }
            let u = known(&format!("{field}.between"), &e.between[0])?;
            let v = known(&format!("{field}.between"), &e.between[1])?;
            if u == v {
                return Err(file.error(
                    &format!("{field}.between"),
                    format!("edge from `{}` to itself; expected two different nodes", e.between[0]),
                ));
            }
            let cost = match e.cost {
                None => {
                    return Err(
                        file.error(&field, "missing field `cost`; expected the edge's cost, a number ≥ 0")
                    );
                }
                Some(c) => require_finite(file, &format!("{field}.cost"), c)?,
            };
            if cost < 0.0 {
                return Err(
                    file.error(&format!("{field}.cost"), format!("expected a cost ≥ 0, found {cost}"))
                );
            }
            let key = if raw.directed { (u, v) } else { (u.min(v), u.max(v)) };
            if let Some(first) = seen.insert(key, i) {
                return Err(file.error(
                    &format!("{field}.between"),
                    format!(
                        "duplicate edge {}–{}: already given as edge {} (line {}); expected each edge once",
                        e.between[0],
                        e.between[1],
                        first + 1,
                        file.line_of(&format!("edge[{first}]")).map_or("?".into(), |l| l.to_string())
                    ),
                ));
            }
            adjacency[u].push((v, cost));
            if !raw.directed {
                adjacency[v].push((u, cost));
            }
            edges.push((u, v, cost));
        }
        for list in &mut adjacency {
            list.sort_by_key(|&(v, _)| v);
        }

        let Some(table) = raw.heuristic else {
            return Err(file.error(
                "heuristic",
                "missing table `[heuristic]`; expected h(n) for every node (greedy and A* need it)",
            ));
        };
        let mut heuristic = vec![f64::NAN; n];
        for (name, &h) in &table {
            let field = format!("heuristic.{name}");
            let i = known(&field, name)?;
            let h = require_finite(file, &field, h)?;
            if h < 0.0 {
                return Err(file.error(&field, format!("expected an estimate ≥ 0, found {h}")));
            }
            heuristic[i] = h;
        }
        if let Some(i) = heuristic.iter().position(|h| h.is_nan()) {
            return Err(file.error(
                "heuristic",
                format!(
                    "missing heuristic for node `{}`; expected h(n) for every node in `nodes`",
                    raw.nodes[i]
                ),
            ));
        }

        let positions = match raw.position {
            None => None,
            Some(table) => {
                let mut p = vec![None; n];
                for (name, xy) in &table {
                    let field = format!("position.{name}");
                    let i = known(&field, name)?;
                    if xy.len() != 2 {
                        return Err(
                            file.error(&field, format!("expected [x, y], two finite numbers, found {xy:?}"))
                        );
                    }
                    require_finite(file, &format!("{field}[0]"), xy[0])?;
                    require_finite(file, &format!("{field}[1]"), xy[1])?;
                    p[i] = Some((xy[0], xy[1]));
                }
                if let Some(i) = p.iter().position(Option::is_none) {
                    return Err(file.error(
                        "position",
                        format!(
                            "missing position for node `{}`; give every node one, or leave out the table",
                            raw.nodes[i]
                        ),
                    ));
                }
                Some(p.into_iter().flatten().collect())
            }
        };

        Ok(Graph {
            names: raw.nodes,
            adjacency,
            heuristic,
            positions,
            start,
            goal,
            directed: raw.directed,
            edges,
        })
    }

    /// The node numbered by `name`, if there is one.
    pub fn node(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The cost of the edge u → v, if there is one.
    pub fn cost(&self, u: usize, v: usize) -> Option<f64> {
        self.adjacency[u].iter().find(|&&(w, _)| w == v).map(|&(_, c)| c)
    }

    /// The same graph with another heuristic (for experiments and tests).
    pub fn with_heuristic(&self, heuristic: Vec<f64>) -> Graph {
        Graph { heuristic, ..self.clone() }
    }
}

impl SearchSpace for Graph {
    fn node_count(&self) -> usize {
        self.names.len()
    }
    fn successors(&self, node: usize, mut visit: impl FnMut(usize, f64)) {
        for &(v, c) in &self.adjacency[node] {
            visit(v, c);
        }
    }
    fn heuristic(&self, node: usize) -> f64 {
        self.heuristic[node]
    }
    fn name(&self, node: usize) -> String {
        self.names[node].clone()
    }
}
