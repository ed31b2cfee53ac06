//! Hoops (report §7.3): a ring of radius R about a centre, in the plane through it normal to n,
//! its rim a tube of radius r. The vehicle is a sphere; its clearance to the rim is the distance
//! from its centre to the rim's circle less r and its own radius:
//!
//! ```text
//! d = (p − c) · n          (along the normal)      ρ = |(p − c) − d n|  (in the hoop's plane)
//! gap = √((ρ − R)² + d²) − r − vehicle radius
//! ```
//!
//! A flight goes through a hoop when it crosses the hoop's plane (d changes sign) with ρ < R,
//! in the direction of n.

use nalgebra::{SVector, Vector3};
use serde::Serialize;

use crate::sim::{Monitor, StopReason};

/// One hoop, placed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Hoop {
    /// How the tables name it.
    pub name: String,
    /// The ring's centre [m].
    pub centre: [f64; 3],
    /// The direction a flight goes through it (normalised when used).
    pub normal: [f64; 3],
    /// The rim circle's radius, centre to the middle of the tube [m].
    pub radius: f64,
    /// The rim tube's radius [m].
    pub tube: f64,
}

/// Where a point is with respect to a hoop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HoopClearance {
    /// The sphere's gap to the rim [m]; below 0 it touches it.
    pub gap: f64,
    /// d: the signed distance from the hoop's plane along its normal [m].
    pub along: f64,
    /// ρ: the distance from the hoop's axis [m].
    pub radial: f64,
}

impl Hoop {
    /// The unit normal.
    pub fn unit_normal(&self) -> Vector3<f64> {
        Vector3::from(self.normal).normalize()
    }

    /// The clearance of a sphere of `vehicle_radius` centred at `p`.
    ///
    /// **Task** `hoop_gap` (`scripts/task.sh start hoop_gap`). `p` [m] is the aircraft's centre
    /// and `vehicle_radius` [m] its size (a sphere to the propeller tips); the hoop is `self`:
    /// its `centre` [m], its `normal` (any length: use [`Hoop::unit_normal`]), its rim circle's
    /// `radius` R [m] and the rim tube's radius `tube` r [m]. Return a [`HoopClearance`]:
    /// `along`, the signed distance d [m] from the hoop's plane (positive on the side the normal
    /// points to), `radial`, the distance ρ [m] from the hoop's axis, and `gap`, the distance
    /// from the sphere to the rim, √((ρ − R)² + d²) − r − vehicle_radius [m]: below 0 the
    /// aircraft touches the rim. Checked by `tests/tasks/hardware.rs` and the hoops answer,
    /// whose watch measures every hoop through it at every control instant.
    pub fn clearance(&self, p: &Vector3<f64>, vehicle_radius: f64) -> HoopClearance {
        let n = self.unit_normal();
        let offset = p - Vector3::from(self.centre);
        let along = offset.dot(&n);
        let radial = (offset - along * n).norm();
        let gap = ((radial - self.radius).powi(2) + along * along).sqrt() - self.tube - vehicle_radius;
        HoopClearance { gap, along, radial }
    }
}

impl Hoop {
    /// The crossing of the hoop's plane between two control instants, if there is one.
    ///
    /// **Task** `plane_crossing` (`scripts/task.sh start plane_crossing`). `before` and `after`
    /// are the aircraft's (d, ρ) at two successive control instants, as [`Hoop::clearance`] gives
    /// them: d [m] the signed distance from the hoop's plane (positive on the side the normal
    /// points to), ρ [m] the distance from the hoop's axis; `t` [s] is the time of the second
    /// instant. The aircraft crossed the plane when d changed side between the two: below 0
    /// before and not below 0 after, or the other way round (d = 0 counts as the positive side).
    /// Take the path between the instants as straight: it meets the plane at the share s = d₀ /
    /// (d₀ − d₁) of the way, where ρ = ρ₀ + s (ρ₁ − ρ₀). Return `Some(Crossing { time: t, radial:
    /// that ρ, forward: whether d went from below 0 to not below 0 })` when it crossed within the
    /// rim circle, ρ below the hoop's `radius` R; `None` when d kept its side or it crossed at
    /// ρ ≥ R (outside the hoop: no crossing of it). No errors. Checked by
    /// `tests/tasks/hardware.rs` and the hoops answer, whose verdict "through" or "not through"
    /// each hoop is read from these crossings.
    pub fn plane_crossing(&self, before: (f64, f64), after: (f64, f64), t: f64) -> Option<Crossing> {
        let ((d0, rho0), (d1, rho1)) = (before, after);
        if (d0 < 0.0) == (d1 < 0.0) {
            return None;
        }
        // ρ where the straight line between the two instants meets the plane.
        let s = d0 / (d0 - d1);
        let radial = rho0 + s * (rho1 - rho0);
        (radial < self.radius).then_some(Crossing { time: t, radial, forward: d0 < 0.0 })
    }
}

