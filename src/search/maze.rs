//! Greedy best-first and A* on grid mazes (report §4.7–4.8), next to the report's own MATLAB
//! planners (listings 8.3): their "A*" takes g as the straight-line distance from the start
//! instead of the cost of the path walked, and both keep their open and closed nodes in plain
//! lists that are scanned in full for every neighbour.

use std::fmt;

use serde::Serialize;

use super::engine::{Frontier, search};
use super::grid::{Cell, Grid, GridError, GridSpace};

/// The four planners the chapter compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Planner {
    /// Our loop, priority h.
    Greedy,
    /// Our loop, priority g + h, g the path cost.
    AStar,
    /// The report's list-based greedy (f = h).
    ReportGreedy,
    /// The report's list-based "A*" with g = straight-line distance from the start.
    ReportAStar,
}

impl Planner {
    /// The four planners, in the order the tables list them.
    pub const ALL: [Planner; 4] =
        [Planner::Greedy, Planner::AStar, Planner::ReportGreedy, Planner::ReportAStar];
    /// How the tables name the planner.
    pub fn label(&self) -> &'static str {
        match self {
            Planner::Greedy => "greedy best-first (ours)",
            Planner::AStar => "A* (ours, g = path cost)",
            Planner::ReportGreedy => "report greedy_3d (lists)",
            Planner::ReportAStar => "report astar_3d (g = |n - start|)",
        }
    }
}

/// One planner's run on one maze.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerRun {
    /// Which planner ran.
    pub planner: Planner,
    /// Cells from start to goal (grid indices), `None` when the goal is unreachable.
    pub path: Option<Vec<usize>>,
    /// Nodes expanded.
    pub expanded: usize,
    /// List entries the report's planners compare against (theirs only: ours use arrays and a heap).
    pub scanned: Option<u64>,
}

impl PlannerRun {
    /// Moves from start to goal (each costs 1).
    pub fn moves(&self) -> Option<usize> {
        self.path.as_ref().map(|p| p.len() - 1)
    }
}

/// Runs one planner. Start and goal must already be checked ([`Grid::check_cell`]).
pub fn run_planner(grid: &Grid, start: Cell, goal: Cell, planner: Planner) -> PlannerRun {
    let (s, g) = (grid.index(start), grid.index(goal));
    let space = GridSpace { grid, goal: g };
    match planner {
        Planner::Greedy | Planner::AStar => {
            let frontier = if planner == Planner::Greedy { Frontier::greedy() } else { Frontier::astar() };
            let r = search(&space, s, g, &frontier, None);
            PlannerRun { planner, path: r.path, expanded: r.expanded, scanned: None }
        }
        Planner::ReportGreedy | Planner::ReportAStar => {
            let (path, expanded, scanned) =
                report_list_search(grid, s, g, planner == Planner::ReportAStar, None);
            PlannerRun { planner, path, expanded, scanned: Some(scanned) }
        }
    }
}

