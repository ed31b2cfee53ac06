//! Answer key for the Path-planning chapter (report Part IV).

mod common;
use common::{assert_data, assert_report, assert_report_close, pin_text};

use uas::data::DataFile;
use uas::search::{
    Algorithm, Graph, Order, Trace, astar_trace, bfs_trace, check_heuristic, dfs_trace, dijkstra_trace,
    greedy_trace, trace,
};

use proptest::prelude::*;
use std::collections::VecDeque;
use uas::search::{Frontier, GridSpace, search};
use uas::search::{Grid, GridError, Planner, compare_planners};

#[path = "search/cross_checks.rs"]
mod cross_checks;
#[path = "search/graph_file.rs"]
mod graph_file;
#[path = "search/mazes.rs"]
mod mazes;

fn course() -> Graph {
    Graph::load(uas::cli::bundled_data("course-graph.toml")).expect("bundled map is valid")
}

fn names(g: &Graph, nodes: &[usize]) -> Vec<String> {
    nodes.iter().map(|&i| g.names[i].clone()).collect()
}

fn path_of(g: &Graph, a: Algorithm) -> (Vec<String>, f64, usize) {
    let t = trace(g, a);
    (names(g, t.result.path.as_ref().expect("a path")), t.result.cost, t.result.expanded)
}

/// A cost to the report's one decimal, as a string: compared exactly, shown as the report prints it.
fn fixed1(x: f64) -> String {
    uas::fixed::fixed(x, 1).to_string()
}

fn s(list: &str) -> Vec<String> {
    list.split_whitespace().map(String::from).collect()
}

fn signed(c: [usize; 3]) -> [i64; 3] {
    c.map(|v| v as i64)
}

// ---- §4.1–4.5: the traces the book shows ----

#[test]
fn traces_are_pinned() {
    let g = course();
    // Through the functions the pages name, so that a student's replacement of one is checked.
    let exercises: [(&str, fn(&Graph) -> Trace); 6] = [
        ("dfs_trace", |g| dfs_trace(g, Order::Lowest)),
        ("dfs_trace_highest", |g| dfs_trace(g, Order::Highest)),
        ("bfs_trace", bfs_trace),
        ("dijkstra_trace", dijkstra_trace),
        ("greedy_trace", greedy_trace),
        ("astar_trace", astar_trace),
    ];
    for (name, exercise) in exercises {
        pin_text!(name, exercise(&g).to_string());
    }
}

#[test]
fn summary_is_pinned() {
    pin_text!("search_summary", uas::search::summary_table(&course()));
}

#[test]
fn heuristic_check_is_pinned() {
    pin_text!("heuristic_check", check_heuristic(&course()).to_string());
}

/// §4.1.1: lowest-first DFS finds the report's 19-edge path of cost 66.4, having expanded every
/// node but the goal; s4, s8 and s14 are the only expansions that add nothing to the stack.
#[test]
fn dfs_lowest_matches_the_report_path() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::DfsLowest);
    let report_path = s("s0 s1 s2 s5 s9 s12 s16 s21 s22 s20 s15 s11 s7 s6 s10 s13 s18 s17 s19 s23");
    assert_report("the lowest-first DFS path", path, report_path, "course-graph.toml");
    assert_report_close("the lowest-first DFS path cost", cost, 66.4, 1e-9, "course-graph.toml");
    assert_report("the lowest-first DFS expansions", expanded, 23, "course-graph.toml");
    let t = trace(&g, Algorithm::DfsLowest);
    assert_data(
        "the lowest-first DFS's terminal nodes (search/dfs.md)",
        names(&g, &t.terminal_nodes()),
        s("s4 s8 s14"),
        "course-graph.toml",
    );
    assert_data(
        "the lowest-first DFS's expansion order (search/dfs.md)",
        names(&g, &t.expansion_order()),
        s("s0 s1 s2 s5 s4 s9 s12 s16 s21 s22 s20 s15 s11 s7 s3 s8 s6 s10 s13 s18 s14 s17 s19"),
        "course-graph.toml",
    );
}

