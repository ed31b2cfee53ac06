//! A flight plan a real aircraft can fly: take off from the floor, the route's waypoints, then a
//! descent ramp to the floor, the motors cut only on the ground; all of it inside the lab's
//! flight area (the cage), checked before take-off. The dry run and the radio flight of
//! `examples/crazyflie.rs` both fly it.
//!
//! Input: `examples/data/flight_plan.toml` (the cage and the landing).

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::mocap::Waypoint;
use crate::data::{DataError, DataFile, coordinates, positive, require_finite};
use crate::fixed::fixed;
use crate::model::EulerState;
use crate::sim::{Monitor, StopReason};

/// The flight area: a box in the motion-capture frame whose bottom is the floor.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Cage {
    /// The corner with the smallest coordinates [m]; its z is the floor.
    pub min: [f64; 3],
    /// The opposite corner [m].
    pub max: [f64; 3],
    /// Distance every planned point keeps from the cage's sides and ceiling [m].
    pub margin: f64,
}

/// How the plan lands.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Landing {
    /// Speed of the reference's ramp down to the floor [m/s].
    pub descent_speed: f64,
    /// Height above the floor below which the aircraft is on the ground [m].
    pub touchdown_height: f64,
    /// Time allowed after the ramp reaches the floor for the aircraft to touch down [s].
    pub allowance: f64,
}

/// How the aircraft stands before take-off.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TakeOff {
    /// Its yaw [deg] (counter-clockwise from the cage's x axis): put down by hand, not exactly
    /// facing +x.
    pub yaw: f64,
}

/// The flight plan file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FlightPlanProblem {
    /// The flight area.
    pub cage: Cage,
    /// The landing.
    pub landing: Landing,
    /// Before take-off.
    pub take_off: TakeOff,
    /// The file it was read from and the line of its `[cage]`, for the refusal of a plan.
    #[serde(skip)]
    origin: Option<(PathBuf, Option<usize>)>,
}

impl FlightPlanProblem {
    /// Reads and checks a flight plan file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let mut problem: Self = file.parse()?;
        let c = problem.cage;
        coordinates(&file, "cage.min", &[c.min])?;
        coordinates(&file, "cage.max", &[c.max])?;
        require_finite(&file, "cage.margin", c.margin)?;
        if !(0.0..=10.0).contains(&c.margin) {
            return Err(file.error("cage.margin", format!("expected 0 to 10 m, found {}", c.margin)));
        }
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            if c.max[a] - c.min[a] <= 2.0 * c.margin {
                return Err(file.error(
                    "cage.max",
                    format!(
                        "expected the cage's {axis} max above its min by more than twice the margin ({} m), found {} to {} m",
                        shown(c.margin),
                        shown(c.min[a]),
                        shown(c.max[a])
                    ),
                ));
            }
        }
        require_finite(&file, "take_off.yaw", problem.take_off.yaw)?;
        if problem.take_off.yaw.abs() > 90.0 {
            return Err(
                file.error("take_off.yaw", format!("expected −90 to 90°, found {}", problem.take_off.yaw))
            );
        }
        let l = problem.landing;
        for (field, v, hi) in [
            ("landing.descent_speed", l.descent_speed, 2.0),
            ("landing.touchdown_height", l.touchdown_height, 0.5),
            ("landing.allowance", l.allowance, 60.0),
        ] {
            positive(&file, field, v)?;
            if v > hi {
                return Err(
                    file.error(field, format!("expected a value above 0 and at most {hi}, found {v}"))
                );
            }
        }
        problem.origin = Some((file.path().to_path_buf(), file.line_of("cage")));
        Ok(problem)
    }

    /// The bundled `examples/data/flight_plan.toml`.
    pub fn bundled() -> Result<Self, DataError> {
        Self::load(crate::data::bundled_data("flight_plan.toml"))
    }

    /// The refusal of a plan, pointing at the cage in the file.
    fn refuse(&self, message: String) -> DataError {
        let (file, line) = self.origin.clone().unwrap_or_else(|| ("flight plan".into(), None));
        DataError { file, line, field: Some("cage".into()), message }
    }
}