/// The report's MATLAB planner (listing "A* 3D"), step for step: children and closed are lists,
/// every neighbour is compared with every entry of both, the child with the smallest f (the first
/// one on ties) becomes the next parent. f = h, or with `start_distance` f = |n − start| + h.
/// Returns the path, the number of expanded nodes and the number of list entries scanned. With
/// `steps`, each node taken is recorded with the open list (its cells) after it.
// ANCHOR: report_list_search
pub fn report_list_search(
    grid: &Grid,
    start: usize,
    goal: usize,
    start_distance: bool,
    mut steps: Option<&mut Vec<(usize, Vec<usize>)>>,
) -> (Option<Vec<usize>>, usize, u64) {
    struct Node {
        cell: usize,
        parent: Option<usize>,
        f: f64,
    }
    let f = |c: usize| grid.distance(c, goal) + if start_distance { grid.distance(c, start) } else { 0.0 };
    let mut nodes = vec![Node { cell: start, parent: None, f: f(start) }];
    let mut closed: Vec<usize> = Vec::new(); // indices into nodes
    let mut children: Vec<usize> = Vec::new();
    let mut current = 0;
    let mut scanned: u64 = 0;
    let mut candidates = Vec::with_capacity(6);
    while nodes[current].cell != goal {
        // MATLAB loops x, y, z over -1..1: the order −x, −y, −z, +z, +y, +x.
        candidates.clear();
        let c = grid.cell(nodes[current].cell);
        let dims = grid.dims();
        for (axis, step) in [(0, -1i64), (1, -1), (2, -1), (2, 1), (1, 1), (0, 1)] {
            let v = c[axis] as i64 + step;
            if v < 0 || v as usize >= dims[axis] {
                continue;
            }
            let mut n = c;
            n[axis] = v as usize;
            if !grid.is_wall(n) {
                candidates.push(grid.index(n));
            }
        }
        for &cell in &candidates {
            scanned += (closed.len() + children.len()) as u64;
            let known = closed.iter().chain(children.iter()).any(|&i| nodes[i].cell == cell);
            if known {
                continue;
            }
            nodes.push(Node { cell, parent: Some(current), f: f(cell) });
            children.push(nodes.len() - 1);
        }
        closed.push(current);
        if let Some(t) = steps.as_mut() {
            t.push((nodes[current].cell, children.iter().map(|&i| nodes[i].cell).collect()));
        }
        if children.is_empty() {
            return (None, closed.len(), scanned);
        }
        scanned += children.len() as u64;
        let mut best = 0;
        for (k, &i) in children.iter().enumerate() {
            if nodes[i].f < nodes[children[best]].f {
                best = k;
            }
        }
        current = children.remove(best);
    }
    if let Some(t) = steps {
        t.push((goal, children.iter().map(|&i| nodes[i].cell).collect()));
    }
    let mut path = vec![nodes[current].cell];
    let mut p = nodes[current].parent;
    while let Some(i) = p {
        path.push(nodes[i].cell);
        p = nodes[i].parent;
    }
    path.reverse();
    (Some(path), closed.len(), scanned)
}
// ANCHOR_END: report_list_search

/// One planner's run on a maze, step by step: what the book's maze explorer replays.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlannerTrace {
    /// Which planner ran.
    pub planner: Planner,
    /// The cell taken at each step; the goal last when it is reached (taken, not expanded).
    pub taken: Vec<usize>,
    /// The cells waiting in the frontier after each step (ours: next first; the report's: in
    /// the order of its list).
    pub frontier: Vec<Vec<usize>>,
    /// How many cells have been expanded after each step.
    pub expanded: Vec<usize>,
    /// Cells from start to goal, `None` when the goal is unreachable.
    pub path: Option<Vec<usize>>,
}

/// Runs one planner with every step recorded. Start and goal must already be checked.
pub fn trace_planner(grid: &Grid, start: Cell, goal: Cell, planner: Planner) -> PlannerTrace {
    let (s, g) = (grid.index(start), grid.index(goal));
    let (steps, path): (Vec<(usize, Vec<usize>)>, _) = match planner {
        Planner::Greedy | Planner::AStar => {
            let frontier = if planner == Planner::Greedy { Frontier::greedy() } else { Frontier::astar() };
            let mut steps = Vec::new();
            let r = search(&GridSpace { grid, goal: g }, s, g, &frontier, Some(&mut steps));
            (steps.iter().map(|t| (t.node, t.frontier.iter().map(|e| e.node).collect())).collect(), r.path)
        }
        Planner::ReportGreedy | Planner::ReportAStar => {
            let mut steps = Vec::new();
            let (path, _, _) =
                report_list_search(grid, s, g, planner == Planner::ReportAStar, Some(&mut steps));
            (steps, path)
        }
    };
    let expanded = steps.iter().scan(0, |n, (cell, _)| {
        *n += usize::from(*cell != g);
        Some(*n)
    });
    PlannerTrace {
        planner,
        expanded: expanded.collect(),
        taken: steps.iter().map(|(c, _)| *c).collect(),
        frontier: steps.into_iter().map(|(_, f)| f).collect(),
        path,
    }
}

/// Every planner on one maze, ready to print.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MazeComparison {
    /// Cells along x, y, z.
    pub dims: [usize; 3],
    /// The start cell.
    pub start: Cell,
    /// The goal cell.
    pub goal: Cell,
    /// One run per planner, in [`Planner::ALL`] order.
    pub runs: Vec<PlannerRun>,
    /// The corners (turning points) of each path, in cell coordinates.
    pub corners: Vec<Option<Vec<Cell>>>,
}