/// §4.1.2: highest-first DFS runs straight down s0 s3 s8 s11 s15 s20 s22 s23, cost 23.6.
#[test]
fn dfs_highest_matches_the_report() {
    let (path, cost, expanded) = path_of(&course(), Algorithm::DfsHighest);
    assert_report("the highest-first DFS path", path, s("s0 s3 s8 s11 s15 s20 s22 s23"), "course-graph.toml");
    assert_report_close("the highest-first DFS path cost", cost, 23.6, 1e-9, "course-graph.toml");
    assert_report("the highest-first DFS expansions", expanded, 7, "course-graph.toml");
}

/// §4.2: BFS ends with s12 → s23 (the report prints s22), 5 edges, cost 22.3; 18 nodes expanded
/// before the goal is taken (19 taken, as the report counts), 5 of them childless.
#[test]
fn bfs_fewest_edges_but_not_cheapest() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::Bfs);
    assert_report("the BFS path", path, s("s0 s2 s5 s9 s12 s23"), "course-graph.toml");
    assert_report_close("the BFS path cost", cost, 22.3, 1e-9, "course-graph.toml");
    assert_report("the BFS expansions", expanded, 18, "course-graph.toml");
    assert_report(
        "the BFS's terminal nodes",
        names(&g, &trace(&g, Algorithm::Bfs).terminal_nodes()),
        s("s4 s8 s10 s14 s17"),
        "course-graph.toml",
    );
    let (_, dijkstra, _) = path_of(&g, Algorithm::Dijkstra);
    assert!(
        cost > dijkstra,
        "BFS's path costs {cost:.1}, Dijkstra's {dijkstra:.1}: the page (search/bfs.md) says BFS's costs more \
         (it minimises edges, not cost); if your data makes them equal, update the page and this test"
    );
}

/// §4.3: Dijkstra's path and cost, with s16 and s21 never expanded.
#[test]
fn dijkstra_matches_the_report() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::Dijkstra);
    assert_report("Dijkstra's path", path, s("s0 s3 s7 s11 s14 s15 s19 s23"), "course-graph.toml");
    assert_report_close("Dijkstra's path cost", cost, 18.1, 1e-9, "course-graph.toml");
    assert_report("Dijkstra's expansions", expanded, 21, "course-graph.toml");
    let order = names(&g, &trace(&g, Algorithm::Dijkstra).expansion_order());
    let unexpanded: Vec<String> =
        g.names.iter().filter(|n| !order.contains(n) && *n != "s23").cloned().collect();
    assert_report("the nodes Dijkstra leaves unexpanded", unexpanded, s("s16 s21"), "course-graph.toml");
    // The report's steps 1-4 and 12: s0, s3, s7, s1 first; s9 twelfth.
    assert_report(
        "Dijkstra's first four expansions",
        order[..4].to_vec(),
        s("s0 s3 s7 s1"),
        "course-graph.toml",
    );
    assert_report("Dijkstra's twelfth expansion", order[11].as_str(), "s9", "course-graph.toml");
}

/// §4.4: greedy reaches s23 from s17 (the report writes s23(s18)); 7 expanded, cost 24.6.
#[test]
fn greedy_matches_the_report_path() {
    let (path, cost, expanded) = path_of(&course(), Algorithm::Greedy);
    assert_report("the greedy path", path, s("s0 s2 s6 s10 s13 s18 s17 s23"), "course-graph.toml");
    assert_report_close("the greedy path cost", cost, 24.6, 1e-9, "course-graph.toml");
    assert_report("the greedy expansions", expanded, 7, "course-graph.toml");
}

/// §4.5: A* expands s18 (f 17.8) before s15 (f 18.8): 11 expansions, not the report's 10.
#[test]
fn astar_expands_s18_before_s15() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::AStar);
    assert_report("the A* path", path, s("s0 s3 s7 s11 s14 s15 s19 s23"), "course-graph.toml");
    assert_report_close("the A* path cost", cost, 18.1, 1e-9, "course-graph.toml");
    // The report counts 10 expansions; the erratum of book/src/search/astar.md gives ours.
    assert_data(
        "A*'s expansions (the erratum of search/astar.md: 11, not the report's 10)",
        expanded,
        11,
        "course-graph.toml",
    );
    let order = names(&g, &trace(&g, Algorithm::AStar).expansion_order());
    assert_data(
        "A*'s expansion order (the erratum of search/astar.md: s18 at step 9, then s15)",
        order,
        s("s0 s2 s3 s7 s6 s10 s11 s14 s18 s15 s19"),
        "course-graph.toml",
    );
}

