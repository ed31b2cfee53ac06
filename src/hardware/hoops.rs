//! Exercise 7.3: aggressively through four hoops. The trajectory is the Trajectories chapter's
//! §7.3 problem (`examples/data/min_snap_hoops.toml`: the report's knots, waypoints and
//! corridors about assumed hoop positions), solved at the file's degree (9, the lowest with a
//! trajectory; that chapter compares 7 to 20). It is flown on the simulated Crazyflie with the §7.2
//! gains, twice: with its position as the reference (the report's Simulink model), and with its
//! velocity and acceleration fed forward. A [`HoopWatch`] keeps each hoop's smallest rim gap and
//! the passes through it; touching a rim ends the flight.
//! Input: `examples/data/hoops.toml` (which names the trajectory's and the gains' files).

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::acceptance::AcceptanceProblem;
use super::cascade::ReportCascade;
use crate::control::spec::LoopSpec;
use crate::data::{DataError, DataFile, check_names, coordinates, count, positive};
use crate::fixed::fixed;
use crate::mission::flight::{MissionRun, fly_mission, hovering_at};
use crate::model::Vehicle;
use crate::sim::{Monitor, Outcome, SimulationError};
use crate::trajectory::min_snap::{MAX_DEGREE, check_problem};
use crate::trajectory::{MinSnapFile, MinSnapProblem, PiecewiseTrajectory, min_snap};
use crate::world::{Hoop, HoopRecord, HoopWatch};

/// One `[[hoop]]`: which waypoint of the trajectory is its centre, and its shape.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HoopSpec {
    /// How the tables name it.
    pub name: String,
    /// The trajectory's waypoint (from 1) at the hoop's centre.
    pub waypoint: usize,
    /// The direction a flight goes through it (normalised when used).
    pub normal: [f64; 3],
    /// The rim circle's radius, centre to the middle of the tube [m].
    pub radius: f64,
    /// The rim tube's radius [m].
    pub tube: f64,
}

/// `examples/data/hoops.toml`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct HoopsProblem {
    /// What the flight is, for the summary.
    pub title: String,
    /// The minimum-snap problem (waypoints, knots, corridors), relative to this file's folder.
    pub trajectory: PathBuf,
    /// The degree it is solved at (instead of the file's).
    pub degree: usize,
    /// The acceptance tests' file whose `[gains]` and `[attitude]` the flights use, relative to
    /// this file's folder.
    pub gains: PathBuf,
    /// The vehicle's radius for contact with a rim [m].
    pub vehicle_radius: f64,
    /// The hoops, in the order they are flown through.
    pub hoop: Vec<HoopSpec>,
    /// Horizon, controller period, integrator and log steps (data file key `loop`).
    #[serde(rename = "loop")]
    pub flight: LoopSpec,
}

/// A problem with its hoops placed, its gains, and the solved trajectory.
#[derive(Debug, Clone)]
pub struct LoadedHoops {
    /// The data file's content.
    pub problem: HoopsProblem,
    /// The hoops, each at its waypoint's position.
    pub hoops: Vec<Hoop>,
    /// When the plan is at each hoop's centre [s].
    pub hoop_times: Vec<f64>,
    /// The gains' file.
    pub gains: AcceptanceProblem,
    /// The minimum-snap problem at the problem's degree.
    pub snap: MinSnapProblem,
    /// Its solution.
    pub trajectory: PiecewiseTrajectory,
}

/// The most hoops a file may have.
const MAX_HOOPS: usize = 20;