/// A cell typed on the command line: `x,y` (a 2D maze, z = 0) or `x,y,z`, whole numbers.
pub fn parse_cell(text: &str) -> Result<[i64; 3], String> {
    let parts: Result<Vec<i64>, _> = text.split(',').map(|p| p.trim().parse::<i64>()).collect();
    match parts.map_err(|e| e.to_string())?.as_slice() {
        [x, y] => Ok([*x, *y, 0]),
        [x, y, z] => Ok([*x, *y, *z]),
        _ => Err(format!("expected x,y or x,y,z (whole numbers), found {text:?}")),
    }
}

/// The start and goal to search between: the ones given, else the file's `S` and `G` marks.
pub fn endpoints(
    grid: &Grid,
    start: Option<[i64; 3]>,
    goal: Option<[i64; 3]>,
) -> Result<([i64; 3], [i64; 3]), GridError> {
    let as_signed = |c: Cell| c.map(|v| v as i64);
    let start =
        start.or(grid.start.map(as_signed)).ok_or(GridError::Missing { which: "start", mark: 'S' })?;
    let goal = goal.or(grid.goal.map(as_signed)).ok_or(GridError::Missing { which: "goal", mark: 'G' })?;
    Ok((start, goal))
}

// ANCHOR: compare_planners_signature
/// Checks the start and goal, then runs all four planners.
pub fn compare_planners(grid: &Grid, start: [i64; 3], goal: [i64; 3]) -> Result<MazeComparison, GridError> {
    // ANCHOR_END: compare_planners_signature
    let start = grid.check_cell("start", start)?;
    let goal = grid.check_cell("goal", goal)?;
    let runs: Vec<PlannerRun> = Planner::ALL.iter().map(|&p| run_planner(grid, start, goal, p)).collect();
    let corners = runs.iter().map(|r| r.path.as_ref().map(|p| corners(grid, p))).collect();
    Ok(MazeComparison { dims: grid.dims(), start, goal, runs, corners })
}

/// The start, every cell where the direction changes, and the goal.
///
/// **Task** `path_corners` (`scripts/task.sh start path_corners`). `path` holds the indices of
/// the cells of a path from start to goal, each one move from the next (at least one cell). Return,
/// as cells ([`Grid::cell`]), the first cell, every cell where the move into it and the move out
/// of it differ (a turn, or a climb to another layer), and the last cell; a path of one cell gives
/// that cell once. Checked by `tests/tasks/search.rs` and the corners of the pinned maze answers.
pub fn corners(grid: &Grid, path: &[usize]) -> Vec<Cell> {
    let cells: Vec<Cell> = path.iter().map(|&i| grid.cell(i)).collect();
    let dir =
        |a: Cell, b: Cell| [b[0] as i64 - a[0] as i64, b[1] as i64 - a[1] as i64, b[2] as i64 - a[2] as i64];
    let mut out = vec![cells[0]];
    for k in 1..cells.len().saturating_sub(1) {
        if dir(cells[k - 1], cells[k]) != dir(cells[k], cells[k + 1]) {
            out.push(cells[k]);
        }
    }
    if cells.len() > 1 {
        out.push(cells[cells.len() - 1]);
    }
    out
}

impl MazeComparison {
    fn show(&self, c: Cell) -> String {
        if self.dims[2] == 1 {
            format!("({},{})", c[0], c[1])
        } else {
            format!("({},{},{})", c[0], c[1], c[2])
        }
    }
    /// The run of one planner.
    pub fn run(&self, p: Planner) -> &PlannerRun {
        self.runs.iter().find(|r| r.planner == p).expect("every planner runs")
    }
}

