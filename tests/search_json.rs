//! Answer key of the book's step-through explorers (issue 14): the JSON each search example
//! writes, pinned beside its text trace, and the facts that tie the two together (each step's
//! rows of the text, the closed set the text lists, the counts of the maze table).

mod common;

use uas::plot::explorer::{MAZE_PLANNERS, graph_replay, maze_replay};
use uas::search::{Algorithm, Graph, Grid, compare_planners, endpoints, trace};

fn course() -> Graph {
    Graph::load(uas::cli::bundled_data("course-graph.toml")).expect("bundled map is valid")
}

fn route_maze() -> (Grid, uas::search::MazeComparison) {
    let grid = Grid::load(uas::cli::bundled_data("maze-route.txt")).expect("bundled maze is valid");
    let (s, g) = endpoints(&grid, None, None).expect("the maze marks S and G");
    let comparison = compare_planners(&grid, s, g).expect("S and G are free cells");
    (grid, comparison)
}

/// Snapshot name, algorithm, and the example arguments that print that trace.
const TRACES: [(&str, Algorithm, &[&str]); 6] = [
    ("dfs_trace", Algorithm::DfsLowest, &[]),
    ("dfs_trace_highest", Algorithm::DfsHighest, &["--order", "highest"]),
    ("bfs_trace", Algorithm::Bfs, &[]),
    ("dijkstra_trace", Algorithm::Dijkstra, &[]),
    ("greedy_trace", Algorithm::Greedy, &[]),
    ("astar_trace", Algorithm::AStar, &[]),
];

#[test]
fn replays_are_pinned() {
    let g = course();
    for (name, a, _) in TRACES {
        // pin_json! names its snapshot with concat!, which takes literals only.
        let rounded = uas::fixed::to_rounded_json(&graph_replay(&g, &trace(&g, a)));
        common::pin_json_value(&format!("{name}.json"), &rounded);
    }
}

#[test]
fn maze_replay_is_pinned() {
    let (grid, comparison) = route_maze();
    common::pin_json!("maze_2d", maze_replay(&grid, &comparison).expect("a 2D maze"));
}

/// What an example writes beside its figure is what the snapshot pins (and what the book inlines),
/// compared as JSON values: insta and serde_json indent alike but need not agree byte for byte.
#[test]
fn examples_write_their_pinned_json() {
    let example_of =
        |name: &str| if name.starts_with("dfs_trace") { "dfs_trace".to_string() } else { name.to_string() };
    let runs: Vec<(String, Vec<&str>)> = TRACES
        .iter()
        .map(|(name, _, args)| (name.to_string(), args.to_vec()))
        .chain(std::iter::once(("maze_2d".to_string(), vec![])))
        .collect();
    for (name, args) in runs {
        let dir = common::scratch_dir(&format!("json_{name}"));
        let mut all = args.clone();
        all.extend(["--figures", dir.to_str().unwrap()]);
        let out = common::run_example(&example_of(&name), &all);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let written = std::fs::read_to_string(dir.join(format!("{name}.json")))
            .unwrap_or_else(|e| panic!("{name} wrote no {name}.json: {e}"));
        let written: serde_json::Value = serde_json::from_str(&written).expect("valid JSON");
        let pinned: serde_json::Value =
            serde_json::from_str(&common::snapshot_body(&format!("{name}.json"))).expect("pinned JSON");
        assert_eq!(written, pinned, "{name}.json differs from snapshots/{name}.json.snap");
    }
}

/// Each step's `lines` are its block of the printed trace (the page highlights them), and the
/// summary lines are the closing block.
#[test]
fn each_step_points_at_its_rows_of_the_text() {
    let g = course();
    for (name, a, _) in TRACES {
        let t = trace(&g, a);
        let text = t.to_string();
        let lines: Vec<&str> = text.lines().collect();
        let replay = graph_replay(&g, &t);
        assert_eq!(replay.steps.len(), t.steps.len(), "{name}");
        for (k, s) in replay.steps.iter().enumerate() {
            let (first, last) = s.lines;
            let heading = format!("step {:>2}  take {} (", k + 1, g.names[s.step.node]);
            assert!(lines[first - 1].starts_with(&heading), "{name} step {}: {:?}", k + 1, lines[first - 1]);
            assert!(lines[last - 1].starts_with("          terminal:"), "{name} step {}", k + 1);
            assert_eq!(lines.get(last).copied(), Some(""), "{name}: a blank line ends step {}", k + 1);
        }
        let (first, last) = replay.summary_lines;
        assert!(lines[first - 1].starts_with("goal ") || lines[first - 1].starts_with("no path"), "{name}");
        assert_eq!(last, lines.len(), "{name}");
    }
}

/// The closed set the explorer shows is the one the text lists, step by step.
#[test]
fn closed_and_terminal_sets_match_the_text() {
    let g = course();
    for (name, a, _) in TRACES {
        let t = trace(&g, a);
        let text = t.to_string();
        let lines: Vec<&str> = text.lines().collect();
        for (k, s) in graph_replay(&g, &t).steps.iter().enumerate() {
            let (_, last) = s.lines;
            let closed: Vec<String> = s
                .closed
                .iter()
                .map(|&(n, p)| format!("{}({})", g.names[n], p.map_or("-", |p| g.names[p].as_str())))
                .collect();
            assert_eq!(lines[last - 2], format!("          closed: {}", closed.join(" ")), "{name} {k}");
            let terminal: Vec<&str> = s.terminal.iter().map(|&n| g.names[n].as_str()).collect();
            let shown = if terminal.is_empty() { "-".to_string() } else { terminal.join(" ") };
            assert_eq!(lines[last - 1], format!("          terminal: {shown}"), "{name} {k}");
        }
    }
}

/// The maze explorer's counts are the comparison table's: the same expansions, the same path.
#[test]
fn maze_steps_agree_with_the_table() {
    let (grid, comparison) = route_maze();
    let replay = maze_replay(&grid, &comparison).expect("a 2D maze");
    assert_eq!(replay.runs.len(), MAZE_PLANNERS.len());
    for run in &replay.runs {
        let table = comparison.run(run.trace.planner);
        assert_eq!(run.trace.expanded.last().copied(), Some(table.expanded), "{}", run.label);
        assert_eq!(run.trace.path, table.path, "{}", run.label);
        assert_eq!(
            run.trace.taken.last().copied(),
            Some(replay.goal),
            "{}: the goal is taken last",
            run.label
        );
        assert_eq!(run.trace.taken.len(), run.trace.frontier.len());
    }
    assert_eq!(replay.rows.len(), grid.ny);
}

#[test]
fn a_3d_maze_has_no_replay() {
    let grid = Grid::load(uas::cli::bundled_data("maze-3d.txt")).expect("bundled maze is valid");
    let (s, g) = endpoints(&grid, None, None).expect("endpoints");
    assert!(maze_replay(&grid, &compare_planners(&grid, s, g).unwrap()).is_none());
}