/// The course heuristic is neither admissible nor consistent; s11 and s15 fail on certain values.
/// A star around node 0: node i (1..) is reached over one edge with cost `g[i]` and has
/// estimate `h[i]`; the goal is a node no edge reaches, so the search expands every leaf and the
/// order it takes them in is decided by the frontier's key and its tie-break alone.
struct Star {
    g: Vec<f64>,
    h: Vec<f64>,
}

impl uas::search::SearchSpace for Star {
    fn node_count(&self) -> usize {
        self.g.len() + 1
    }
    fn successors(&self, node: usize, mut visit: impl FnMut(usize, f64)) {
        if node == 0 {
            (1..self.g.len()).for_each(|i| visit(i, self.g[i]));
        }
    }
    fn heuristic(&self, node: usize) -> f64 {
        self.h.get(node).copied().unwrap_or(0.0)
    }
    fn name(&self, node: usize) -> String {
        format!("n{node}")
    }
}

fn expansion_order(space: &Star, frontier: &uas::search::Frontier) -> Vec<usize> {
    use uas::search::SearchSpace;
    let goal = space.node_count() - 1; // unreachable
    let mut steps = Vec::new();
    let r = uas::search::search(space, 0, goal, frontier, Some(&mut steps));
    assert!(r.path.is_none());
    steps.iter().map(|s| s.node).skip(1).collect()
}

/// The tie-break rule of the chapter's conventions, pinned on its own (the maze snapshots depend
/// on it too, but only indirectly): equal keys, to 1e-9, go to the larger g first, then to the
/// lower node number.
#[test]
fn priority_ties_go_to_the_larger_g_then_the_lower_node() {
    use uas::search::Frontier;
    // Greedy (key h). Nodes 1-4 tie at h = 5; 5 ties with them to within 1e-9; 6 does not.
    let star = Star {
        g: vec![0.0, 1.0, 2.0, 3.0, 3.0, 4.0, 9.0],
        h: vec![0.0, 5.0, 5.0, 5.0, 5.0, 5.0 + 1e-12, 5.0 + 1e-6],
    };
    // 5 first (largest g among the ties), then 3 before 4 (same g: lower number), then 2, then 1;
    // 6 last, whatever its g, because its key is larger.
    assert_eq!(expansion_order(&star, &Frontier::greedy()), vec![5, 3, 4, 2, 1, 6]);
    // A* (key g + h): 1, 2 and 3 all have f = 6; the deepest, 3, goes first.
    let star = Star { g: vec![0.0, 1.0, 2.0, 4.0, 0.5], h: vec![0.0, 5.0, 4.0, 2.0, 7.0] };
    assert_eq!(expansion_order(&star, &Frontier::astar()), vec![3, 2, 1, 4]);
    // Dijkstra (key g): equal g, so only the node number is left to decide.
    let star = Star { g: vec![0.0, 2.0, 1.0, 2.0, 1.0], h: vec![0.0; 5] };
    assert_eq!(expansion_order(&star, &Frontier::dijkstra()), vec![2, 4, 1, 3]);
}

