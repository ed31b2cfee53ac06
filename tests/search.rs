//! Answer key for the Path-planning chapter (report Part IV).

mod common;
use common::pin_text;

use uas::data::DataFile;
use uas::search::{
    Algorithm, Graph, Order, Trace, astar_trace, bfs_trace, check_heuristic, dfs_trace, dijkstra_trace, greedy_trace, trace,
};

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

fn s(list: &str) -> Vec<String> {
    list.split_whitespace().map(String::from).collect()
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
    assert_eq!(path, s("s0 s1 s2 s5 s9 s12 s16 s21 s22 s20 s15 s11 s7 s6 s10 s13 s18 s17 s19 s23"));
    assert!((cost - 66.4).abs() < 1e-9, "{cost}");
    assert_eq!(expanded, 23);
    let t = trace(&g, Algorithm::DfsLowest);
    assert_eq!(names(&g, &t.terminal_nodes()), s("s4 s8 s14"));
    assert_eq!(
        names(&g, &t.expansion_order()),
        s("s0 s1 s2 s5 s4 s9 s12 s16 s21 s22 s20 s15 s11 s7 s3 s8 s6 s10 s13 s18 s14 s17 s19")
    );
}

/// §4.1.2: highest-first DFS runs straight down s0 s3 s8 s11 s15 s20 s22 s23, cost 23.6.
#[test]
fn dfs_highest_matches_the_report() {
    let (path, cost, expanded) = path_of(&course(), Algorithm::DfsHighest);
    assert_eq!(path, s("s0 s3 s8 s11 s15 s20 s22 s23"));
    assert!((cost - 23.6).abs() < 1e-9);
    assert_eq!(expanded, 7);
}

/// §4.2: BFS ends with s12 → s23 (the report prints s22), 5 edges, cost 22.3; 18 nodes expanded
/// before the goal is taken (19 taken, as the report counts), 5 of them childless.
#[test]
fn bfs_fewest_edges_but_not_cheapest() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::Bfs);
    assert_eq!(path, s("s0 s2 s5 s9 s12 s23"));
    assert!((cost - 22.3).abs() < 1e-9);
    assert_eq!(expanded, 18);
    assert_eq!(names(&g, &trace(&g, Algorithm::Bfs).terminal_nodes()), s("s4 s8 s10 s14 s17"));
    let (_, dijkstra, _) = path_of(&g, Algorithm::Dijkstra);
    assert!(cost > dijkstra + 4.0, "BFS minimises edges, not cost");
}

/// §4.3: Dijkstra's path and cost, with s16 and s21 never expanded.
#[test]
fn dijkstra_matches_the_report() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::Dijkstra);
    assert_eq!(path, s("s0 s3 s7 s11 s14 s15 s19 s23"));
    assert!((cost - 18.1).abs() < 1e-9);
    assert_eq!(expanded, 21);
    let order = names(&g, &trace(&g, Algorithm::Dijkstra).expansion_order());
    assert!(!order.contains(&"s16".to_string()) && !order.contains(&"s21".to_string()));
    // The report's steps 1-4 and 12: s0, s3, s7, s1 first; s9 twelfth.
    assert_eq!(&order[..4], &s("s0 s3 s7 s1")[..]);
    assert_eq!(order[11], "s9");
}

/// §4.4: greedy reaches s23 from s17 (the report writes s23(s18)); 7 expanded, cost 24.6.
#[test]
fn greedy_matches_the_report_path() {
    let (path, cost, expanded) = path_of(&course(), Algorithm::Greedy);
    assert_eq!(path, s("s0 s2 s6 s10 s13 s18 s17 s23"));
    assert!((cost - 24.6).abs() < 1e-9);
    assert_eq!(expanded, 7);
}

