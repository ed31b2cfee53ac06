//! Occupancy-grid mazes of report §4.7–4.8 (and the route of §6.1): 2D grids are 4-connected,
//! 3D grids 6-connected (no diagonal moves, as the report requires), every move costs 1 and the
//! heuristic is the straight-line distance to the goal.
//!
//! Text format (one file per maze):
//! - a line starting with `;` is a comment; a line `---` ends one layer (z = 0 first);
//! - in a layer, the first row is the top, y = ny − 1, the last row y = 0; columns are
//!   x = 0 … nx − 1, so the file reads like the figure;
//! - `.` free, `#` wall, `S` start, `G` goal (both free cells; optional in the file, a program
//!   may give them instead).

use std::fmt;
use std::path::Path;

use crate::data::{DataError, DataFile};

use super::SearchSpace;

/// A cell: (x, y, z), z = 0 in 2D.
pub type Cell = [usize; 3];

/// The largest maze a file may hold (cells over all layers): the size up to which the
/// scaling study runs the report's own planner.
pub const MAX_CELLS: usize = 128 * 128;

/// A maze: which cells are walls, and where the start and goal are if the file marks them.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Layers along z (1 for a flat maze).
    pub nz: usize,
    /// Whether each cell is a wall, indexed by [`Grid::index`].
    pub walls: Vec<bool>,
    /// The start the file marks, if any.
    pub start: Option<Cell>,
    /// The goal the file marks, if any.
    pub goal: Option<Cell>,
}

/// A start or goal the search cannot use.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GridError {
    /// A start or goal outside the grid.
    #[error("the {which} ({}) is outside the {}×{}×{} grid; expected 0 ≤ x < {}, 0 ≤ y < {}, 0 ≤ z < {}", show(*.at), .dims[0], .dims[1], .dims[2], .dims[0], .dims[1], .dims[2])]
    OutsideGrid {
        /// "start" or "goal".
        which: &'static str,
        /// The coordinates given.
        at: [i64; 3],
        /// The grid's size along x, y, z.
        dims: [usize; 3],
    },
    /// A start or goal inside a wall.
    #[error("the {which} ({}) is inside a wall; expected a free cell", show([.at[0] as i64, .at[1] as i64, .at[2] as i64]))]
    InWall {
        /// "start" or "goal".
        which: &'static str,
        /// The cell given.
        at: Cell,
    },
    /// Neither the file nor the caller gives a start (or goal).
    #[error("the maze file marks no {which} ('{mark}') and none was given")]
    Missing {
        /// "start" or "goal".
        which: &'static str,
        /// The character that marks it in a maze file.
        mark: char,
    },
}

fn show(c: [i64; 3]) -> String {
    format!("{}, {}, {}", c[0], c[1], c[2])
}

