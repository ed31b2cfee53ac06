//! The distance from a point to a route of straight legs: how far a flight strays from the
//! waypoint route it flies (the Simulation chapter's routes, the Hardware chapter's onboard
//! comparison).

use nalgebra::Vector3;

/// The distance from a point to a route of straight legs.
///
/// **Task** `distance_to_route` (`scripts/task.sh start distance_to_route`). `p` [m] is where
/// the aircraft is, `points` [m] the route's corners in the order flown. Return the distance [m]
/// from `p` to the nearest point of the polyline through them: on each leg a → b the nearest
/// point is a + s (b − a) with s = (p − a) · (b − a) / |b − a|², held to 0 ≤ s ≤ 1 (past an
/// end of the leg the end itself is nearest); the answer is the smallest over the legs. A leg of
/// length 0 (a corner given twice) is its point, never a division by 0; one point is the
/// distance to it; no points is `f64::INFINITY` (no route, nothing near). Checked by
/// `tests/tasks/hardware.rs`, the onboard comparison's largest deviation from the route, and every
/// "largest tracking error (from the route)" of the Simulation chapter's waypoint routes.
pub fn distance_to_route(p: &Vector3<f64>, points: &[[f64; 3]]) -> f64 {
    let leg = |a: Vector3<f64>, b: Vector3<f64>| {
        let d = b - a;
        let s =
            if d.norm_squared() > 0.0 { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
        (p - (a + s * d)).norm()
    };
    let v = |q: &[f64; 3]| Vector3::from(*q);
    match points {
        [] => f64::INFINITY,
        [only] => (p - v(only)).norm(),
        _ => points.windows(2).map(|w| leg(v(&w[0]), v(&w[1]))).fold(f64::INFINITY, f64::min),
    }
}
