//! What happens when the vehicle meets a wall. Two models, and a run says which it uses:
//! - `crash`: the first contact ends the run, reported with its time, place and wall;
//! - `spring-damper`: the report's simulator wall (§8.2.2 listing: stiffness_wall = 100 N/m,
//!   critical_damping_wall = 2 √(m k)) pushes back with F = k d n − c (v · n) n while the
//!   sphere is pressed d metres into it along the wall's normal n; the run goes on, and the
//!   first contact is still reported.

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::walls::Walls;
use crate::model::{EulerModel, EulerState, RotorSpeeds};
use crate::sim::{Dynamics, Monitor, StopReason};

/// Which wall a run flies with.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(try_from = "WallsTable", tag = "model", rename_all = "kebab-case")]
pub enum WallModel {
    /// A contact ends the run: a crash.
    Crash,
    /// The report's wall: a spring with stiffness [N/m], critically damped for the vehicle's mass.
    SpringDamper {
        /// k [N/m].
        stiffness: f64,
    },
}

/// A `[walls]` table as a file writes it. Read through this, not as a tagged enum, because
/// serde's tagged enums let a unit variant's extra keys pass: `model = "crash"` with a
/// `stiffness` was flown as a crash, the stiffness silently dropped (issue 30, class 6).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WallsTable {
    model: WallKind,
    stiffness: Option<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "kebab-case")]
enum WallKind {
    Crash,
    SpringDamper,
}

/// The stiffest wall a file may give [N/m]: stiffer springs need a finer integrator step than
/// the flights take (the report's is 100 N/m).
pub const MAX_WALL_STIFFNESS: f64 = 1e6;

impl TryFrom<WallsTable> for WallModel {
    type Error = String;
    fn try_from(t: WallsTable) -> Result<Self, String> {
        match (t.model, t.stiffness) {
            (WallKind::Crash, None) => Ok(WallModel::Crash),
            (WallKind::Crash, Some(_)) => Err("`stiffness` is given, but model = \"crash\" ends a run at the first \
                 contact and has no stiffness: remove it, or set model = \"spring-damper\""
                .to_string()),
            (WallKind::SpringDamper, None) => {
                Err("model = \"spring-damper\" needs `stiffness`, the wall's spring constant in N/m (the report's is 100)"
                    .to_string())
            }
            (WallKind::SpringDamper, Some(k)) => Ok(WallModel::SpringDamper { stiffness: k }),
        }
    }
}

impl WallModel {
    /// How the pages and tables name it.
    pub fn label(&self) -> String {
        match self {
            WallModel::Crash => "a contact ends the run (crash)".to_string(),
            WallModel::SpringDamper { stiffness } => {
                format!(
                    "spring-damper wall, k = {} N/m, critically damped",
                    crate::fixed::fixed(*stiffness, 1)
                )
            }
        }
    }
}

/// The first contact of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Contact {
    /// When [s].
    pub time: f64,
    /// Where the vehicle's centre was [m].
    pub position: [f64; 3],
    /// Which wall it touched.
    pub wall: String,
}

/// Watches a run's clearance at every control instant: keeps the smallest gap, where and when,
/// and the first contact; under the crash model a contact ends the run.
#[derive(Debug, Clone)]
pub struct ClearanceWatch<'a> {
    /// The walls watched.
    pub walls: &'a Walls,
    /// Whether a contact ends the run.
    pub model: WallModel,
    /// The smallest gap so far [m], its time [s] and the vehicle's position then [m].
    pub smallest: Option<(f64, f64, [f64; 3])>,
    /// The first contact, if any.
    pub contact: Option<Contact>,
}

impl<'a> ClearanceWatch<'a> {
    /// A watch that has seen nothing yet.
    pub fn new(walls: &'a Walls, model: WallModel) -> Self {
        Self { walls, model, smallest: None, contact: None }
    }
}

impl Monitor<12> for ClearanceWatch<'_> {
    fn check(&mut self, t: f64, x: &EulerState) -> Option<StopReason> {
        let p = Vector3::new(x[0], x[1], x[2]);
        let c = self.walls.clearance(&p);
        let position = [x[0], x[1], x[2]];
        if self.smallest.is_none_or(|(gap, _, _)| c.gap < gap) {
            self.smallest = Some((c.gap, t, position));
        }
        if c.gap < 0.0 && self.contact.is_none() {
            let wall = self.walls.walls[c.wall].name.clone();
            self.contact = Some(Contact { time: t, position, wall: wall.clone() });
            if self.model == WallModel::Crash {
                return Some(StopReason::Contact { obstacle: wall, position });
            }
        }
        None
    }
}

/// The vehicle's Euler model with the spring-damper walls' force added to its acceleration.
#[derive(Debug, Clone, Copy)]
pub struct SpringDamperWalls<'a> {
    /// The vehicle's own dynamics.
    pub model: EulerModel<'a>,
    /// The walls.
    pub walls: &'a Walls,
    /// k [N/m].
    pub stiffness: f64,
}