impl Grid {
    /// Reads a maze file (format in the module documentation).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        Self::parse(&DataFile::read_kind(path, "a maze file (the text format of the Path-planning chapter)")?)
    }

    /// A grid with no walls (tests, benchmarks).
    pub fn open(nx: usize, ny: usize, nz: usize) -> Self {
        Grid { nx, ny, nz, walls: vec![false; nx * ny * nz], start: None, goal: None }
    }

    /// A grid with about `wall_percent` % walls, placed by the xorshift generator of [`crate::rng`] from
    /// `seed` (the same grid on every machine); the corners (0,0,0) and the opposite one are kept free.
    pub fn random(dims: [usize; 3], wall_percent: u64, seed: u64) -> Self {
        let mut g = Grid::open(dims[0], dims[1], dims[2]);
        let mut rng = crate::rng::XorShift::new(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        for w in g.walls.iter_mut() {
            *w = rng.next_u64() % 100 < wall_percent;
        }
        let last = g.walls.len() - 1;
        g.walls[0] = false;
        g.walls[last] = false;
        g.start = Some([0, 0, 0]);
        g.goal = Some(g.cell(last));
        g
    }

    /// Parses a maze file already read; `Err` names the file and line of the first bad character or row.
    pub fn parse(file: &DataFile) -> Result<Self, DataError> {
        let error = |line: usize, message: String| DataError {
            file: file.path().to_path_buf(),
            line: Some(line),
            field: None,
            message,
        };
        // Layers of (line number, row text), top row first.
        let mut layers: Vec<Vec<(usize, &str)>> = vec![Vec::new()];
        // The line of the '---' that opened each layer after the first: an empty layer is
        // reported there (a trailing '---' opens one), not at the maze's first row.
        let mut separators: Vec<usize> = Vec::new();
        for (i, raw) in file.text().lines().enumerate() {
            let line = raw.trim_end();
            if line.starts_with(';') || line.is_empty() {
                continue;
            }
            if line == "---" {
                layers.push(Vec::new());
                separators.push(i + 1);
                continue;
            }
            layers.last_mut().expect("one layer").push((i + 1, line));
        }
        if layers.iter().all(Vec::is_empty) {
            return Err(DataError {
                file: file.path().to_path_buf(),
                line: None,
                field: None,
                message: "no maze rows; expected rows of '.', '#', 'S', 'G' (see the Path-planning chapter for the format)".into(),
            });
        }
        let (first_line, first_row) = layers[0].first().copied().ok_or_else(|| {
            error(
                separators.first().copied().unwrap_or(1),
                "the first layer is empty; expected rows before '---'".into(),
            )
        })?;
        let nx = first_row.chars().count();
        let ny = layers[0].len();
        let nz = layers.len();
        let cells = nx.saturating_mul(ny).saturating_mul(nz);
        if cells > MAX_CELLS {
            return Err(error(
                first_line,
                format!(
                    "a maze of {nx} × {ny} × {nz} = {cells} cells; expected at most {MAX_CELLS} \
                     (128 × 128: beyond it the report's list-scanning planner runs for minutes)"
                ),
            ));
        }
        let mut grid = Grid { nx, ny, nz, walls: vec![false; nx * ny * nz], start: None, goal: None };
        for (z, layer) in layers.iter().enumerate() {
            if layer.is_empty() {
                let opened_at = separators[z - 1];
                return Err(error(
                    opened_at,
                    format!(
                        "a '---' with no rows after it opens an empty layer z = {z}; expected {ny} rows like layer 0 (or delete this '---')"
                    ),
                ));
            }
            if layer.len() != ny {
                let line = layer[0].0;
                return Err(error(
                    line,
                    format!("layer z = {z} has {} rows; expected {ny} like layer 0", layer.len()),
                ));
            }
            for (r, &(line, row)) in layer.iter().enumerate() {
                let y = ny - 1 - r;
                if row.chars().count() != nx {
                    return Err(error(
                        line,
                        format!(
                            "row has {} cells; expected {nx} like the first row (line {first_line})",
                            row.chars().count()
                        ),
                    ));
                }
                for (x, ch) in row.chars().enumerate() {
                    let cell = [x, y, z];
                    match ch {
                        '.' => {}
                        '#' => {
                            let i = grid.index(cell);
                            grid.walls[i] = true;
                        }
                        'S' | 'G' => {
                            let slot = if ch == 'S' { &mut grid.start } else { &mut grid.goal };
                            if let Some(c) = slot {
                                return Err(error(
                                    line,
                                    format!(
                                        "a second '{ch}' at x = {x}; the first is at ({}, {}, {})",
                                        c[0], c[1], c[2]
                                    ),
                                ));
                            }
                            *slot = Some(cell);
                        }
                        other => {
                            return Err(error(
                                line,
                                format!(
                                    "unknown cell '{other}' at column {}; expected '.', '#', 'S' or 'G'",
                                    x + 1
                                ),
                            ));
                        }
                    }
                }
            }
        }
        Ok(grid)
    }

    /// Cells along x, y, z.
    pub fn dims(&self) -> [usize; 3] {
        [self.nx, self.ny, self.nz]
    }

    /// The index of a cell: x + nx (y + ny z).
    pub fn index(&self, c: Cell) -> usize {
        c[0] + self.nx * (c[1] + self.ny * c[2])
    }

    /// The cell of an index (the inverse of [`Grid::index`]).
    #[inline]
    pub fn cell(&self, i: usize) -> Cell {
        // The heuristic converts two cells at every push: i / nx and i % nx are one division,
        // splitting the row into y and z a second, needed only beyond the first layer.
        let row = i / self.nx;
        if row < self.ny { [i % self.nx, row, 0] } else { [i % self.nx, row % self.ny, row / self.ny] }
    }

    /// Whether the cell is a wall.
    pub fn is_wall(&self, c: Cell) -> bool {
        self.walls[self.index(c)]
    }

    /// Checks a start or goal given as signed coordinates: inside the grid and free.
    pub fn check_cell(&self, which: &'static str, at: [i64; 3]) -> Result<Cell, GridError> {
        let dims = self.dims();
        if (0..3).any(|k| at[k] < 0 || at[k] as usize >= dims[k]) {
            return Err(GridError::OutsideGrid { which, at, dims });
        }
        let c = [at[0] as usize, at[1] as usize, at[2] as usize];
        if self.is_wall(c) {
            return Err(GridError::InWall { which, at: c });
        }
        Ok(c)
    }

    /// Calls `visit(neighbour)` for each free neighbour in the order −x, +x, −y, +y, −z, +z.
    ///
    /// **Task** `grid_neighbours` (`scripts/task.sh start grid_neighbours`). `i` is the index of
    /// a cell, x + nx (y + ny z) ([`Grid::index`]). Call `visit(j)` with the index j of each cell
    /// one move away along ±x, ±y or ±z (no diagonal moves: a flat maze, nz = 1, is 4-connected,
    /// a layered one 6-connected) that is inside the grid and not a wall (`self.walls[j]`), in the
    /// order −x, +x, −y, +y, −z, +z. A cell on an edge of the grid has no neighbour beyond it: the
    /// index must not wrap round to the other side. Checked by `tests/tasks/search.rs` and the
    /// pinned answers of the 2D and 3D mazes.
    #[inline]
    pub fn neighbours(&self, i: usize, mut visit: impl FnMut(usize)) {
        let (nx, nxy) = (self.nx, self.nx * self.ny);
        let x = i % nx;
        let y = (i / nx) % self.ny;
        let z = i / nxy;
        let mut try_visit = |j: usize| {
            if !self.walls[j] {
                visit(j)
            }
        };
        if x > 0 {
            try_visit(i - 1);
        }
        if x + 1 < nx {
            try_visit(i + 1);
        }
        if y > 0 {
            try_visit(i - nx);
        }
        if y + 1 < self.ny {
            try_visit(i + nx);
        }
        if z > 0 {
            try_visit(i - nxy);
        }
        if z + 1 < self.nz {
            try_visit(i + nxy);
        }
    }

    /// Straight-line distance between two cells.
    #[inline]
    pub fn distance(&self, a: usize, b: usize) -> f64 {
        let (a, b) = (self.cell(a), self.cell(b));
        // One conversion of the signed difference: as exact as converting both coordinates,
        // and cheaper (x86-64 converts unsigned integers to floating point in several steps).
        let d = |k: usize| (a[k] as i64 - b[k] as i64) as f64;
        (d(0) * d(0) + d(1) * d(1) + d(2) * d(2)).sqrt()
    }
}