/// §4.5: A* expands s18 (f 17.8) before s15 (f 18.8): 11 expansions, not the report's 10.
#[test]
fn astar_expands_s18_before_s15() {
    let g = course();
    let (path, cost, expanded) = path_of(&g, Algorithm::AStar);
    assert_eq!(path, s("s0 s3 s7 s11 s14 s15 s19 s23"));
    assert!((cost - 18.1).abs() < 1e-9);
    assert_eq!(expanded, 11);
    let order = names(&g, &trace(&g, Algorithm::AStar).expansion_order());
    assert_eq!(order, s("s0 s2 s3 s7 s6 s10 s11 s14 s18 s15 s19"));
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
    assert_eq!(bad, s("s4 s8 s11 s15 s20"));
    let s15 = &c.nodes[g.node("s15").unwrap()];
    assert!((s15.true_cost.unwrap() - 6.0).abs() < 1e-9); // s15-s19-s23 = 3.2 + 2.8
    // With h = 0 (admissible and consistent) A* is Dijkstra: same cost.
    let zero = g.with_heuristic(vec![0.0; 24]);
    assert!(check_heuristic(&zero).consistent());
    assert!((trace(&zero, Algorithm::AStar).result.cost - 18.1).abs() < 1e-9);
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

// ---- bad input: the graph reader names the file, the line and the field ----

fn bad(text: &str) -> uas::data::DataError {
    Graph::from_file(&DataFile::from_text("bad.toml", text)).unwrap_err()
}

const GOOD: &str = "nodes = [\"a\", \"b\", \"c\"]\nstart = \"a\"\ngoal = \"c\"\n[heuristic]\na = 2\nb = 1\nc = 0\n[[edge]]\nbetween = [\"a\", \"b\"]\ncost = 1.0\n[[edge]]\nbetween = [\"b\", \"c\"]\ncost = 1.0\n";

#[test]
fn good_graph_loads() {
    let g = Graph::from_file(&DataFile::from_text("good.toml", GOOD)).unwrap();
    assert_eq!(g.cost(1, 0), Some(1.0));
    assert_eq!(trace(&g, Algorithm::AStar).result.cost, 2.0);
}

#[test]
fn unknown_node_is_reported() {
    let e = bad(&GOOD.replace("between = [\"b\", \"c\"]", "between = [\"b\", \"x\"]"));
    assert_eq!((e.line, e.field.as_deref()), (Some(12), Some("edge[1].between")), "{e}");
    assert!(e.message.contains("unknown node `x`"), "{e}");
    let e = bad(&GOOD.replace("goal = \"c\"", "goal = \"z\""));
    assert_eq!((e.line, e.field.as_deref()), (Some(3), Some("goal")), "{e}");
}

#[test]
fn duplicate_edge_is_reported() {
    let e = bad(&format!("{GOOD}[[edge]]\nbetween = [\"b\", \"a\"]\ncost = 2.0\n"));
    assert_eq!((e.line, e.field.as_deref()), (Some(15), Some("edge[2].between")), "{e}");
    assert!(e.message.contains("duplicate edge b–a: already given as edge 1 (line 8)"), "{e}");
}

#[test]
fn negative_nan_and_missing_costs_are_reported() {
    let e = bad(&GOOD.replacen("cost = 1.0", "cost = -1.0", 1));
    assert_eq!((e.line, e.field.as_deref()), (Some(10), Some("edge[0].cost")), "{e}");
    assert!(e.message.contains("≥ 0"), "{e}");
    let e = bad(&GOOD.replacen("cost = 1.0", "cost = nan", 1));
    assert_eq!((e.line, e.field.as_deref()), (Some(10), Some("edge[0].cost")), "{e}");
    let e = bad(&GOOD.replacen("cost = 1.0\n", "", 1));
    assert_eq!((e.line, e.field.as_deref()), (Some(8), Some("edge[0]")), "{e}");
    assert!(e.message.contains("missing field `cost`"), "{e}");
}

#[test]
fn missing_heuristic_is_reported() {
    let e = bad(&GOOD.replace("b = 1\n", ""));
    assert_eq!((e.line, e.field.as_deref()), (Some(4), Some("heuristic")), "{e}");
    assert!(e.message.contains("missing heuristic for node `b`"), "{e}");
    let e = bad(&GOOD.replace("a = 2", "a = -2"));
    assert_eq!((e.line, e.field.as_deref()), (Some(5), Some("heuristic.a")), "{e}");
}

#[test]
fn misspelled_key_and_self_loop_are_reported() {
    let e = bad(&GOOD.replace("goal =", "gaol ="));
    assert!(e.message.contains("gaol"), "{e}");
    let e = bad(&GOOD.replace("between = [\"a\", \"b\"]", "between = [\"a\", \"a\"]"));
    assert_eq!(e.field.as_deref(), Some("edge[0].between"), "{e}");
}

/// Nonsense a graph file could slip through before (issue 16, defects 2, 4 and 5): empty node
/// names, positions near ±f64::MAX (the map figure looped forever), costs whose sum overflows,
/// and graphs too big for a printed trace. Each is refused with its line.
#[test]
fn nonsense_graphs_are_refused() {
    let e = bad(&GOOD.replace("[\"a\", \"b\", \"c\"]", "[\"a\", \"\", \"b\", \"c\"]"));
    assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("nodes[1]")), "{e}");
    assert!(e.message.contains("empty string"), "{e}");
    // A name that would close the book's inlined JSON (the explorers' <script> element).
    let e = bad(&GOOD.replace("[\"a\", \"b\", \"c\"]", "[\"a\", \"</script>\", \"b\", \"c\"]"));
    assert_eq!(e.field.as_deref(), Some("nodes[1]"), "{e}");
    assert!(e.message.contains("without <"), "{e}");
    let e = bad(&format!("{GOOD}[position]\na = [0, 1e308]\nb = [0, -1e308]\nc = [1, 1]\n"));
    assert_eq!(e.field.as_deref(), Some("position.a[1]"), "{e}");
    let e = bad(&GOOD.replacen("cost = 1.0", "cost = 1e308", 1));
    assert_eq!((e.line, e.field.as_deref()), (Some(10), Some("edge[0].cost")), "{e}");
    let nodes: Vec<String> = (0..=10_000).map(|i| format!("\"n{i}\"")).collect();
    let e = bad(&format!("nodes = [{}]\nstart = \"n0\"\ngoal = \"n1\"\n", nodes.join(", ")));
    assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("nodes")), "{e}");
    assert!(e.message.contains("expected at most 10000 nodes"), "{e}");
}