impl HoopsProblem {
    /// Reads and checks the file, its trajectory's and its gains' files, and solves the
    /// trajectory at the file's degree.
    pub fn load(path: impl AsRef<Path>) -> Result<LoadedHoops, DataError> {
        let file = DataFile::read(path.as_ref())?;
        let problem: Self = file.parse()?;
        problem.flight.check(&file)?;
        positive(&file, "vehicle_radius", problem.vehicle_radius)?;
        count(&file, "hoop", problem.hoop.len(), 1..=MAX_HOOPS, "[[hoop]] tables")?;
        check_names(&file, "hoop", problem.hoop.iter().map(|h| h.name.as_str()))?;
        let snap_file = file.load_named("trajectory", &problem.trajectory, MinSnapFile::load)?;
        count(&file, "degree", problem.degree, 1..=MAX_DEGREE, "(the polynomial degree)")?;
        let snap = MinSnapProblem { degree: problem.degree, ..snap_file.problem.clone() };
        // min_snap checks again, but its error would point at the trajectory file's own degree
        // line; the degree here is this file's.
        check_problem(&snap)
            .map_err(|e| file.error("degree", format!("{e} (at degree {})", problem.degree)))?;
        let mut hoops = Vec::new();
        let mut hoop_times = Vec::new();
        for (i, h) in problem.hoop.iter().enumerate() {
            let field = |name: &str| format!("hoop[{i}].{name}");
            let position = snap
                .waypoints
                .get(h.waypoint.wrapping_sub(1))
                .and_then(|w| Some((w.time, w.fixed.first().copied().flatten()?)));
            let Some((time, centre)) = position else {
                return Err(file.error(
                    &field("waypoint"),
                    format!(
                        "expected the number (1 to {}) of a waypoint of {} that pins a position, found {}",
                        snap.waypoints.len(),
                        problem.trajectory.display(),
                        h.waypoint
                    ),
                ));
            };
            coordinates(&file, &field("normal"), &[h.normal])?;
            if Vector3::from(h.normal).norm() < 1e-6 {
                return Err(file.error(
                    &field("normal"),
                    "expected the direction a flight goes through the hoop, found a zero vector",
                ));
            }
            positive(&file, &field("radius"), h.radius)?;
            positive(&file, &field("tube"), h.tube)?;
            if h.tube >= h.radius {
                return Err(file.error(
                    &field("tube"),
                    format!(
                        "expected a tube thinner than the rim's radius {} m, found {} m",
                        h.radius, h.tube
                    ),
                ));
            }
            hoops.push(Hoop {
                name: h.name.clone(),
                centre,
                normal: h.normal,
                radius: h.radius,
                tube: h.tube,
            });
            hoop_times.push(time);
        }
        let (trajectory, _) = min_snap(&snap).map_err(|e| {
            let at = snap_file.locate(&e);
            file.error("degree", format!("the trajectory has no solution at degree {}: {at}", problem.degree))
        })?;
        let what = format!("the trajectory of {}", problem.trajectory.display());
        problem.flight.check_plan_fits(&file, &what, &trajectory.knots)?;
        let gains = file.load_named("gains", &problem.gains, AcceptanceProblem::load)?;
        Ok(LoadedHoops { problem, hoops, hoop_times, gains, snap, trajectory })
    }
}

/// One flight and what the watch saw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoopFlight {
    /// How the tables name it.
    pub name: String,
    /// Whether the trajectory's velocity and acceleration were fed forward.
    pub feed_forward: bool,
    /// One record per hoop.
    pub hoops: Vec<HoopRecord>,
    /// The first contact with a rim: the hoop's index, when [s], where [m].
    pub contact: Option<(usize, f64, [f64; 3])>,
    /// The largest distance from the trajectory's point at the same time [m], and when [s]
    /// (the logged reference is that point).
    pub largest_error: (f64, f64),
    /// The flight.
    pub flight: MissionRun,
}

/// The planned trajectory and both flights.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoopsStudy {
    /// The problem as read.
    pub problem: HoopsProblem,
    /// The vehicle's name.
    pub vehicle: String,
    /// The hoops, each at its waypoint's position.
    pub hoops: Vec<Hoop>,
    /// When the plan is at each hoop's centre [s].
    pub hoop_times: Vec<f64>,
    /// The minimum-snap problem flown (waypoints, corridors, degree).
    pub snap: MinSnapProblem,
    /// The trajectory.
    pub trajectory: PiecewiseTrajectory,
    /// What a watch sees of the trajectory itself, sampled every millisecond.
    pub planned: Vec<HoopRecord>,
    /// The position-reference flight, then the feed-forward one.
    pub flights: Vec<HoopFlight>,
}