#[test]
fn course_heuristic_is_not_admissible() {
    let g = course();
    let c = check_heuristic(&g);
    assert!(!c.admissible() && !c.consistent());
    let bad: Vec<_> = c.nodes.iter().filter(|n| !n.admissible).map(|n| g.names[n.node].clone()).collect();
    assert_data(
        "the nodes whose h overestimates (search/astar.md)",
        bad,
        s("s4 s8 s11 s15 s20"),
        "course-graph.toml",
    );
    let true_cost = |node: &str| c.nodes[g.node(node).unwrap()].true_cost.unwrap();
    // The page's two examples, on certain edge costs: s15 → s19 → s23 and s11 → s14 → s15 → s19 → s23.
    assert_data(
        "the true cost from s15 (s15 → s19 → s23)",
        fixed1(true_cost("s15")),
        fixed1(3.2 + 2.8),
        "course-graph.toml",
    );
    assert_data(
        "the true cost from s11 (s11 → s14 → s15 → s19 → s23)",
        fixed1(true_cost("s11")),
        fixed1(4.1 + 1.4 + 3.2 + 2.8),
        "course-graph.toml",
    );
    // With h = 0 (admissible and consistent) A* is Dijkstra: same cost.
    let zero = g.with_heuristic(vec![0.0; 24]);
    assert!(check_heuristic(&zero).consistent());
    let astar = trace(&zero, Algorithm::AStar).result.cost;
    let dijkstra = trace(&g, Algorithm::Dijkstra).result.cost;
    assert!((astar - dijkstra).abs() < 1e-9, "A* with h = 0 costs {astar}, Dijkstra {dijkstra}: they must agree");
}

/// A heuristic that is admissible but not consistent makes A* reopen a node, and the answer
/// stays optimal. Graph: a-b 1, a-c 4, b-c 1, c-d 5 (goal d).
#[test]
fn inconsistent_admissible_heuristic_reopens() {
    let text = r#"
nodes = ["a", "b", "c", "d"]
start = "a"
goal = "d"
heuristic = { a = 0, b = 5, c = 0, d = 0 }
[[edge]]
between = ["a", "b"]
cost = 1
[[edge]]
between = ["a", "c"]
cost = 4
[[edge]]
between = ["b", "c"]
cost = 1
[[edge]]
between = ["c", "d"]
cost = 5
"#;
    let g = Graph::from_file(&DataFile::from_text("tiny.toml", text)).unwrap();
    let c = check_heuristic(&g);
    assert!(c.admissible() && !c.consistent());
    let t = trace(&g, Algorithm::AStar);
    assert_eq!(t.result.reopened, 1);
    assert!((t.result.cost - 7.0).abs() < 1e-12);
}

/// The report's greedy table (§4.4), step by step: the node taken and the frontier values it
/// lists after each step (in its order, the next one on the right) agree with ours.
#[test]
fn greedy_frontiers_match_the_report_table() {
    let g = course();
    let t = trace(&g, Algorithm::Greedy);
    let report: [&str; 7] = [
        "s1(15.5) s3(15.1) s2(11.0)",
        "s1(15.5) s3(15.1) s5(10.8) s6(10.2)",
        "s1(15.5) s3(15.1) s5(10.8) s7(12.4) s10(6.7)",
        "s1(15.5) s3(15.1) s5(10.8) s7(12.4) s13(7.3)",
        "s1(15.5) s3(15.1) s5(10.8) s7(12.4) s9(8.6) s18(5.1)",
        "s1(15.5) s3(15.1) s5(10.8) s7(12.4) s9(8.6) s14(6.7) s17(3.2)",
        "s1(15.5) s3(15.1) s5(10.8) s7(12.4) s9(8.6) s14(6.7) s12(5.1) s19(2.8) s23(0.0)",
    ];
    for (k, listed) in report.iter().enumerate() {
        let mut theirs: Vec<String> = listed.split_whitespace().map(String::from).collect();
        theirs.sort();
        let mut ours: Vec<String> = t.steps[k]
            .frontier
            .iter()
            .map(|e| format!("{}({})", g.names[e.node], uas::fixed::fixed(e.value, 1)))
            .collect();
        ours.sort();
        assert_report(&format!("greedy's frontier after step {}", k + 1), ours, theirs, "course-graph.toml");
    }
}