impl SpringDamperWalls<'_> {
    /// The walls' force on the vehicle at position `p` with velocity `v` [N].
    pub fn force(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let r = self.walls.vehicle_radius;
        let k = self.stiffness;
        let c = 2.0 * (self.model.vehicle.mass * k).sqrt();
        let mut force = Vector3::zeros();
        for wall in &self.walls.walls {
            let nearest = wall.nearest(p);
            let away = p - nearest;
            let distance = away.norm();
            if distance >= r {
                continue;
            }
            // The normal: away from the box, or (centre inside it) out through the nearest face.
            let normal = if distance > 0.0 { away / distance } else { inside_normal(wall, p) };
            let depth = r - distance;
            let closing = v.dot(&normal).min(0.0);
            force += normal * (k * depth - c * closing);
        }
        force
    }
}

fn inside_normal(wall: &super::walls::Wall, p: &Vector3<f64>) -> Vector3<f64> {
    let mut best = (f64::INFINITY, Vector3::zeros());
    for a in 0..3 {
        for (face, sign) in [(wall.min[a], -1.0), (wall.max[a], 1.0)] {
            let d = (p[a] - face).abs();
            if d < best.0 {
                let mut n = Vector3::zeros();
                n[a] = sign;
                best = (d, n);
            }
        }
    }
    best.1
}

impl Dynamics<12, 4> for SpringDamperWalls<'_> {
    fn derivative(&self, t: f64, x: &EulerState, u: &RotorSpeeds) -> EulerState {
        let mut dx = self.model.derivative(t, x, u);
        let f = self.force(&Vector3::new(x[0], x[1], x[2]), &Vector3::new(x[3], x[4], x[5]));
        let m = self.model.vehicle.mass;
        for a in 0..3 {
            dx[3 + a] += f[a] / m;
        }
        dx
    }
    fn check(&self, x: &SVector<f64, 12>) -> Result<(), StopReason> {
        self.model.check(x)
    }
    fn state_names(&self) -> [&'static str; 12] {
        self.model.state_names()
    }
    fn input_names(&self) -> [&'static str; 4] {
        self.model.input_names()
    }
    fn name(&self) -> &'static str {
        "Newton–Euler model (Euler angles) with spring-damper walls"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::DataFile;
    use crate::model::Vehicle;
    use crate::search::Grid;
    use crate::world::GridMap;

    fn walls() -> Walls {
        let grid = Grid::parse(&DataFile::from_text("t.txt", "...\n...\n...\n")).unwrap();
        Walls::from_grid(&grid, &GridMap { cell_size: 1.0, origin: [0.0, 0.0, 1.0], wall_height: 2.0 }, 0.25)
    }

    #[test]
    fn the_spring_pushes_out_and_damps_only_the_approach() {
        let vehicle = Vehicle::course().unwrap();
        let walls = walls();
        let w =
            SpringDamperWalls { model: EulerModel { vehicle: &vehicle }, walls: &walls, stiffness: 100.0 };
        // 5 cm into the outer wall at x min (its face at x = −0.5): pushed along +x.
        let p = Vector3::new(-0.3, 1.0, 1.0);
        let still = w.force(&p, &Vector3::zeros());
        assert!((still - Vector3::new(100.0 * 0.05, 0.0, 0.0)).norm() < 1e-12, "{still}");
        let c = 2.0 * (vehicle.mass * 100.0_f64).sqrt();
        let closing = w.force(&p, &Vector3::new(-1.0, 0.0, 0.0));
        assert!((closing[0] - (5.0 + c)).abs() < 1e-12);
        // Moving away, the damper does not pull it back in.
        assert_eq!(w.force(&p, &Vector3::new(1.0, 0.0, 0.0)), still);
        assert_eq!(w.force(&Vector3::new(1.0, 1.0, 1.0), &Vector3::zeros()), Vector3::zeros());
    }

    #[test]
    fn the_watch_keeps_the_smallest_gap_and_stops_at_contact_when_crashing() {
        let walls = walls();
        let mut x = EulerState::zeros();
        x[2] = 1.0;
        let mut crash = ClearanceWatch::new(&walls, WallModel::Crash);
        assert_eq!(crash.check(0.0, &x), None);
        x[0] = -0.3;
        let stop = crash.check(1.0, &x);
        assert!(
            matches!(stop, Some(StopReason::Contact { ref obstacle, .. }) if obstacle == "the maze's outer wall at x min"),
            "{stop:?}"
        );
        assert_eq!(crash.contact.as_ref().map(|c| c.time), Some(1.0));
        let mut spring = ClearanceWatch::new(&walls, WallModel::SpringDamper { stiffness: 100.0 });
        assert_eq!(spring.check(1.0, &x), None, "the spring-damper wall lets the run go on");
        let (gap, t, _) = spring.smallest.unwrap();
        assert!((gap + 0.05).abs() < 1e-12 && t == 1.0);
    }
}