/// A grid with a goal: what the search loop walks. Moves cost 1, h = straight-line distance.
#[derive(Debug, Clone, Copy)]
pub struct GridSpace<'a> {
    /// The maze.
    pub grid: &'a Grid,
    /// The goal's index.
    pub goal: usize,
}

impl SearchSpace for GridSpace<'_> {
    fn node_count(&self) -> usize {
        self.grid.walls.len()
    }
    #[inline]
    fn successors(&self, node: usize, mut visit: impl FnMut(usize, f64)) {
        self.grid.neighbours(node, |j| visit(j, 1.0));
    }
    #[inline]
    fn heuristic(&self, node: usize) -> f64 {
        self.grid.distance(node, self.goal)
    }
    fn name(&self, node: usize) -> String {
        let c = self.grid.cell(node);
        if self.grid.nz == 1 {
            format!("({},{})", c[0], c[1])
        } else {
            format!("({},{},{})", c[0], c[1], c[2])
        }
    }
}

impl fmt::Display for Grid {
    /// The maze in its own file format (without comments).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for z in 0..self.nz {
            if z > 0 {
                writeln!(f, "---")?;
            }
            for y in (0..self.ny).rev() {
                let row: String = (0..self.nx)
                    .map(|x| {
                        let c = [x, y, z];
                        if Some(c) == self.start {
                            'S'
                        } else if Some(c) == self.goal {
                            'G'
                        } else if self.is_wall(c) {
                            '#'
                        } else {
                            '.'
                        }
                    })
                    .collect();
                writeln!(f, "{row}")?;
            }
        }
        Ok(())
    }
}