/// The watch run over the trajectory's own points, every millisecond. The plan is at rest at
/// each hoop's centre, within its rounding of the plane for milliseconds: the watch's resolution.
fn planned_records(hoops: &[Hoop], vehicle_radius: f64, trajectory: &PiecewiseTrajectory) -> Vec<HoopRecord> {
    let mut watch = HoopWatch::with_resolution(hoops, vehicle_radius, trajectory.rounding());
    let (t0, t1) = trajectory.duration();
    for ms in (t0 * 1000.0).ceil() as i64..=(t1 * 1000.0).floor() as i64 {
        let t = ms as f64 / 1000.0;
        let mut x = SVector::<f64, 12>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&Vector3::from(trajectory.point(0, t)));
        // A planned path through a rim is reported by its smallest gap: there is no run to stop.
        let _ = watch.check(t, &x);
    }
    watch.records
}

// ANCHOR: hoops_flight
/// Exercise 7.3: the trajectory through the hoops of `mission`, flown on `vehicle` with the
/// §7.2 gains, with the position as the reference and with feed-forward.
pub fn hoops_flight(vehicle: &Vehicle, mission: &LoadedHoops) -> Result<HoopsStudy, SimulationError> {
    let p = &mission.problem;
    let trajectory = &mission.trajectory;
    let cascade = ReportCascade::new(vehicle, &mission.gains.gains, &mission.gains.attitude);
    let reference = |t: f64| {
        let (t0, t1) = trajectory.duration();
        let [x, y, z] = trajectory.point(0, t.clamp(t0, t1));
        SVector::<f64, 4>::new(x, y, z, 0.0)
    };
    let start = hovering_at(trajectory.point(0, trajectory.duration().0));
    let mut flights = Vec::new();
    for feed_forward in [false, true] {
        let mut watch = HoopWatch::new(&mission.hoops, p.vehicle_radius);
        let mut extra: [&mut dyn Monitor<12>; 1] = [&mut watch];
        let settings = p.flight.settings();
        let flight = if feed_forward {
            fly_mission(
                vehicle,
                &mut cascade.tracker(vehicle, trajectory),
                None,
                &reference,
                start,
                settings,
                &mut extra,
            )?
        } else {
            fly_mission(
                vehicle,
                &mut cascade.controller(vehicle),
                None,
                &reference,
                start,
                settings,
                &mut extra,
            )?
        };
        let name = if feed_forward {
            "with feed-forward: the trajectory's velocity and acceleration added"
        } else {
            "as the report flew it: the trajectory's position as the reference"
        };
        flights.push(HoopFlight {
            name: name.to_string(),
            feed_forward,
            hoops: watch.records,
            contact: watch.contact,
            largest_error: flight.largest_error_at(),
            flight,
        });
    }
    Ok(HoopsStudy {
        problem: p.clone(),
        vehicle: vehicle.name.clone(),
        hoops: mission.hoops.clone(),
        hoop_times: mission.hoop_times.clone(),
        snap: mission.snap.clone(),
        trajectory: trajectory.clone(),
        planned: planned_records(&mission.hoops, p.vehicle_radius, trajectory),
        flights,
    })
}
// ANCHOR_END: hoops_flight

fn point(p: &[f64; 3]) -> String {
    format!("({}, {}, {})", fixed(p[0], 3), fixed(p[1], 3), fixed(p[2], 3))
}