fn shown(v: f64) -> String {
    crate::data::shown(v)
}

/// What the aircraft is doing at an instant of the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Phase {
    /// Flying to waypoint `k` (from 0).
    Waypoint(usize),
    /// Descending to the floor.
    Landing,
    /// On the ground, motors off.
    Landed,
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Phase::Waypoint(k) => f.pad(&k.to_string()),
            Phase::Landing => f.pad("land"),
            Phase::Landed => f.pad("off"),
        }
    }
}

/// A plan inside its cage: take off under the first waypoint, hold each waypoint for `segment`
/// seconds, then descend from the last at the landing's speed to the floor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightPlan {
    /// The waypoints, in order.
    pub waypoints: Vec<[f64; 3]>,
    /// [s] spent on each waypoint.
    pub segment: f64,
    /// The cage.
    pub cage: Cage,
    /// The landing.
    pub landing: Landing,
    /// The report's landing point, where the route had one: left out of the plan.
    pub report_landing: Option<[f64; 3]>,
    /// The aircraft's yaw before take-off [rad].
    pub initial_yaw: f64,
}

impl FlightPlan {
    /// The plan through `waypoints` (motion-capture positions), refused with the first point
    /// outside the cage less its margin: the take-off point, a waypoint, or the touchdown point.
    pub fn new(waypoints: &[[f64; 3]], segment: f64, problem: &FlightPlanProblem) -> Result<Self, DataError> {
        let (Some(first), Some(last)) = (waypoints.first(), waypoints.last()) else {
            return Err(problem.refuse("expected a route of at least one waypoint, found none".into()));
        };
        let cage = problem.cage;
        let floor = cage.min[2];
        let points = std::iter::once(("the take-off point".to_string(), [first[0], first[1], floor]))
            .chain(waypoints.iter().enumerate().map(|(k, p)| (format!("waypoint {k}"), *p)))
            .chain(std::iter::once(("the touchdown point".to_string(), [last[0], last[1], floor])));
        for (name, p) in points {
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                // The floor itself is where the plan starts and ends: no margin below.
                let lo = if a == 2 { floor } else { cage.min[a] + cage.margin };
                let hi = cage.max[a] - cage.margin;
                if !(lo..=hi).contains(&p[a]) {
                    let by = if p[a] < lo { lo - p[a] } else { p[a] - hi };
                    return Err(problem.refuse(format!(
                        "the flight plan leaves the cage, so it is refused before take-off: {name} at ({}, {}, {}) m is outside {axis} ∈ [{}, {}] m (the cage less its {} m margin) by {} m; move the route or enlarge [cage]",
                        fixed(p[0], 3),
                        fixed(p[1], 3),
                        fixed(p[2], 3),
                        fixed(lo, 3),
                        fixed(hi, 3),
                        fixed(cage.margin, 2),
                        fixed(by, 3)
                    )));
                }
            }
        }
        Ok(Self {
            waypoints: waypoints.to_vec(),
            segment,
            cage,
            landing: problem.landing,
            report_landing: None,
            initial_yaw: problem.take_off.yaw.to_radians(),
        })
    }

    /// The plan through a calibrated route's corners. The report's own landing point, 1 m below
    /// the last corner (still in the air), is left out: the plan lands on the floor instead.
    pub fn from_route(
        route: &[Waypoint],
        segment: f64,
        problem: &FlightPlanProblem,
    ) -> Result<Self, DataError> {
        let corners = &route[..route.len().saturating_sub(1)];
        let mut plan = Self::new(&corners.iter().map(|w| w.position).collect::<Vec<_>>(), segment, problem)?;
        plan.report_landing = route.last().map(|w| w.position);
        Ok(plan)
    }

    /// The floor's height [m].
    pub fn floor(&self) -> f64 {
        self.cage.min[2]
    }

    /// Where the aircraft starts: on the floor under the first waypoint.
    pub fn take_off(&self) -> [f64; 3] {
        let p = self.waypoints[0];
        [p[0], p[1], self.floor()]
    }

    /// When the descent starts [s].
    pub fn landing_start(&self) -> f64 {
        self.segment * self.waypoints.len() as f64
    }

    /// When the ramp reaches the floor [s].
    pub fn ramp_end(&self) -> f64 {
        let last = self.waypoints[self.waypoints.len() - 1];
        self.landing_start() + (last[2] - self.floor()).max(0.0) / self.landing.descent_speed
    }

    /// The latest the aircraft may touch down [s]: the ramp's end and the allowance.
    pub fn deadline(&self) -> f64 {
        self.ramp_end() + self.landing.allowance
    }

    /// The phase of the plan at `t` [s] while the aircraft is flying.
    pub fn phase(&self, t: f64) -> Phase {
        if t < self.landing_start() {
            Phase::Waypoint(((t / self.segment).floor().max(0.0) as usize).min(self.waypoints.len() - 1))
        } else {
            Phase::Landing
        }
    }

    /// The reference (x*, y*, z*, ψ*) at `t` [s]: each waypoint held, then the ramp down.
    pub fn reference(&self, t: f64) -> SVector<f64, 4> {
        match self.phase(t) {
            Phase::Waypoint(k) => {
                let p = self.waypoints[k];
                SVector::<f64, 4>::new(p[0], p[1], p[2], 0.0)
            }
            _ => {
                let p = self.waypoints[self.waypoints.len() - 1];
                let z = (p[2] - self.landing.descent_speed * (t - self.landing_start())).max(self.floor());
                SVector::<f64, 4>::new(p[0], p[1], z, 0.0)
            }
        }
    }

    /// Whether an aircraft at height `z` [m] at `t` [s] has landed: descending, and on the ground.
    pub fn touched_down(&self, t: f64, z: f64) -> bool {
        t >= self.landing_start() && z <= self.floor() + self.landing.touchdown_height
    }

    /// Whether `p` [m] is inside the cage (its walls, not the margin).
    pub fn inside(&self, p: [f64; 3]) -> bool {
        (0..3).all(|a| p[a] >= self.cage.min[a] - 1e-9 && p[a] <= self.cage.max[a])
    }
}

