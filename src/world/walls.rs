//! A grid maze in metres. Cell (i, j, k) has its centre at `origin + cell_size · (i, j, k)` and
//! is a cube of side `cell_size` around it; in a flat maze (one layer) the walls are extruded
//! from the ground up to `wall_height`. Outside the grid the maze's outer frame is a wall too,
//! and the ground (z = 0) is always one, so a vehicle that leaves the maze or drops is caught.

use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::contact::{MAX_WALL_STIFFNESS, WallModel};
use crate::data::{DataError, DataFile, coordinates, positive, require_finite, shown};
use crate::search::Grid;

/// How grid cells map to metres, as a mission's data file states it.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GridMap {
    /// The side of one cell [m].
    pub cell_size: f64,
    /// Where the centre of cell (0, 0, 0) is [m].
    pub origin: [f64; 3],
    /// How high a flat maze's walls are [m] (ignored in 3D, where each layer is a cell high).
    pub wall_height: f64,
}

impl GridMap {
    /// The centre of a cell [m].
    pub fn centre(&self, cell: [usize; 3]) -> [f64; 3] {
        std::array::from_fn(|a| self.origin[a] + self.cell_size * cell[a] as f64)
    }

    /// The box a wall cell fills [m]: its corners with the smallest and the largest coordinates.
    ///
    /// **Task** `wall_box` (`scripts/task.sh start wall_box`). Return `(min, max)` [m] of the
    /// wall cell `cell` = (i, j, k) of a maze laid out by this map: the cell is a square of side
    /// `cell_size` [m] in x and y, centred on `origin + cell_size · (i, j, k)` (so cell (0, 0, 0)
    /// is centred on `origin`, not cornered there). In a `flat` maze (one layer) the wall stands
    /// from the ground, z = 0, up to `wall_height` [m], whatever the origin's height; in a 3D maze
    /// it is a cube, its layer's slab of one `cell_size` centred on the cell's height. No errors:
    /// the map was checked when it was read. Every wall of §6.1's two mazes and of §6.4's is laid
    /// out by it, so the walls of the figures, each clearance and the nearest wall named in the
    /// answers are yours. Checked by `tests/tasks/simulation.rs` and the pinned answers of §6.1
    /// and §6.4.
    pub fn cell_box(&self, cell: [usize; 3], flat: bool) -> ([f64; 3], [f64; 3]) {
        let c = self.centre(cell);
        let h = self.cell_size / 2.0;
        let (zmin, zmax) = if flat { (0.0, self.wall_height) } else { (c[2] - h, c[2] + h) };
        ([c[0] - h, c[1] - h, zmin], [c[0] + h, c[1] + h, zmax])
    }
}

/// An axis-aligned box the vehicle must not touch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Wall {
    /// What the box is, as a crash report names it ("wall cell (8, 1)", "the ground").
    pub name: String,
    /// The corner with the smallest coordinates [m].
    pub min: [f64; 3],
    /// The corner with the largest coordinates [m].
    pub max: [f64; 3],
}

impl Wall {
    /// The point of the box nearest to `p` (p itself when inside).
    pub fn nearest(&self, p: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|a, _| p[a].clamp(self.min[a], self.max[a]))
    }

    /// The distance from `p` to the box, 0 inside it.
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        (p - self.nearest(p)).norm()
    }
}

/// The walls of a maze, the vehicle's size, and the distance between them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Walls {
    /// Every box: wall cells first, then the outer frame and the ground.
    pub walls: Vec<Wall>,
    /// The vehicle's radius [m]: it touches a wall when its centre comes this close.
    pub vehicle_radius: f64,
}

/// The clearance of the vehicle at one point: the gap to the nearest wall.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Clearance {
    /// Distance from the vehicle's surface to the nearest wall [m]; below 0 it touches.
    pub gap: f64,
    /// Which wall is nearest (index into [`Walls::walls`]).
    pub wall: usize,
    /// The nearest point of that wall [m].
    pub nearest: [f64; 3],
}

/// The frame around the maze is this thick [m]: thick enough that no step jumps it.
const FRAME: f64 = 10.0;

impl Walls {
    /// The walls of `grid` laid out by `map`, with the frame around the grid and the ground.
    pub fn from_grid(grid: &Grid, map: &GridMap, vehicle_radius: f64) -> Self {
        let h = map.cell_size / 2.0;
        let flat = grid.nz == 1;
        let mut walls = Vec::new();
        for index in 0..grid.walls.len() {
            if !grid.walls[index] {
                continue;
            }
            let cell = grid.cell(index);
            let (min, max) = map.cell_box(cell, flat);
            let name = if flat {
                format!("wall cell ({}, {})", cell[0], cell[1])
            } else {
                format!("wall cell ({}, {}, {})", cell[0], cell[1], cell[2])
            };
            walls.push(Wall { name, min, max });
        }
        // The inside of the maze: from the first cell's outer face to the last cell's.
        let lo: [f64; 3] = std::array::from_fn(|a| map.origin[a] - h);
        let hi: [f64; 3] = std::array::from_fn(|a| map.origin[a] - h + map.cell_size * grid.dims()[a] as f64);
        let top = if flat { map.wall_height } else { hi[2] };
        let (bottom, ceiling) = (0.0_f64.min(lo[2]), top + FRAME);
        let frame = |name: &str, min: [f64; 3], max: [f64; 3]| Wall { name: name.to_string(), min, max };
        walls.push(frame(
            "the maze's outer wall at x min",
            [lo[0] - FRAME, lo[1] - FRAME, bottom],
            [lo[0], hi[1] + FRAME, top],
        ));
        walls.push(frame(
            "the maze's outer wall at x max",
            [hi[0], lo[1] - FRAME, bottom],
            [hi[0] + FRAME, hi[1] + FRAME, top],
        ));
        walls.push(frame(
            "the maze's outer wall at y min",
            [lo[0] - FRAME, lo[1] - FRAME, bottom],
            [hi[0] + FRAME, lo[1], top],
        ));
        walls.push(frame(
            "the maze's outer wall at y max",
            [lo[0] - FRAME, hi[1], bottom],
            [hi[0] + FRAME, hi[1] + FRAME, top],
        ));
        if !flat {
            walls.push(frame(
                "the maze's ceiling",
                [lo[0] - FRAME, lo[1] - FRAME, hi[2]],
                [hi[0] + FRAME, hi[1] + FRAME, ceiling],
            ));
        }
        walls.push(frame(
            "the ground",
            [lo[0] - FRAME, lo[1] - FRAME, bottom - FRAME],
            [hi[0] + FRAME, hi[1] + FRAME, bottom],
        ));
        Self { walls, vehicle_radius }
    }