/// A maze beyond 128 × 128 cells is refused at once, not searched for minutes (defect 4).
#[test]
fn oversized_mazes_are_refused() {
    let err = |t: &str| Grid::parse(&DataFile::from_text("big.txt", t)).err().expect("the maze is refused");
    let row = ".".repeat(2000);
    let e = err(&format!("; big\n{}", vec![row.as_str(); 2000].join("\n")));
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.message.contains("2000 × 2000 × 1") && e.message.contains("at most 16384"), "{e}");
    let layers = vec!["...\n...\n..."; 100_000].join("\n---\n");
    assert!(err(&layers).message.contains("3 × 3 × 100000"));
    let fits = vec![".".repeat(128); 128].join("\n");
    assert!(Grid::parse(&DataFile::from_text("fits.txt", fits)).is_ok());
}

/// Unreachable goal: the trace says so, no panic.
#[test]
fn unreachable_goal_is_a_result() {
    let text = GOOD
        .replace("between = [\"b\", \"c\"]", "between = [\"b\", \"a\"]\n[[edge]]\nbetween = [\"c\", \"c2\"]")
        .replace("[\"a\", \"b\", \"c\"]", "[\"a\", \"b\", \"c\", \"c2\"]")
        .replace("c = 0\n", "c = 0\nc2 = 0\n");
    // b-a duplicates a-b: make the second edge c-c2 only.
    let text = text.replacen("[[edge]]\nbetween = [\"b\", \"a\"]\n", "", 1);
    let g = Graph::from_file(&DataFile::from_text("split.toml", text)).unwrap();
    for a in Algorithm::ALL {
        let t = trace(&g, a);
        assert!(t.result.path.is_none());
        assert!(t.to_string().contains("no path: "), "{t}");
    }
}

