//! Our A* against `pathfinding::astar` on the same random grids (30 % walls, corner to corner):
//! 2D 1024 × 1024 (4-connected) and 3D 128 × 128 × 128 (6-connected), every move cost 1, the
//! straight-line heuristic (pathfinding needs integer costs: moves cost 1000 and h is
//! ⌊1000 · distance⌋ there). `cargo bench --bench search` runs it; under `cargo test` (a debug
//! build) the grids shrink to a few thousand cells so the test-mode run stays cheap.

use divan::Bencher;
use uas::search::{Frontier, Grid, GridSpace, search};

fn main() {
    divan::main();
}

const SIDE_2D: usize = if cfg!(debug_assertions) { 48 } else { 1024 };
const SIDE_3D: usize = if cfg!(debug_assertions) { 12 } else { 128 };

/// The first seed whose grid connects the two corners.
fn connected_grid(dims: [usize; 3]) -> Grid {
    (1..)
        .map(|seed| Grid::random(dims, 30, seed))
        .find(|g| ours(g).is_some())
        .expect("some seed connects the corners")
}

fn ours(g: &Grid) -> Option<f64> {
    let goal = g.walls.len() - 1;
    let r = search(&GridSpace { grid: g, goal }, 0, goal, &Frontier::astar(), None);
    r.path.map(|_| r.cost)
}

fn theirs(g: &Grid) -> Option<u64> {
    let goal = g.walls.len() - 1;
    pathfinding::prelude::astar(
        &0usize,
        |&u| {
            let mut v = Vec::with_capacity(6);
            g.neighbours(u, |j| v.push((j, 1000u64)));
            v
        },
        |&u| (g.distance(u, goal) * 1000.0).floor() as u64,
        |&u| u == goal,
    )
    .map(|(_, c)| c)
}

fn bench_pair(bencher: Bencher, dims: [usize; 3], which: &str) {
    let g = connected_grid(dims);
    let (a, b) = (ours(&g), theirs(&g));
    assert_eq!(a.map(|c| (c * 1000.0).round() as u64), b, "both find the same optimal cost");
    match which {
        "ours" => bencher.bench_local(|| ours(divan::black_box(&g))),
        _ => bencher.bench_local(|| theirs(divan::black_box(&g))),
    }
}

#[divan::bench(args = ["ours", "pathfinding"], sample_count = 10, sample_size = 1)]
fn astar_2d(bencher: Bencher, which: &str) {
    bench_pair(bencher, [SIDE_2D, SIDE_2D, 1], which);
}

#[divan::bench(args = ["ours", "pathfinding"], sample_count = 10, sample_size = 1)]
fn astar_3d(bencher: Bencher, which: &str) {
    bench_pair(bencher, [SIDE_3D, SIDE_3D, SIDE_3D], which);
}