impl fmt::Display for MazeComparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [nx, ny, nz] = self.dims;
        let conn = if nz == 1 { "4-connected" } else { "6-connected" };
        writeln!(
            f,
            "maze {nx} x {ny} x {nz}, start {}, goal {}",
            self.show(self.start),
            self.show(self.goal)
        )?;
        writeln!(f, "{conn}, every move costs 1, h = straight-line distance to the goal")?;
        // Not `run`: a student's replacement may return no runs; print what there is.
        let shortest = self.runs.iter().find(|r| r.planner == Planner::AStar).and_then(|r| r.moves());
        writeln!(f)?;
        writeln!(
            f,
            "{:<34} {:>8} {:>6} {:>8} {:>14}",
            "planner", "expanded", "moves", "optimal", "list scans"
        )?;
        for r in &self.runs {
            let moves = r.moves().map_or("none".to_string(), |m| m.to_string());
            let optimal = match (r.moves(), shortest) {
                (Some(m), Some(s)) => {
                    if m == s {
                        "yes"
                    } else {
                        "no"
                    }
                }
                _ => "-",
            };
            let scans = r.scanned.map_or("-".to_string(), |s| s.to_string());
            writeln!(
                f,
                "{:<34} {:>8} {:>6} {:>8} {:>14}",
                r.planner.label(),
                r.expanded,
                moves,
                optimal,
                scans
            )?;
        }
        writeln!(f)?;
        match shortest {
            Some(s) => writeln!(f, "shortest path: {s} moves (A* with a consistent heuristic)")?,
            None => writeln!(f, "no path: the goal cannot be reached from the start")?,
        }
        for (r, c) in self.runs.iter().zip(&self.corners) {
            if let Some(c) = c {
                let list: Vec<String> = c.iter().map(|&x| self.show(x)).collect();
                writeln!(f, "{} corners: {}", r.planner.label(), list.join(" → "))?;
            }
        }
        Ok(())
    }
}

/// The first of the grids [`Grid::random`] makes (seeds 1, 2, …) whose two corners are connected.
pub fn connected_random_grid(dims: [usize; 3], wall_percent: u64) -> Grid {
    (1..)
        .map(|seed| Grid::random(dims, wall_percent, seed))
        .find(|g| {
            let goal = g.walls.len() - 1;
            search(&GridSpace { grid: g, goal }, 0, goal, &Frontier::astar(), None).path.is_some()
        })
        .expect("some seed connects the corners")
}

/// One grid size of the scaling study: work of our A* and of the report's list-based "A*".
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScalingRow {
    /// Cells along each side.
    pub side: usize,
    /// side × side cells.
    pub cells: usize,
    /// Our A*.
    pub ours: PlannerRun,
    /// The report's list-based "A*"; `None` above the side it is run to.
    pub report: Option<PlannerRun>,
}

// ANCHOR: scaling_study_signature
/// Our A* on square random grids of each side (30 % walls, corner to corner), and the report's
/// planner on those up to `report_max_side`.
pub fn scaling_study(sides: &[usize], report_max_side: usize) -> Vec<ScalingRow> {
    // ANCHOR_END: scaling_study_signature
    sides
        .iter()
        .map(|&side| {
            let g = connected_random_grid([side, side, 1], 30);
            let goal = g.cell(g.walls.len() - 1);
            let ours = run_planner(&g, [0, 0, 0], goal, Planner::AStar);
            let report =
                (side <= report_max_side).then(|| run_planner(&g, [0, 0, 0], goal, Planner::ReportAStar));
            ScalingRow { side, cells: side * side, ours, report }
        })
        .collect()
}

/// The scaling study as a table.
pub struct Scaling(pub Vec<ScalingRow>);

impl fmt::Display for Scaling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "square random grids, 30 % walls, corner to corner (first seed that connects them)")?;
        writeln!(
            f,
            "{:>5} {:>7} | {:>11} {:>6} | {:>11} {:>6} {:>12} {:>14}",
            "side", "cells", "A* expanded", "moves", "report exp.", "moves", "list scans", "scans/exp.^2"
        )?;
        for r in &self.0 {
            let moves = |p: &PlannerRun| p.moves().map_or("none".into(), |m| m.to_string());
            let (re, rm, rs, ratio) = match &r.report {
                Some(p) => {
                    let s = p.scanned.unwrap_or(0);
                    (
                        p.expanded.to_string(),
                        moves(p),
                        s.to_string(),
                        crate::fixed::fixed(s as f64 / (p.expanded as f64).powi(2), 2).to_string(),
                    )
                }
                None => ("-".into(), "-".into(), "-".into(), "-".into()),
            };
            writeln!(
                f,
                "{:>5} {:>7} | {:>11} {:>6} | {:>11} {:>6} {:>12} {:>14}",
                r.side,
                r.cells,
                r.ours.expanded,
                moves(&r.ours),
                re,
                rm,
                rs,
                ratio
            )?;
        }
        Ok(())
    }
}
