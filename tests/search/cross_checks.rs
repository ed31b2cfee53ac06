//! Our searches against the pathfinding and petgraph crates on random graphs and grids.

use super::*;

// ---- cross-checks: our searches against pathfinding and petgraph ----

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