/// A crossing of a hoop's plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Crossing {
    /// When [s] (the control instant just after the crossing).
    pub time: f64,
    /// ρ at the crossing, interpolated between the instants either side [m].
    pub radial: f64,
    /// Whether it crossed in the hoop's direction (d from − to +).
    pub forward: bool,
}

/// What a watch saw of one hoop.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct HoopRecord {
    /// The smallest gap to the rim [m], when [s] and the vehicle's position then [m].
    pub smallest: Option<(f64, f64, [f64; 3])>,
    /// Every crossing of the hoop's plane within its radius, in time order.
    pub crossings: Vec<Crossing>,
}

impl HoopRecord {
    /// The first crossing through the hoop's opening (ρ < R − r − vehicle radius) in its direction.
    pub fn passed(&self, hoop: &Hoop, vehicle_radius: f64) -> Option<&Crossing> {
        self.crossings.iter().find(|c| c.forward && c.radial < hoop.radius - hoop.tube - vehicle_radius)
    }
}

/// Watches every hoop at every control instant: the smallest gap to each rim, the crossings of
/// each hoop's plane; the first contact with a rim ends the run (a crash, as the report's
/// fourth hoop).
#[derive(Debug, Clone)]
pub struct HoopWatch<'a> {
    /// The hoops watched.
    pub hoops: &'a [Hoop],
    /// The vehicle's radius [m].
    pub vehicle_radius: f64,
    /// One record per hoop, in the hoops' order.
    pub records: Vec<HoopRecord>,
    /// The first contact: the hoop's index, when [s] and where [m].
    pub contact: Option<(usize, f64, [f64; 3])>,
    /// How close to a hoop's plane a point is taken to lie on it [m] (0: exactly on it only as
    /// the side d ≥ 0). A planned trajectory at rest at a hoop's centre sits within its own
    /// rounding of the plane for milliseconds (d grows like (t − t_k)³), where the sign of d is
    /// noise: [`HoopWatch::with_resolution`].
    pub resolution: f64,
    /// Each hoop's (d, ρ) at the last instant off its plane, to find the next crossing.
    last: Vec<Option<(f64, f64)>>,
    /// Each hoop's instant on its plane nearest to it since `last`: (|d|, when [s]).
    on_plane: Vec<Option<(f64, f64)>>,
}

impl<'a> HoopWatch<'a> {
    /// A watch that has seen nothing yet.
    pub fn new(hoops: &'a [Hoop], vehicle_radius: f64) -> Self {
        Self {
            hoops,
            vehicle_radius,
            records: vec![HoopRecord::default(); hoops.len()],
            contact: None,
            resolution: 0.0,
            last: vec![None; hoops.len()],
            on_plane: vec![None; hoops.len()],
        }
    }

    /// A watch for which a point less than `resolution` [m] from a hoop's plane lies on it: such
    /// instants are on neither side, a crossing is a change of side from the last instant off
    /// the plane to the next, and it is dated at the instant between them nearest to the plane
    /// (for a plan at rest at a hoop's centre: that centre's knot). With 0, every instant has a
    /// side, as in [`HoopWatch::new`].
    pub fn with_resolution(hoops: &'a [Hoop], vehicle_radius: f64, resolution: f64) -> Self {
        Self { resolution, ..Self::new(hoops, vehicle_radius) }
    }
}

