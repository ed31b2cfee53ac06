//! Our A* against a minimal hand-written one and `pathfinding::astar` on the same random grids
//! (30 % walls, corner to corner): 2D 1024 × 1024 (4-connected) and 3D 128 × 128 × 128
//! (6-connected), every move cost 1, the straight-line heuristic (pathfinding needs integer costs:
//! moves cost 1000 and h is ⌊1000 · distance⌋ there). The minimal one is the reference, the speed
//! a search written for these grids alone reaches: ours, one loop for five searches on any
//! space, is measured against it. All three must expand the same number of cells and find the
//! same cost. `cargo bench --bench search` runs it; under `cargo test` (a debug build) the grids
//! shrink to a few thousand cells so the test-mode run stays cheap.

use std::cell::Cell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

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

/// Path cost and cells expanded.
fn ours(g: &Grid) -> Option<(f64, usize)> {
    let goal = g.walls.len() - 1;
    let r = search(&GridSpace { grid: g, goal }, 0, goal, &Frontier::astar(), None);
    r.path.map(|_| (r.cost, r.expanded))
}

/// A* for these grids alone: flat arrays of g and of expanded cells, a binary heap of
/// (f, g, index), the heuristic from the coordinates the neighbour loop knows. f is rounded to
/// the same grid of 1e-9 as ours and g rides along for our tie-break (on equal f the larger g,
/// then the lower index): with (f, index) alone a few hundred more cells are expanded. The
/// heuristic is consistent, so no cell reopens. Path cost and cells expanded.
fn minimal(grid: &Grid) -> Option<(f64, usize)> {
    let (nx, ny, nz) = (grid.nx, grid.ny, grid.nz);
    let n = grid.walls.len();
    let goal = n - 1;
    let [gx, gy, gz] = grid.cell(goal).map(|c| c as f64);
    let key = |g: u32, [x, y, z]: [usize; 3]| {
        let (dx, dy, dz) = (x as f64 - gx, y as f64 - gy, z as f64 - gz);
        let f = g as f64 + (dx * dx + dy * dy + dz * dz).sqrt();
        // f ≥ 0 and well below 2^52 / 1e9: adding 0.5 and truncating rounds it.
        (f * 1e9 + 0.5) as u64
    };
    let mut best_g = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    best_g[0] = 0;
    heap.push(Reverse((key(0, [0, 0, 0]), Reverse(0u32), 0u32)));
    let mut expanded = 0;
    while let Some(Reverse((_, Reverse(g), i))) = heap.pop() {
        let i = i as usize;
        if closed[i] {
            continue;
        }
        if i == goal {
            return Some((g as f64, expanded));
        }
        closed[i] = true;
        expanded += 1;
        let (x, y, z) = (i % nx, (i / nx) % ny, i / (nx * ny));
        let mut visit = |j: usize, cell: [usize; 3]| {
            if !grid.walls[j] && g + 1 < best_g[j] {
                best_g[j] = g + 1;
                heap.push(Reverse((key(g + 1, cell), Reverse(g + 1), j as u32)));
            }
        };
        if x > 0 {
            visit(i - 1, [x - 1, y, z]);
        }
        if x + 1 < nx {
            visit(i + 1, [x + 1, y, z]);
        }
        if y > 0 {
            visit(i - nx, [x, y - 1, z]);
        }
        if y + 1 < ny {
            visit(i + nx, [x, y + 1, z]);
        }
        if z > 0 {
            visit(i - nx * ny, [x, y, z - 1]);
        }
        if z + 1 < nz {
            visit(i + nx * ny, [x, y, z + 1]);
        }
    }
    None
}

/// Path cost (in thousandths) and cells expanded (the calls for successors).
fn theirs(g: &Grid) -> Option<(u64, usize)> {
    let goal = g.walls.len() - 1;
    let expanded = Cell::new(0);
    pathfinding::prelude::astar(
        &0usize,
        |&u| {
            expanded.set(expanded.get() + 1);
            let mut v = Vec::with_capacity(6);
            g.neighbours(u, |j| v.push((j, 1000u64)));
            v
        },
        |&u| (g.distance(u, goal) * 1000.0).floor() as u64,
        |&u| u == goal,
    )
    .map(|(_, c)| (c, expanded.get()))
}

fn bench_three(bencher: Bencher, dims: [usize; 3], which: &str) {
    let g = connected_grid(dims);
    let (a, m, p) = (ours(&g), minimal(&g), theirs(&g));
    assert_eq!(a, m, "ours and the minimal A* find the same cost with the same expansions");
    assert_eq!(a.map(|(c, e)| ((c * 1000.0).round() as u64, e)), p, "and so does pathfinding");
    match which {
        "ours" => bencher.bench_local(|| ours(divan::black_box(&g))),
        "minimal" => bencher.bench_local(|| minimal(divan::black_box(&g))),
        _ => bencher.bench_local(|| theirs(divan::black_box(&g))),
    }
}

#[divan::bench(args = ["ours", "minimal", "pathfinding"], sample_count = 10, sample_size = 1)]
fn astar_2d(bencher: Bencher, which: &str) {
    bench_three(bencher, [SIDE_2D, SIDE_2D, 1], which);
}

#[divan::bench(args = ["ours", "minimal", "pathfinding"], sample_count = 10, sample_size = 1)]
fn astar_3d(bencher: Bencher, which: &str) {
    bench_three(bencher, [SIDE_3D, SIDE_3D, SIDE_3D], which);
}