/// Watches a simulated flight of a plan: it stops at touchdown (a contact with the floor while
/// landing), and at a contact with the floor before that or with the cage's netting (a crash).
#[derive(Debug, Clone)]
pub struct PlanWatch<'a> {
    plan: &'a FlightPlan,
    /// Set once the aircraft has left the ground.
    airborne: bool,
    /// When and where it touched down [s], [m].
    pub touchdown: Option<(f64, [f64; 3])>,
}

/// The obstacle a touchdown stops the run with.
pub const TOUCHDOWN: &str = "the floor (touchdown)";

impl<'a> PlanWatch<'a> {
    /// A watch of `plan` that has seen nothing yet.
    pub fn new(plan: &'a FlightPlan) -> Self {
        Self { plan, airborne: false, touchdown: None }
    }
}

impl Monitor<12> for PlanWatch<'_> {
    fn check(&mut self, t: f64, x: &EulerState) -> Option<StopReason> {
        let position = [x[0], x[1], x[2]];
        let on_ground = x[2] <= self.plan.floor() + self.plan.landing.touchdown_height;
        if !self.airborne {
            self.airborne = !on_ground;
        } else if on_ground {
            if self.plan.touched_down(t, x[2]) {
                self.touchdown = Some((t, position));
                return Some(StopReason::Contact { obstacle: TOUCHDOWN.into(), position });
            }
            return Some(StopReason::Contact { obstacle: "the floor, before the landing".into(), position });
        }
        if !self.plan.inside(position) {
            return Some(StopReason::Contact { obstacle: "the cage's netting".into(), position });
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(text: &str) -> Result<FlightPlanProblem, DataError> {
        // One file per call: the tests run in parallel in one process.
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = crate::data::Scratch::new(&format!("flight-plan-{n}"));
        let path = dir.join("plan.toml");
        std::fs::write(&path, text).unwrap();
        FlightPlanProblem::load(&path)
    }
    const CAGE: &str = "[cage]\nmin = [0.0, 0.0, 0.0]\nmax = [4.0, 3.0, 2.5]\nmargin = 0.2\n\
        [landing]\ndescent_speed = 0.5\ntouchdown_height = 0.03\nallowance = 5.0\n[take_off]\nyaw = 10.0\n";

    #[test]
    fn the_reference_holds_each_waypoint_then_ramps_to_the_floor() {
        let p = problem(CAGE).unwrap();
        let plan = FlightPlan::new(&[[1.0, 1.0, 0.5], [2.0, 1.0, 1.5]], 3.0, &p).unwrap();
        assert_eq!(plan.reference(0.0).as_slice(), &[1.0, 1.0, 0.5, 0.0]);
        assert_eq!(plan.reference(5.9).as_slice(), &[2.0, 1.0, 1.5, 0.0]);
        assert_eq!(plan.phase(5.9), Phase::Waypoint(1));
        assert_eq!(plan.phase(6.0), Phase::Landing);
        assert!((plan.reference(7.0)[2] - 1.0).abs() < 1e-12, "0.5 m/s for 1 s from 1.5 m");
        assert_eq!(plan.reference(100.0)[2], 0.0, "the ramp stops at the floor");
        assert_eq!((plan.ramp_end(), plan.deadline()), (9.0, 14.0));
        assert!(
            !plan.touched_down(5.0, 0.0) && plan.touched_down(6.5, 0.02) && !plan.touched_down(6.5, 0.04)
        );
        assert_eq!(plan.take_off(), [1.0, 1.0, 0.0]);
    }

    #[test]
    fn a_plan_leaving_the_cage_is_refused_with_its_first_point_outside() {
        let p = problem(CAGE).unwrap();
        let e = FlightPlan::new(&[[1.0, 1.0, 0.5], [3.9, 1.0, 1.5], [1.0, 1.0, 2.6]], 3.0, &p)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("plan.toml:1:")
                && e.contains("waypoint 1 at (3.900, 1.000, 1.500) m is outside x ∈ [0.200, 3.800] m"),
            "{e}"
        );
        assert!(e.contains("by 0.100 m"), "{e}");
        let e = FlightPlan::new(&[[0.1, 1.0, 0.5]], 3.0, &p).unwrap_err().to_string();
        assert!(e.contains("the take-off point at (0.100, 1.000, 0.000)"), "{e}");
        let e = FlightPlan::new(&[[1.0, 1.0, 2.4]], 3.0, &p).unwrap_err().to_string();
        assert!(e.contains("waypoint 0") && e.contains("z ∈ [0.000, 2.300]"), "{e}");
        assert!(FlightPlan::new(&[], 3.0, &p).unwrap_err().to_string().contains("at least one waypoint"));
    }

    #[test]
    fn bad_cages_and_landings_are_refused_with_their_field() {
        let e =
            problem(&CAGE.replace("max = [4.0, 3.0, 2.5]", "max = [4.0, 0.3, 2.5]")).unwrap_err().to_string();
        assert!(e.contains("cage.max") && e.contains("y max above its min"), "{e}");
        let e = problem(&CAGE.replace("descent_speed = 0.5", "descent_speed = 0.0")).unwrap_err().to_string();
        assert!(e.contains("landing.descent_speed"), "{e}");
        let e = problem(&CAGE.replace("touchdown_height = 0.03", "touchdown_height = 3.0"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("landing.touchdown_height") && e.contains("at most 0.5"), "{e}");
    }
}