impl Monitor<12> for HoopWatch<'_> {
    fn check(&mut self, t: f64, x: &SVector<f64, 12>) -> Option<StopReason> {
        let position = [x[0], x[1], x[2]];
        let p = Vector3::from(position);
        let mut touched = None;
        for (i, (hoop, record)) in self.hoops.iter().zip(self.records.iter_mut()).enumerate() {
            let c = hoop.clearance(&p, self.vehicle_radius);
            if record.smallest.is_none_or(|(gap, _, _)| c.gap < gap) {
                record.smallest = Some((c.gap, t, position));
            }
            if c.along.abs() < self.resolution {
                if self.on_plane[i].is_none_or(|(d, _)| c.along.abs() < d) {
                    self.on_plane[i] = Some((c.along.abs(), t));
                }
            } else {
                let when = self.on_plane[i].take().map_or(t, |(_, when)| when);
                if let Some(last) = self.last[i]
                    && let Some(crossing) = hoop.plane_crossing(last, (c.along, c.radial), when)
                {
                    record.crossings.push(crossing);
                }
                self.last[i] = Some((c.along, c.radial));
            }
            if c.gap < 0.0 && touched.is_none() {
                touched = Some(i);
            }
        }
        // Every hoop is recorded at this instant before a touch stops the run.
        let i = touched.filter(|_| self.contact.is_none())?;
        self.contact = Some((i, t, position));
        Some(StopReason::Contact { obstacle: format!("the rim of {}", self.hoops[i].name), position })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hoop() -> Hoop {
        Hoop { name: "h".into(), centre: [1.0, 2.0, 1.5], normal: [0.0, 2.0, 0.0], radius: 0.3, tube: 0.02 }
    }

    #[test]
    fn clearance_at_the_centre_and_beside_the_rim() {
        let h = hoop();
        let centre = h.clearance(&Vector3::new(1.0, 2.0, 1.5), 0.05);
        assert!((centre.gap - (0.3 - 0.02 - 0.05)).abs() < 1e-12, "gap at the centre: {}", centre.gap);
        // 0.1 m in front of the rim's top, in the hoop's direction: √(0² + 0.1²) − r − radius.
        let front = h.clearance(&Vector3::new(1.0, 2.1, 1.8), 0.05);
        assert!((front.gap - (0.1 - 0.02 - 0.05)).abs() < 1e-12, "gap in front of the rim: {}", front.gap);
        assert!((front.along - 0.1).abs() < 1e-12 && (front.radial - 0.3).abs() < 1e-12);
    }

    #[test]
    fn a_straight_pass_is_one_forward_crossing_and_the_rim_stops_the_run() {
        let hoops = [hoop()];
        let mut watch = HoopWatch::new(&hoops, 0.05);
        let mut state = SVector::<f64, 12>::zeros();
        for (k, y) in [1.5, 1.9, 2.1, 2.5].iter().enumerate() {
            state[0] = 1.1;
            state[1] = *y;
            state[2] = 1.5;
            assert!(watch.check(k as f64, &state).is_none());
        }
        let c = watch.records[0].crossings.as_slice();
        assert_eq!(c.len(), 1, "one crossing: {c:?}");
        assert!(c[0].forward && (c[0].radial - 0.1).abs() < 1e-12 && c[0].time == 2.0);
        assert!(watch.records[0].passed(&hoops[0], 0.05).is_some());
        state[0] = 1.0;
        state[1] = 2.5;
        state[2] = 1.8;
        // 0.5 m behind the rim: no contact; on it: the run stops, naming the hoop.
        assert!(watch.check(4.0, &state).is_none());
        state[1] = 2.0;
        let stop = watch.check(5.0, &state);
        assert!(
            matches!(stop, Some(StopReason::Contact { ref obstacle, .. }) if obstacle == "the rim of h"),
            "{stop:?}"
        );
    }
    #[test]
    fn sign_noise_within_the_resolution_is_no_crossing() {
        let hoops = [hoop()];
        // d (the plane is y = 2, normal +y): a plan coming to rest on the plane at t = 3, with
        // rounding noise of ±1e-8 m about it, then leaving forward.
        let d = [-1e-3, -1e-6, 2e-8, -3e-8, 1e-15, -2e-8, 1e-6, 1e-3];
        let run = |resolution: f64| {
            let mut watch = HoopWatch::with_resolution(&hoops, 0.05, resolution);
            let mut state = SVector::<f64, 12>::zeros();
            for (k, d) in d.iter().enumerate() {
                state[0] = 1.1;
                state[1] = 2.0 + d;
                state[2] = 1.5;
                assert!(watch.check(k as f64 - 1.0, &state).is_none());
            }
            watch.records[0].crossings.clone()
        };
        // Every sign change counts without a resolution: 5 crossings, 3 of them forward.
        assert_eq!(run(0.0).len(), 5, "{:?}", run(0.0));
        // With it, one forward crossing, dated at the instant nearest to the plane (t = 3).
        let one = run(1e-7);
        assert_eq!(one.len(), 1, "{one:?}");
        assert!(one[0].forward && one[0].time == 3.0 && (one[0].radial - 0.1).abs() < 1e-12, "{one:?}");
    }
}