/// One hoop's line: through or not, where, and the smallest gap to its rim.
fn hoop_line(
    f: &mut fmt::Formatter<'_>,
    hoop: &Hoop,
    record: &HoopRecord,
    vehicle_radius: f64,
) -> fmt::Result {
    let mut through = match record.passed(hoop, vehicle_radius) {
        Some(c) => format!("through at t = {} s, {} m from the centre", fixed(c.time, 3), fixed(c.radial, 3)),
        None => "not through".to_string(),
    };
    if record.crossings.len() > 1 {
        through += &format!(" (its plane crossed {} times)", record.crossings.len());
    }
    let gap = match record.smallest {
        Some((gap, t, _)) => format!("smallest rim gap {} m at t = {} s", fixed(gap, 3), fixed(t, 3)),
        None => "not watched".to_string(),
    };
    writeln!(f, "   {}: {through}; {gap}", hoop.name)
}

impl fmt::Display for HoopsStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.problem;
        let snap = &self.snap;
        writeln!(f, "{}", p.title)?;
        writeln!(
            f,
            "vehicle: {}, radius {} m; gains: {} (report §7.2)",
            self.vehicle,
            fixed(p.vehicle_radius, 3),
            p.gains.display()
        )?;
        writeln!(
            f,
            "controller every {} s, RK4 step {} s, {} s per flight",
            fixed(p.flight.control_period, 3),
            fixed(p.flight.integrator_step, 3),
            fixed(p.flight.horizon, 1)
        )?;
        let (t0, t1) = self.trajectory.duration();
        writeln!(
            f,
            "trajectory: {} at degree {}: {} waypoints, {} corridors, t = {} to {} s",
            p.trajectory.display(),
            snap.degree,
            snap.waypoints.len(),
            snap.corridors.len(),
            fixed(t0, 2),
            fixed(t1, 2)
        )?;
        writeln!(f)?;
        writeln!(f, "hoops (flown through along the normal; rim radius to the tube's middle):")?;
        for ((h, spec), t) in self.hoops.iter().zip(&p.hoop).zip(&self.hoop_times) {
            let n = h.unit_normal();
            writeln!(
                f,
                "   {}: waypoint {} (t = {} s), centre {} m, normal {}, rim {} m, tube {} m",
                h.name,
                spec.waypoint,
                fixed(*t, 2),
                point(&h.centre),
                point(&[n.x, n.y, n.z]),
                fixed(h.radius, 3),
                fixed(h.tube, 3)
            )?;
        }
        writeln!(f)?;
        writeln!(f, "planned trajectory (every 1 ms):")?;
        for (hoop, record) in self.hoops.iter().zip(&self.planned) {
            hoop_line(f, hoop, record, p.vehicle_radius)?;
        }
        for (i, flight) in self.flights.iter().enumerate() {
            writeln!(f)?;
            writeln!(f, "{}. {}", i + 1, flight.name)?;
            for (hoop, record) in self.hoops.iter().zip(&flight.hoops) {
                hoop_line(f, hoop, record, p.vehicle_radius)?;
            }
            let through = self
                .hoops
                .iter()
                .zip(&flight.hoops)
                .filter(|(h, r)| r.passed(h, p.vehicle_radius).is_some())
                .count();
            writeln!(f, "   hoops flown through: {through} of {}", self.hoops.len())?;
            writeln!(
                f,
                "   largest distance from the trajectory: {} m at t = {} s",
                fixed(flight.largest_error.0, 3),
                fixed(flight.largest_error.1, 2)
            )?;
            match flight.contact {
                None => writeln!(f, "   contact with a rim: none")?,
                Some((h, t, at)) => writeln!(
                    f,
                    "   contact with a rim: {} at t = {} s at {} m: the flight ends there",
                    self.hoops[h].name,
                    fixed(t, 3),
                    point(&at)
                )?,
            }
            if let Outcome::Stopped { t, reason } = &flight.flight.run.outcome {
                writeln!(f, "   run: stopped after {} s: {reason}", fixed(*t, 2))?;
            }
        }
        Ok(())
    }
}
