//! §4.7–4.8, §6.1: grid mazes, the report's planners, the scaling study, bad maze files.

use super::*;

// ---- §4.7–4.8, §6.1: grid mazes ----

fn maze(name: &str) -> Grid {
    Grid::load(uas::cli::bundled_data(name)).expect("bundled maze is valid")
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
    assert_report(
        "the A* route's corners in the route maze",
        c.corners[astar].clone(),
        Some(report_route),
        "maze-route.txt",
    );
    let (dist, count) = bfs_counts(&g, g.index([0, 0, 0]));
    let goal = g.index([3, 5, 0]);
    assert_report("the route maze's shortest distance (BFS)", dist[goal], Some(26), "maze-route.txt");
    assert_report("the route maze's number of shortest paths", count[goal], 1, "maze-route.txt");
    assert_report("the A* route's moves", c.run(Planner::AStar).moves(), Some(26), "maze-route.txt");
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
    assert_eq!(e.line, Some(4));
    // A trailing '---' is named where it stands (it was blamed on the maze's first row).
    let e = err("S..\n..G\n---\n");
    assert_eq!(e.line, Some(3), "{e}");
    assert!(e.message.contains("a '---' with no rows after it"), "{e}");
    let e = err("; c\n---\nS..\n");
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.message.contains("the first layer is empty"), "{e}");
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