    /// The gap from the vehicle at `p` to the nearest wall.
    pub fn clearance(&self, p: &Vector3<f64>) -> Clearance {
        let (wall, distance) = self
            .walls
            .iter()
            .map(|w| w.distance(p))
            .enumerate()
            .fold((0, f64::INFINITY), |best, (i, d)| if d < best.1 { (i, d) } else { best });
        let nearest = self.walls[wall].nearest(p);
        Clearance { gap: distance - self.vehicle_radius, wall, nearest: [nearest[0], nearest[1], nearest[2]] }
    }

    /// The walls of a flat maze seen from above, for a top-view figure: cells only.
    pub fn cells(&self) -> impl Iterator<Item = &Wall> {
        self.walls.iter().filter(|w| w.name.starts_with("wall cell"))
    }
}

/// Checks a mission file's world (map, radius; the wall model is checked as it is read) and reads
/// its maze, named relative to the file's folder: the Simulation chapter's maze flight and its
/// aggressive flight read their worlds with it.
pub(crate) fn load_world(
    file: &DataFile,
    maze: &Path,
    map: &GridMap,
    radius: f64,
    walls: &WallModel,
) -> Result<Grid, DataError> {
    positive(file, "map.cell_size", map.cell_size)?;
    positive(file, "map.wall_height", map.wall_height)?;
    positive(file, "vehicle_radius", radius)?;
    coordinates(file, "map.origin", &[map.origin])?;
    if let WallModel::SpringDamper { stiffness } = *walls {
        require_finite(file, "walls.stiffness", stiffness)?;
        if !(stiffness > 0.0 && stiffness <= MAX_WALL_STIFFNESS) {
            return Err(file.error(
                "walls.stiffness",
                format!(
                    "expected a wall stiffness above 0 and at most {} N/m (stiffer springs need a finer integrator \
                     step than the flights take; the report's is 100 N/m), found {}",
                    shown(MAX_WALL_STIFFNESS),
                    shown(stiffness)
                ),
            ));
        }
    }
    file.load_named("maze", maze, Grid::load)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::DataFile;

    fn maze(text: &str) -> Grid {
        Grid::parse(&DataFile::from_text("test.txt", text)).unwrap()
    }

    const MAP: GridMap = GridMap { cell_size: 1.0, origin: [0.0, 0.0, 1.0], wall_height: 2.0 };

    #[test]
    fn a_wall_cell_is_a_unit_box_around_its_centre() {
        // Rows top (y = 1) to bottom (y = 0): the wall is cell (1, 0).
        let walls = Walls::from_grid(&maze("..\n.#\n"), &MAP, 0.25);
        assert_eq!(
            walls.walls[0],
            Wall { name: "wall cell (1, 0)".into(), min: [0.5, -0.5, 0.0], max: [1.5, 0.5, 2.0] }
        );
        // From the centre of cell (0, 0) the wall's face is 0.5 m away, the sphere's 0.25 m.
        let c = walls.clearance(&Vector3::new(0.0, 0.0, 1.0));
        assert!((c.gap - 0.25).abs() < 1e-15, "{c:?}");
        // The outer walls at x min and y min are as near: the first found (the cell) is named.
        assert_eq!((c.wall, c.nearest), (0, [0.5, 0.0, 1.0]));
    }

    #[test]
    fn leaving_the_maze_or_dropping_touches_a_wall() {
        let walls = Walls::from_grid(&maze("..\n..\n"), &MAP, 0.25);
        let name = |p: Vector3<f64>| walls.walls[walls.clearance(&p).wall].name.clone();
        assert!(walls.clearance(&Vector3::new(-0.4, 0.5, 1.0)).gap < 0.0);
        assert_eq!(name(Vector3::new(-0.4, 0.5, 1.0)), "the maze's outer wall at x min");
        assert_eq!(name(Vector3::new(0.5, 0.5, 0.1)), "the ground");
        // Above a flat maze's walls the vehicle is free.
        assert!(walls.clearance(&Vector3::new(-0.6, 0.5, 3.0)).gap > 0.0);
    }

    #[test]
    fn a_three_dimensional_maze_has_cubes_and_a_ceiling() {
        let map = GridMap { cell_size: 2.0, origin: [0.0, 0.0, 1.0], wall_height: 0.0 };
        let walls = Walls::from_grid(&maze(".#\n..\n---\n..\n..\n"), &map, 0.1);
        assert_eq!(
            walls.walls[0],
            Wall { name: "wall cell (1, 1, 0)".into(), min: [1.0, 1.0, 0.0], max: [3.0, 3.0, 2.0] }
        );
        let c = walls.clearance(&Vector3::new(0.0, 0.0, 3.8));
        assert_eq!(walls.walls[c.wall].name, "the maze's ceiling");
        assert!((c.gap - 0.1).abs() < 1e-12);
    }
}