/// The example binaries: bad map → exit 2 with file:line: field; the DFS order flag works.
#[test]
fn trace_examples_reject_a_bad_map() {
    let dir = common::scratch_dir("bad_graph");
    let good = std::fs::read_to_string(uas::cli::bundled_data("course-graph.toml")).unwrap();
    let broken = good.replacen("cost = 4.5", "cost = -4.5", 1);
    let line = broken.lines().position(|l| l == "cost = -4.5").unwrap() + 1;
    let path = dir.join("broken.toml");
    std::fs::write(&path, broken).unwrap();
    for ex in ["dfs_trace", "bfs_trace", "dijkstra_trace", "greedy_trace", "astar_trace", "heuristic_check"] {
        let out =
            common::run_example(ex, &["--graph", path.to_str().unwrap(), "--figures", dir.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{ex}: {err}");
        assert!(err.contains(&format!("broken.toml:{line}: field `edge[0].cost`")), "{ex}: {err}");
        assert!(!err.contains("panicked") && out.stdout.is_empty(), "{ex}: {err}");
    }
    let out = common::run_example("dfs_trace", &["--order", "highest", "--figures", dir.to_str().unwrap()]);
    assert!(out.status.success());
    assert_eq!(
        String::from_utf8(out.stdout).unwrap().trim_end(),
        common::snapshot_body("dfs_trace_highest").trim_end()
    );
}

// ---- §4.7–4.8, §6.1: grid mazes ----

use std::collections::VecDeque;
use uas::search::{Grid, GridError, Planner, compare_planners};

fn maze(name: &str) -> Grid {
    Grid::load(uas::cli::bundled_data(name)).expect("bundled maze is valid")
}

fn signed(c: [usize; 3]) -> [i64; 3] {
    c.map(|v| v as i64)
}

/// Breadth-first distances and the number of shortest paths from `start`, written out here
/// independently of the library's search loop.
fn bfs_counts(g: &Grid, start: usize) -> (Vec<Option<usize>>, Vec<u64>) {
    let mut dist = vec![None; g.walls.len()];
    let mut count = vec![0u64; g.walls.len()];
    dist[start] = Some(0);
    count[start] = 1;
    let mut q = VecDeque::from([start]);
    while let Some(u) = q.pop_front() {
        let du = dist[u].unwrap();
        g.neighbours(u, |v| match dist[v] {
            None => {
                dist[v] = Some(du + 1);
                count[v] = count[u];
                q.push_back(v);
            }
            Some(dv) if dv == du + 1 => count[v] += count[u],
            _ => {}
        });
    }
    (dist, count)
}

#[test]
fn scaling_study_is_pinned() {
    let rows = uas::search::scaling_study(&[8, 16, 32, 64, 128, 256, 512], 128);
    // The report's planner does quadratic work: its list scans stay within a small factor of
    // (nodes expanded)², while the grid grows 256-fold; and its paths are never shorter than ours.
    for row in &rows {
        assert!(row.ours.expanded < row.cells);
        if let Some(p) = &row.report {
            let ratio = p.scanned.unwrap() as f64 / (p.expanded as f64).powi(2);
            assert!((0.5..3.5).contains(&ratio), "side {}: {ratio}", row.side);
            assert!(p.moves().unwrap() >= row.ours.moves().unwrap());
        }
    }
    pin_text!("search_scaling", uas::search::Scaling(rows).to_string());
}

#[test]
fn maze_answers_are_pinned() {
    for (name, file) in [("maze_2d", "maze-route.txt"), ("maze_3d", "maze-3d.txt")] {
        let g = maze(file);
        let c = compare_planners(&g, signed(g.start.unwrap()), signed(g.goal.unwrap())).unwrap();
        pin_text!(name, c.to_string());
    }
}

/// §6.1 / §8.2.2: the report's route is the A* path of the bundled 2D maze, and its only shortest path.
#[test]
fn route_maze_reproduces_the_report_route() {
    let g = maze("maze-route.txt");
    let c = compare_planners(&g, [0, 0, 0], [3, 5, 0]).unwrap();
    let report_route: Vec<[usize; 3]> = [
        (0, 0),
        (7, 0),
        (7, 3),
        (5, 3),
        (5, 2),
        (3, 2),
        (3, 3),
        (1, 3),
        (1, 4),
        (0, 4),
        (0, 6),
        (3, 6),
        (3, 5),
    ]
    .iter()
    .map(|&(x, y)| [x, y, 0])
    .collect();
    let astar = Planner::ALL.iter().position(|&p| p == Planner::AStar).unwrap();
    assert_eq!(c.corners[astar].as_ref().unwrap(), &report_route);
    let (dist, count) = bfs_counts(&g, g.index([0, 0, 0]));
    let goal = g.index([3, 5, 0]);
    assert_eq!(dist[goal], Some(26));
    assert_eq!(count[goal], 1, "the route is the only shortest path");
    assert_eq!(c.run(Planner::AStar).moves(), Some(26));
}

/// 3D corner to corner: A* matches an independent BFS distance; greedy's path is no shorter.
#[test]
fn maze_3d_corner_to_corner_is_optimal() {
    let g = maze("maze-3d.txt");
    assert_eq!(g.dims(), [7, 7, 5]);
    let c = compare_planners(&g, [0, 0, 0], [6, 6, 4]).unwrap();
    let (dist, _) = bfs_counts(&g, 0);
    assert_eq!(c.run(Planner::AStar).moves(), dist[g.index([6, 6, 4])]);
    for r in &c.runs {
        assert!(r.moves().unwrap() >= c.run(Planner::AStar).moves().unwrap());
    }
}

/// The report's "A*" (g = distance from the start) is not optimal in general: on this small
/// random maze (30 % walls) it takes 16 moves where 12 suffice. Pinned for the book.
#[test]
fn report_astar_variant_can_miss_the_shortest_path() {
    let text = "#.#..#.G\n#.....#.\n..#.#...\n#..#..##\n.#.##...\nS......#\n";
    let g = Grid::parse(&DataFile::from_text("wall.txt", text)).unwrap();
    let c = compare_planners(&g, signed(g.start.unwrap()), signed(g.goal.unwrap())).unwrap();
    let best = c.run(Planner::AStar).moves().unwrap();
    let (dist, _) = bfs_counts(&g, g.index(g.start.unwrap()));
    assert_eq!(Some(best), dist[g.index(g.goal.unwrap())]);
    assert!(c.run(Planner::ReportAStar).moves().unwrap() > best, "{c}");
    pin_text!("maze_2d_variant", format!("{g}\n{c}"));
}

#[test]
fn start_or_goal_in_a_wall_or_outside_is_an_error() {
    let g = maze("maze-route.txt");
    let e = compare_planners(&g, [1, 1, 0], [3, 5, 0]).unwrap_err();
    assert_eq!(e, GridError::InWall { which: "start", at: [1, 1, 0] });
    assert!(e.to_string().contains("inside a wall"), "{e}");
    let e = compare_planners(&g, [-1, 0, 0], [3, 5, 0]).unwrap_err();
    assert!(e.to_string().contains("the start (-1, 0, 0) is outside the 10×10×1 grid"), "{e}");
    let e = compare_planners(&g, [0, 0, 0], [3, 5, 1]).unwrap_err();
    assert!(matches!(e, GridError::OutsideGrid { which: "goal", .. }), "{e}");
}

#[test]
fn unreachable_maze_goal_is_a_result() {
    let g = Grid::parse(&DataFile::from_text("cut.txt", "S.#..\n..#.G\n")).unwrap();
    let c = compare_planners(&g, signed(g.start.unwrap()), signed(g.goal.unwrap())).unwrap();
    for r in &c.runs {
        assert!(r.path.is_none());
        assert_eq!(r.expanded, 4, "{:?}", r.planner);
    }
    assert!(c.to_string().contains("no path: the goal cannot be reached"), "{c}");
}

#[test]
fn maze_file_errors_name_the_line() {
    let err = |t: &str| Grid::parse(&DataFile::from_text("m.txt", t)).unwrap_err();
    let e = err("; c\n...\n.x.\n");
    assert_eq!(e.line, Some(3));
    assert!(e.message.contains("unknown cell 'x' at column 2"), "{e}");
    let e = err("...\n..\n");
    assert_eq!(e.line, Some(2));
    assert!(e.message.contains("row has 2 cells; expected 3"), "{e}");
    let e = err("S..\n..S\n");
    assert!(e.message.contains("a second 'S'"), "{e}");
    let e = err("...\n...\n---\n...\n");
    assert!(e.message.contains("layer z = 1 has 1 rows; expected 2"), "{e}");
    assert!(err("; only comments\n").message.contains("no maze rows"));
}

#[test]
fn maze_examples_reject_bad_cells_and_files() {
    let dir = common::scratch_dir("bad_maze");
    let fig = dir.to_str().unwrap();
    for (args, expect) in [
        (vec!["--start", "20,0"], "is outside the 10×10×1 grid"),
        (vec!["--start", "1,1"], "is inside a wall"),
        (vec!["--goal", "1,2,3,4"], "expected x,y or x,y,z"),
    ] {
        let mut all = args.clone();
        all.extend(["--figures", fig]);
        let out = common::run_example("maze_2d", &all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect) && !err.contains("panicked"), "{args:?}: {err}");
    }
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "S..\n.?.\n..G\n").unwrap();
    let out = common::run_example("maze_3d", &["--maze", bad.to_str().unwrap(), "--figures", fig]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.txt:2: unknown cell '?'"), "{err}");
}

// ---- cross-checks: our searches against pathfinding and petgraph ----

use proptest::prelude::*;
use uas::search::{Frontier, GridSpace, search};

/// An undirected graph from random edges (duplicates dropped), integer costs so that
/// `pathfinding` (which needs `Ord` costs) sees exactly the same numbers.
fn random_graph(n: usize, raw: &[(usize, usize, u32)]) -> (Graph, Vec<(usize, usize, u32)>) {
    let mut kept: Vec<(usize, usize, u32)> = Vec::new();
    for &(a, b, c) in raw {
        let (u, v) = (a % n, b % n);
        if u != v && !kept.iter().any(|&(x, y, _)| (x, y) == (u, v) || (x, y) == (v, u)) {
            kept.push((u, v, c));
        }
    }
    let mut adjacency = vec![Vec::new(); n];
    for &(u, v, c) in &kept {
        adjacency[u].push((v, c as f64));
        adjacency[v].push((u, c as f64));
    }
    for a in &mut adjacency {
        a.sort_by_key(|e| e.0);
    }
    let g = Graph {
        names: (0..n).map(|i| format!("n{i}")).collect(),
        adjacency,
        heuristic: vec![0.0; n],
        positions: None,
        start: 0,
        goal: n - 1,
        directed: false,
        edges: kept.iter().map(|&(u, v, c)| (u, v, c as f64)).collect(),
    };
    (g, kept)
}

fn path_cost_checked(g: &Graph, path: &[usize]) -> f64 {
    assert_eq!((path[0], *path.last().unwrap()), (g.start, g.goal));
    path.windows(2).map(|w| g.cost(w[0], w[1]).expect("path follows edges")).sum()
}

proptest! {
    #![proptest_config(common::property_config(2000))]

    /// Dijkstra and A* (consistent h, and admissible-but-inconsistent h) give the optimal cost
    /// that pathfinding's and petgraph's Dijkstra / A* give; every algorithm's path is a real
    /// path whose cost is the one reported.
    #[test]
    fn graph_costs_agree_with_pathfinding_and_petgraph(
        n in 2usize..30,
        raw in prop::collection::vec((0usize..30, 0usize..30, 1u32..20), 0..80),
        fractions in prop::collection::vec(0.0f64..=1.0, 30),
    ) {
        let (g, kept) = random_graph(n, &raw);
        // pathfinding: integer costs.
        let reference = pathfinding::prelude::dijkstra(
            &0usize,
            |&u| g.adjacency[u].iter().map(|&(v, c)| (v, c as u32)).collect::<Vec<_>>(),
            |&u| u == n - 1,
        ).map(|(_, c)| c as f64);
        // petgraph: f64 costs.
        let mut pg = petgraph::graph::UnGraph::<(), f64>::new_undirected();
        let ids: Vec<_> = (0..n).map(|_| pg.add_node(())).collect();
        for &(u, v, c) in &kept {
            pg.add_edge(ids[u], ids[v], c as f64);
        }
        let pg_dist = petgraph::algo::dijkstra(&pg, ids[0], Some(ids[n - 1]), |e| *e.weight());
        prop_assert_eq!(pg_dist.get(&ids[n - 1]).copied(), reference);

        let truth = uas::search::heuristic::true_costs_to_goal(&g);
        let consistent: Vec<f64> = truth.iter().map(|t| t.map_or(0.0, |t| 0.5 * t)).collect();
        let inconsistent: Vec<f64> = truth.iter().zip(&fractions).map(|(t, f)| t.map_or(0.0, |t| f * t)).collect();
        let pg_astar = petgraph::algo::astar(&pg, ids[0], |x| x == ids[n - 1], |e| *e.weight(), |x| consistent[x.index()]);
        prop_assert_eq!(pg_astar.map(|(c, _)| c), reference);
        let pf_astar = pathfinding::prelude::astar(
            &0usize,
            |&u| g.adjacency[u].iter().map(|&(v, c)| (v, c as u64 * 1000)).collect::<Vec<_>>(),
            |&u| (consistent[u] * 1000.0).floor() as u64,
            |&u| u == n - 1,
        );
        prop_assert_eq!(pf_astar.map(|(_, c)| c as f64 / 1000.0), reference);

        for (frontier, h) in [(Frontier::dijkstra(), &g.heuristic), (Frontier::astar(), &consistent), (Frontier::astar(), &inconsistent)] {
            let gh = g.with_heuristic(h.clone());
            let r = search(&gh, 0, n - 1, &frontier, None);
            prop_assert_eq!(r.path.is_some(), reference.is_some());
            if let (Some(p), Some(best)) = (&r.path, reference) {
                prop_assert!((r.cost - best).abs() < 1e-9, "cost {} vs {}", r.cost, best);
                prop_assert!((path_cost_checked(&gh, p) - r.cost).abs() < 1e-9);
            }
        }
        let gh = g.with_heuristic(consistent.clone());
        for a in Algorithm::ALL {
            let t = trace(&gh, a);
            // The frontier size the search reports is the largest frontier the trace shows.
            let shown = t.steps.iter().filter(|s| !s.goal).map(|s| s.frontier.len()).max().unwrap_or(0).max(1);
            prop_assert_eq!(t.result.max_frontier, shown);
            prop_assert_eq!(t.result.path.is_some(), reference.is_some());
            if let Some(p) = &t.result.path {
                prop_assert!((path_cost_checked(&gh, p) - t.result.cost).abs() < 1e-9);
                prop_assert!(t.result.cost >= reference.unwrap() - 1e-9);
            }
        }
    }
}

fn random_grid(dims: [usize; 3], seed: u64, wall_percent: u64) -> Grid {
    let mut g = Grid::open(dims[0], dims[1], dims[2]);
    let mut rng = uas::rng::XorShift::new(seed);
    for w in g.walls.iter_mut() {
        *w = rng.next_u64() % 100 < wall_percent;
    }
    let last = g.walls.len() - 1;
    g.walls[0] = false;
    g.walls[last] = false;
    g
}

proptest! {
    #![proptest_config(common::property_config(500))]

    /// On random 2D and 3D mazes (30 % walls) our A* finds as few moves as pathfinding's BFS and
    /// A*; greedy and the report's planners find a path exactly when one exists, never shorter.
    #[test]
    fn maze_lengths_agree_with_pathfinding(nx in 2usize..24, ny in 2usize..24, nz in 1usize..5, seed in any::<u64>()) {
        let g = random_grid([nx, ny, nz], seed, 30);
        let (s, goal) = (0, g.walls.len() - 1);
        let succ = |&u: &usize| { let mut v = Vec::new(); g.neighbours(u, |j| v.push(j)); v };
        let bfs = pathfinding::prelude::bfs(&s, succ, |&u| u == goal).map(|p| p.len() - 1);
        let pf = pathfinding::prelude::astar(
            &s,
            |&u| succ(&u).into_iter().map(|j| (j, 1000u64)).collect::<Vec<_>>(),
            |&u| (g.distance(u, goal) * 1000.0).floor() as u64,
            |&u| u == goal,
        ).map(|(_, c)| (c / 1000) as usize);
        prop_assert_eq!(bfs, pf);
        let space = GridSpace { grid: &g, goal };
        let ours = search(&space, s, goal, &Frontier::astar(), None).path.map(|p| p.len() - 1);
        prop_assert_eq!(ours, bfs);
        let c = compare_planners(&g, [0, 0, 0], signed(g.cell(goal))).unwrap();
        for r in &c.runs {
            prop_assert_eq!(r.path.is_some(), bfs.is_some());
            if let Some(p) = &r.path {
                prop_assert!(p.len() > bfs.unwrap());
                for w in p.windows(2) {
                    let mut adjacent = false;
                    g.neighbours(w[0], |j| adjacent |= j == w[1]);
                    prop_assert!(adjacent, "a path moves between neighbours only");
                }
            }
        }
    }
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
        assert_eq!(ours, theirs, "step {}", k + 1);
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
        (8, "s18", 17.8),
        (8, "s15", 18.8),
        (9, "s17", 19.5),
        (10, "s19", 18.1),
        (10, "s20", 21.4),
        (11, "s23", 18.1),
    ] {
        assert_eq!(value(step, node), Some(f), "step {step}, {node}");
    }
    assert_eq!(value(1, "s3"), Some(17.3)); // the report: 17.8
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
        assert_eq!(g.names[s.node], expanded, "step {step}");
        let inserted: Vec<(String, f64)> = s
            .successors
            .iter()
            .filter(|x| x.outcome.inserted())
            .map(|x| (g.names[x.node].clone(), (x.g * 10.0).round() / 10.0))
            .collect();
        let expected: Vec<(String, f64)> = updates.iter().map(|&(n, v)| (n.to_string(), v)).collect();
        assert_eq!(inserted, expected, "step {step}");
    }
}