/// The report's A* table (§4.5): the values it lists agree with ours except s3 (17.8 there, from
/// h = 15.6) and its step 9, where it expands s15 instead of s18 (see the erratum).
#[test]
fn astar_values_match_the_report_table() {
    let g = course();
    let t = trace(&g, Algorithm::AStar);
    let value = |step: usize, node: &str| {
        let n = g.node(node).unwrap();
        t.steps[step - 1].frontier.iter().find(|e| e.node == n).map(|e| (e.value * 10.0).round() / 10.0)
    };
    for (step, node, f) in [
        (1, "s2", 16.4),
        (1, "s1", 20.0),
        (2, "s6", 18.8),
        (2, "s5", 19.8),
        (3, "s7", 16.8),
        (3, "s8", 20.6),
        (4, "s6", 16.0),
        (4, "s11", 18.3),
        (5, "s10", 14.5),
        (6, "s13", 19.1),
        (7, "s14", 17.4),
        (7, "s15", 19.3),
        (7, "s13", 19.1),
        (8, "s18", 17.8),
        (8, "s15", 18.8),
        (8, "s13", 19.1),
        (9, "s17", 19.5),
        (10, "s19", 18.1),
        (10, "s20", 21.4),
        (11, "s23", 18.1),
    ] {
        assert_report(
            &format!("A*'s f of {node} in the open list after step {step}"),
            value(step, node),
            Some(f),
            "course-graph.toml",
        );
    }
    assert_data(
        "A*'s f of s3 after step 1 (the erratum of search/astar.md: the report has 17.8)",
        value(1, "s3"),
        Some(17.3),
        "course-graph.toml",
    );
}

/// The erratum of §4.5, step 1: the report's A* table implies h(s3) = 15.6, its greedy trace
/// uses 15.1 (the data's). Either value leaves every search's expansion order and path as they are.
#[test]
fn either_h_of_s3_leaves_every_trace_unchanged() {
    let g = course();
    let mut h = g.heuristic.clone();
    h[g.node("s3").unwrap()] = 15.6;
    let report = g.with_heuristic(h);
    for a in Algorithm::ALL {
        let (ours, theirs) = (trace(&g, a), trace(&report, a));
        assert_data(
            &format!("{a:?} with h(s3) = 15.6 (search/astar.md): its expansion order"),
            names(&report, &theirs.expansion_order()),
            names(&g, &ours.expansion_order()),
            "course-graph.toml",
        );
        assert_data(
            &format!("{a:?} with h(s3) = 15.6: its path"),
            theirs.result.path,
            ours.result.path,
            "course-graph.toml",
        );
    }
}

/// The report's Dijkstra tables (§4.3), as far as they survive the conversion: the node expanded
/// at each numbered step and the g values it writes for the successors it updates.
#[test]
fn dijkstra_values_match_the_report_tables() {
    let g = course();
    let t = trace(&g, Algorithm::Dijkstra);
    for (step, expanded, updates) in [
        (1, "s0", vec![("s1", 4.5), ("s2", 5.4), ("s3", 2.2)]),
        (2, "s3", vec![("s7", 4.4), ("s8", 5.4)]),
        (3, "s7", vec![("s6", 5.8), ("s11", 6.6)]),
        (4, "s1", vec![("s4", 6.7)]),
        (7, "s6", vec![("s10", 7.8)]),
        (8, "s11", vec![("s14", 10.7), ("s15", 12.6)]),
        (12, "s9", vec![("s12", 16.3)]),
        (13, "s14", vec![("s15", 12.1), ("s18", 12.7)]),
        (15, "s15", vec![("s19", 15.3), ("s20", 14.1)]),
    ] {
        let s = &t.steps[step - 1];
        assert_report(
            &format!("Dijkstra's node taken at step {step}"),
            g.names[s.node].as_str(),
            expanded,
            "course-graph.toml",
        );
        let inserted: Vec<(String, f64)> = s
            .successors
            .iter()
            .filter(|x| x.outcome.inserted())
            .map(|x| (g.names[x.node].clone(), (x.g * 10.0).round() / 10.0))
            .collect();
        let expected: Vec<(String, f64)> = updates.iter().map(|&(n, v)| (n.to_string(), v)).collect();
        assert_report(
            &format!("the g values Dijkstra writes at step {step}"),
            inserted,
            expected,
            "course-graph.toml",
        );
    }
    assert_report(
        "the g of s9, taken by Dijkstra at step 12",
        fixed1(t.steps[11].g),
        fixed1(10.3),
        "course-graph.toml",
    );
}
