//! One mission flight: the cascade on the vehicle's nonlinear model, in a maze (or open space),
//! with the clearance watched at every control instant.

use nalgebra::Vector3;
use serde::Serialize;

use crate::control::flight::POSITION_BOUND;
use crate::model::{EulerModel, EulerState, Vehicle};
use crate::sim::{Bounds, ClosedLoopRun, Controller, LoopSettings, Monitor, Reference, SimulationError, run_closed_loop};
use crate::world::{ClearanceWatch, Contact, SpringDamperWalls, WallModel, Walls};

/// A flight and what the watch saw.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionRun {
    /// The closed-loop run (states, rotor speeds, references, errors).
    pub run: ClosedLoopRun,
    /// The smallest clearance [m], when [s] and where [m]; `None` in open space.
    pub smallest_clearance: Option<(f64, f64, [f64; 3])>,
    /// The first contact with a wall, if any.
    pub contact: Option<Contact>,
    /// Which wall model the run used; `None` in open space.
    pub wall_model: Option<WallModel>,
}

impl MissionRun {
    /// The distance between the vehicle and the logged reference at every logged instant:
    /// (t [s], |reference − position| [m]), from the log's `error x/y/z` channels.
    pub fn error_distances(&self) -> Vec<(f64, f64)> {
        let log = &self.run.log;
        let e: Vec<Vec<f64>> = ["error x", "error y", "error z"].iter().map(|c| log.channel(c).unwrap_or_default()).collect();
        (0..log.len()).map(|i| (log.times[i], Vector3::new(e[0][i], e[1][i], e[2][i]).norm())).collect()
    }

    /// The largest distance between the vehicle and the logged reference [m], and when [s]
    /// (the first of equal largest).
    pub fn largest_error_at(&self) -> (f64, f64) {
        self.error_distances().into_iter().fold((0.0, 0.0), |best, (t, e)| if e > best.0 { (e, t) } else { best })
    }

    /// The largest distance between the vehicle and the logged reference [m].
    pub fn largest_error(&self) -> f64 {
        self.largest_error_at().0
    }
}

fn bounds() -> Vec<Bounds> {
    ["x", "y", "z"].iter().enumerate().map(|(i, c)| Bounds { channel: c.to_string(), index: i, min: -POSITION_BOUND, max: POSITION_BOUND }).collect()
}

// ANCHOR: fly_mission
/// Flies `controller` (a [`CascadeSpec::controller`](super::CascadeSpec::controller), a
/// [`Tracker`](super::tracking::Tracker)) on the nonlinear model of `vehicle` from
/// `x0` after `reference`, among `walls` (with their model) or in open space; `extra` monitors
/// (a route's progress) run first.
pub fn fly_mission<C: Controller<12, 4, 4>, R: Reference<4>>(
    vehicle: &Vehicle,
    controller: &mut C,
    world: Option<(&Walls, WallModel)>,
    reference: &R,
    x0: EulerState,
    settings: LoopSettings,
    extra: &mut [&mut dyn Monitor<12>],
) -> Result<MissionRun, SimulationError> {
    let mut bounds = bounds();
    let model = EulerModel { vehicle };
    let mut monitors: Vec<&mut dyn Monitor<12>> = Vec::new();
    for m in extra.iter_mut() {
        monitors.push(&mut **m);
    }
    for b in bounds.iter_mut() {
        monitors.push(b);
    }
    let Some((walls, wall_model)) = world else {
        let run = run_closed_loop(&model, controller, reference, x0, settings, &mut monitors)?;
        return Ok(MissionRun { run, smallest_clearance: None, contact: None, wall_model: None });
    };
    let mut watch = ClearanceWatch::new(walls, wall_model);
    monitors.push(&mut watch);
    let run = match wall_model {
        WallModel::Crash => run_closed_loop(&model, controller, reference, x0, settings, &mut monitors)?,
        WallModel::SpringDamper { stiffness } => {
            let walled = SpringDamperWalls { model, walls, stiffness };
            run_closed_loop(&walled, controller, reference, x0, settings, &mut monitors)?
        }
    };
    drop(monitors);
    Ok(MissionRun { run, smallest_clearance: watch.smallest, contact: watch.contact, wall_model: Some(wall_model) })
}
// ANCHOR_END: fly_mission

/// Hover at `position`: the state a mission starts from.
pub fn hovering_at(position: [f64; 3]) -> EulerState {
    let mut x = EulerState::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&Vector3::from(position));
    x
}
