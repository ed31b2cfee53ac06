//! The graph reader: each mistake names the file, the line and the field; unreachable goals are results.

use super::*;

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

/// Issue 30, class 6: an edge's `status` took any word ("guess"); the header defines four.
#[test]
fn an_unknown_edge_status_is_reported() {
    let e = bad(&GOOD.replacen("cost = 1.0\n", "cost = 1.0\nstatus = \"guess\"\n", 1));
    assert_eq!((e.line, e.field.as_deref()), (Some(11), Some("edge[0].status")), "{e}");
    assert!(
        e.message.contains("expected one of [\"certain\"") && e.message.contains("found \"guess\""),
        "{e}"
    );
    assert!(
        Graph::from_file(&DataFile::from_text(
            "ok.toml",
            GOOD.replacen("cost = 1.0\n", "cost = 1.0\nstatus = \"assumed\"\n", 1)
        ))
        .is_ok()
    );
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
    assert!(
        out.status.success(),
        "dfs_trace --order highest failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8(out.stdout).unwrap().trim_end(),
        common::snapshot_body("dfs_trace_highest").trim_end()
    );
}
