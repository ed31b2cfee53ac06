//! The waypoints-and-corridors file an instructor edits (`examples/data/min_snap*.toml`), in the
//! report's own layout: `corridors.times`, `corridors.x_lower` … `corridors.z_upper`, one value
//! per corridor. Every mistake, and a corridor the solver cannot meet, is reported as
//! `file:line: field: …` pointing at the field to change.

use std::path::Path;

use serde::Deserialize;

use super::min_snap::{
    AXES, Corridor, MAX_CORRIDORS, MAX_DEGREE, MAX_DURATION, MAX_SEGMENTS, MinSnapError, MinSnapProblem,
    PiecewiseTrajectory, SolveInfo, Waypoint, check_problem, min_snap,
};
use crate::data::{DataError, DataFile, count};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct WaypointEntry {
    time: f64,
    position: Option<[f64; 3]>,
    velocity: Option<[f64; 3]>,
    acceleration: Option<[f64; 3]>,
    jerk: Option<[f64; 3]>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CorridorTable {
    times: Vec<f64>,
    x_lower: Vec<f64>,
    x_upper: Vec<f64>,
    y_lower: Vec<f64>,
    y_upper: Vec<f64>,
    z_lower: Vec<f64>,
    z_upper: Vec<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileLayout {
    title: String,
    degree: usize,
    minimise: usize,
    continuity: usize,
    knots: Vec<f64>,
    #[serde(default)]
    waypoint: Vec<WaypointEntry>,
    corridors: Option<CorridorTable>,
}

/// A loaded problem with its file, so that solve-time errors can point at a line too.
#[derive(Debug, Clone)]
pub struct MinSnapFile {
    /// The problem's title, as the answer prints it.
    pub title: String,
    /// The problem, checked.
    pub problem: MinSnapProblem,
    file: DataFile,
}

impl MinSnapFile {
    /// Reads and checks a waypoints-and-corridors file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, DataError> {
        let file = DataFile::read(path)?;
        let layout: FileLayout = file.parse()?;
        let mut corridors = Vec::new();
        if let Some(c) = &layout.corridors {
            let columns = [
                ("x_lower", &c.x_lower),
                ("x_upper", &c.x_upper),
                ("y_lower", &c.y_lower),
                ("y_upper", &c.y_upper),
                ("z_lower", &c.z_lower),
                ("z_upper", &c.z_upper),
            ];
            for (name, values) in columns {
                if values.len() != c.times.len() {
                    return Err(file.error(
                        &format!("corridors.{name}"),
                        format!(
                            "expected {} values (one per entry of corridors.times), found {}",
                            c.times.len(),
                            values.len()
                        ),
                    ));
                }
            }
            for (i, &time) in c.times.iter().enumerate() {
                let lower = [c.x_lower[i], c.y_lower[i], c.z_lower[i]];
                let upper = [c.x_upper[i], c.y_upper[i], c.z_upper[i]];
                corridors.push(Corridor { time, lower, upper });
            }
        }
        // Issue 30, class 6: a waypoint with only a time, or a second one at a time already
        // given, was taken silently.
        for (i, w) in layout.waypoint.iter().enumerate() {
            if [w.position, w.velocity, w.acceleration, w.jerk].iter().all(Option::is_none) {
                return Err(file.error(
                    &format!("waypoint[{i}]"),
                    "expected at least one of position, velocity, acceleration, jerk: a waypoint with only a time pins nothing",
                ));
            }
            if let Some(j) = layout.waypoint[..i].iter().position(|earlier| earlier.time == w.time) {
                return Err(file.error(
                    &format!("waypoint[{i}].time"),
                    format!(
                        "expected one waypoint per time, found t = {} s again (waypoint {} has it): merge the two",
                        crate::data::shown(w.time),
                        j + 1
                    ),
                ));
            }
        }
        let waypoints = layout
            .waypoint
            .iter()
            .map(|w| Waypoint { time: w.time, fixed: vec![w.position, w.velocity, w.acceleration, w.jerk] })
            .collect();
        let problem = MinSnapProblem {
            degree: layout.degree,
            minimise: layout.minimise,
            continuity: layout.continuity,
            knots: layout.knots,
            waypoints,
            corridors,
        };
        count(&file, "degree", problem.degree, 1..=MAX_DEGREE, "(the polynomial degree)")?;
        // Issue 30, class 5: minimise = 0 went to the solver, which failed and blamed `degree`.
        count(
            &file,
            "minimise",
            problem.minimise,
            1..=MAX_DEGREE,
            "(the derivative whose squared length is integrated: 1 velocity, 2 acceleration, 3 jerk, 4 snap; \
             0 would weigh the position itself, so the answer would depend on where the origin is)",
        )?;
        // minimise and continuity are bounded by the degree (check_problem: DegreeTooLow).
        count(&file, "knots", problem.knots.len(), 2..=MAX_SEGMENTS + 1, "knots")?;
        count(&file, "corridors.times", problem.corridors.len(), 0..=MAX_CORRIDORS, "corridors")?;
        let loaded = Self { title: layout.title, problem, file };
        check_problem(&loaded.problem).map_err(|e| loaded.locate(&e))?;
        let knots = &loaded.problem.knots;
        let span = knots[knots.len() - 1] - knots[0];
        if span > MAX_DURATION {
            return Err(loaded.file.error(
                "knots",
                format!(
                    "expected a plan of at most {MAX_DURATION} s from the first knot to the last, found {} s \
                     (the answer's scans and figures sample the whole plan every millisecond)",
                    crate::data::shown(span)
                ),
            ));
        }
        Ok(loaded)
    }

    /// The field of the file an error is about, with a message saying what was expected.
    pub fn locate(&self, e: &MinSnapError) -> DataError {
        let (field, message) = match e {
            MinSnapError::TooFewKnots(_) => {
                ("knots".to_string(), format!("expected at least two times; {e}"))
            }
            MinSnapError::KnotsNotIncreasing { .. } => {
                ("knots".into(), format!("expected increasing times; {e}"))
            }
            MinSnapError::NotFinite(_) => ("knots".into(), format!("expected finite numbers; {e}")),
            MinSnapError::DegreeTooLow { .. } => ("degree".into(), format!("expected a higher degree; {e}")),
            MinSnapError::DegreeTooHigh { .. } => ("degree".into(), format!("expected a lower degree; {e}")),
            MinSnapError::CorridorTimesNotIncreasing { .. } => {
                ("corridors.times".into(), format!("expected increasing times; {e}"))
            }
            MinSnapError::CorridorOutsideTime { .. } => {
                ("corridors.times".into(), format!("expected a time between the first and last knot; {e}"))
            }
            MinSnapError::EmptyBox { axis, .. } => {
                (format!("corridors.{axis}_lower"), format!("expected {axis}_lower ≤ {axis}_upper; {e}"))
            }
            MinSnapError::WaypointNotAtKnot { waypoint, .. } => {
                (format!("waypoint[{}].time", waypoint - 1), format!("expected one of the knots; {e}"))
            }
            MinSnapError::InfeasibleCorridor { .. } => (
                "corridors.times".into(),
                format!(
                    "expected corridors the trajectory can meet; {e} (widen or move its box, or change its time)"
                ),
            ),
            MinSnapError::InfeasibleWaypoints { .. } => (
                "waypoint".into(),
                format!("expected waypoint values that do not contradict each other; {e}"),
            ),
            MinSnapError::Solver(_) => (
                "degree".into(),
                format!(
                    "expected a problem the solver can finish; {e} (a badly conditioned problem: \
                 try a lower degree, or knots that make the segments closer in length)"
                ),
            ),
        };
        self.file.error(&field, message)
    }

    /// Solves the problem; a corridor the solver cannot meet comes back at its line.
    pub fn solve(&self) -> Result<(PiecewiseTrajectory, SolveInfo), DataError> {
        min_snap(&self.problem).map_err(|e| self.locate(&e))
    }
}

/// `x`, `y`, `z` for axis 0, 1, 2.
pub fn axis_name(axis: usize) -> &'static str {
    AXES[axis]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 30, class 6: a waypoint with only a time, and a second waypoint at a time already
    /// given, were taken silently; each is refused at its line.
    #[test]
    fn a_waypoint_that_pins_nothing_or_repeats_a_time_is_refused() {
        let good = std::fs::read_to_string(crate::data::bundled_data("min_snap.toml")).unwrap();
        let second = "time = 2.99\nvelocity = [0.0, 0.0, 0.0]\nacceleration = [0.0, 0.0, 0.0]\n";
        assert!(good.contains(second), "the bundled second waypoint");
        let line = |text: &str, prefix: &str| text.lines().position(|l| l.starts_with(prefix)).unwrap() + 1;
        let dir = crate::data::Scratch::new("waypoints-pin-nothing");
        let path = dir.join("plan.toml");
        let only_time = good.replace(second, "time = 2.99\n");
        std::fs::write(&path, &only_time).unwrap();
        let e = MinSnapFile::load(&path).err().expect("refused");
        assert_eq!(
            (e.field.as_deref(), e.line),
            (Some("waypoint[1]"), Some(line(&only_time, "time = 2.99") - 1)),
            "{e}"
        );
        assert!(e.message.contains("pins nothing"), "{e}");
        let again = good.replace(second, &second.replace("time = 2.99", "time = 0.0"));
        std::fs::write(&path, &again).unwrap();
        let e = MinSnapFile::load(&path).err().expect("refused");
        assert_eq!(e.field.as_deref(), Some("waypoint[1].time"), "{e}");
        assert!(e.message.contains("found t = 0 s again (waypoint 1 has it)"), "{e}");
    }
}
