//! A route of waypoints, followed the way the report's maze driver does: the reference is the
//! current waypoint, and it moves on to the next once the vehicle is within a tolerance of it.
//!
//! The reference and the progress share one [`Route`]: a [`RouteProgress`] monitor, checked at
//! every control instant before the reference is read, advances it; a [`RouteReference`] reads
//! it. So the log's reference is the waypoint the controller was given at that instant.

use std::cell::Cell;

use nalgebra::{SVector, Vector3};
use serde::Serialize;

use crate::sim::{Monitor, Reference, StopReason};

/// The most waypoints a route read from a data file may have.
pub const MAX_WAYPOINTS: usize = 1000;

/// A tolerance [m] for passing or reaching the points of a route (`points` in order) must be
/// below half its shortest leg of non-zero length: a larger one lets the switch pass a waypoint
/// before the vehicle gets there, and an arrival be judged at the start (issue 30, class 3: with a
/// tolerance of 100 m every flight "arrived" at t = 0, one of them before it crashed).
pub fn check_tolerance(
    file: &crate::data::DataFile,
    field: &str,
    tolerance: f64,
    points: &[[f64; 3]],
) -> Result<(), crate::data::DataError> {
    let shortest = points
        .windows(2)
        .map(|w| (Vector3::from(w[1]) - Vector3::from(w[0])).norm())
        .filter(|&d| d > 0.0)
        .fold(f64::INFINITY, f64::min);
    if shortest.is_finite() && tolerance >= shortest / 2.0 {
        return Err(file.error(
            field,
            format!(
                "expected a tolerance below half the route's shortest leg ({} m), found {} m: a larger one passes \
                 a point before the vehicle reaches it",
                crate::data::shown(shortest / 2.0),
                crate::data::shown(tolerance)
            ),
        ));
    }
    Ok(())
}

/// Waypoints [m] in order, a tolerance, and how far the vehicle has come.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Route {
    /// The waypoints [m], the first where the vehicle starts.
    pub waypoints: Vec<[f64; 3]>,
    /// The vehicle moves on when its centre is within this of the current waypoint [m].
    pub tolerance: f64,
    /// The index of the current waypoint.
    #[serde(skip)]
    current: Cell<usize>,
    /// When each waypoint was reached [s] (the first at 0).
    #[serde(skip)]
    reached: std::cell::RefCell<Vec<f64>>,
}

impl Route {
    /// A route from its waypoints; the vehicle is taken to be at the first.
    pub fn new(waypoints: Vec<[f64; 3]>, tolerance: f64) -> Self {
        Self { waypoints, tolerance, current: Cell::new(1), reached: std::cell::RefCell::new(vec![0.0]) }
    }

    /// The waypoint the vehicle is heading for.
    pub fn target(&self) -> [f64; 3] {
        self.waypoints[self.current.get().min(self.waypoints.len() - 1)]
    }

    /// When each waypoint was reached so far [s].
    pub fn reached(&self) -> Vec<f64> {
        self.reached.borrow().clone()
    }

    /// When the last waypoint was reached [s], if it was.
    pub fn arrival(&self) -> Option<f64> {
        let reached = self.reached.borrow();
        (reached.len() == self.waypoints.len()).then(|| reached[reached.len() - 1])
    }

    /// The distance from `p` to the route's polyline [m]: how far off the route it is.
    pub fn deviation(&self, p: &Vector3<f64>) -> f64 {
        crate::world::distance_to_route(p, &self.waypoints)
    }
}

/// Reads the current waypoint as the reference (x*, y*, z*, ψ* = 0).
pub struct RouteReference<'a>(pub &'a Route);

impl Reference<4> for RouteReference<'_> {
    fn at(&self, _t: f64) -> SVector<f64, 4> {
        let w = self.0.target();
        SVector::<f64, 4>::new(w[0], w[1], w[2], 0.0)
    }
}

/// The index of the waypoint to head for after this control instant.
///
/// **Task** `waypoint_switch` (`scripts/task.sh start waypoint_switch`). The vehicle's centre
/// is at `position` [m] (world frame) and heads for `waypoints[current]`. Return `current + 1`
/// (move on) when its distance to that waypoint, the Euclidean norm of the difference in all
/// three axes [m], is at most `tolerance` [m]; else `current` (keep it). When `current` is
/// `waypoints.len()` or more the route is done: return `current` unchanged, without reading a
/// waypoint. It moves on by one at most per instant, even if the next waypoint is also within
/// the tolerance. No errors: every input is finite. The route's monitor calls it at every
/// control instant, and when it moves on records the time: so your switch decides when each
/// waypoint of §6.1 is reached, the arrival and every reference the controller is given.
/// Checked by `tests/tasks/simulation.rs` and the pinned answers of §6.1.
pub fn next_waypoint(current: usize, waypoints: &[[f64; 3]], tolerance: f64, position: [f64; 3]) -> usize {
    if current < waypoints.len() {
        let distance = (Vector3::from(position) - Vector3::from(waypoints[current])).norm();
        if distance <= tolerance {
            return current + 1;
        }
    }
    current
}

/// Moves the route on when the vehicle is within the tolerance of its current waypoint.
pub struct RouteProgress<'a>(pub &'a Route);

impl Monitor<12> for RouteProgress<'_> {
    fn check(&mut self, t: f64, x: &SVector<f64, 12>) -> Option<StopReason> {
        let route = self.0;
        let i = route.current.get();
        let next = next_waypoint(i, &route.waypoints, route.tolerance, [x[0], x[1], x[2]]);
        if next != i {
            route.reached.borrow_mut().push(t);
            route.current.set(next);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_route_moves_on_within_the_tolerance_and_records_when() {
        let route = Route::new(vec![[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0]], 0.1);
        let mut progress = RouteProgress(&route);
        let mut x = SVector::<f64, 12>::zeros();
        x[2] = 1.0;
        x[0] = 0.85;
        progress.check(1.0, &x);
        assert_eq!(route.target(), [1.0, 0.0, 1.0], "0.15 m away: not yet");
        x[0] = 0.95;
        progress.check(2.0, &x);
        assert_eq!(route.target(), [1.0, 1.0, 1.0]);
        assert_eq!((route.reached(), route.arrival()), (vec![0.0, 2.0], None));
        x[1] = 1.0;
        x[0] = 1.0;
        progress.check(3.0, &x);
        assert_eq!(route.arrival(), Some(3.0));
        assert_eq!(
            RouteReference(&route).at(9.0),
            SVector::<f64, 4>::new(1.0, 1.0, 1.0, 0.0),
            "the last one is held"
        );
    }

    #[test]
    fn the_deviation_is_the_distance_to_the_nearest_segment() {
        let route = Route::new(vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, 0.0]], 0.1);
        assert_eq!(route.deviation(&Vector3::new(1.0, 0.5, 0.0)), 0.5);
        assert_eq!(route.deviation(&Vector3::new(2.5, 1.0, 0.0)), 0.5);
        assert_eq!(route.deviation(&Vector3::new(3.0, -1.0, 0.0)), 2.0_f64.sqrt(), "past the corner");
    }
}
