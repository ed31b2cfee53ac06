//! The nasty-input harness's table of readers (tests/nasty_input.rs runs it): every data
//! reader, the bundled file it is tried on, and the entry point whose printed answer must stay
//! finite. A new chapter adds its readers here.

use std::path::Path;

use uas::cli::bundled_data;
use uas::data::DataError;

use super::CASES;

pub type Reader = fn(&Path) -> Result<Result<String, String>, DataError>;

/// Every data reader, with the bundled file it is tried on and the entry point whose printed
/// answer must stay finite. `Ok(Err(_))` is a refusal by the entry point (fine: no panic, no NaN).
pub fn readers() -> Vec<(&'static str, &'static str, Reader, u32)> {
    use uas::mission::{
        AggressiveProblem, CascadeSpec, CascadeStepProblem, MazeFlightProblem, aggressive_maze,
        cascade_steps, maze_flight,
    };
    use uas::model::{HoverStudy, OpenLoopSpec, OpenLoopStudy, TermsProblem, Vehicle, model_terms};
    use uas::rotation::exercises::*;
    use uas::search::{Algorithm, Graph, Grid, check_heuristic, compare_planners, endpoints, trace};
    use uas::trajectory::bspline::BSplineFile;
    use uas::trajectory::{FlatProblem, MinSnapFile, PolynomialProblem, bspline_example, min_snap_report};

    fn shown<T: std::fmt::Display, E: std::fmt::Display>(r: Result<T, E>) -> Result<String, String> {
        r.map(|t| t.to_string()).map_err(|e| e.to_string())
    }
    fn vehicle() -> Vehicle {
        Vehicle::load(bundled_data("vehicle.toml")).unwrap()
    }
    fn maze_vehicle() -> Vehicle {
        Vehicle::load(bundled_data("maze-vehicle.toml")).unwrap()
    }
    /// Both maze readers' entry point: the planners compared between the maze's endpoints.
    fn maze_answer(p: &Path) -> Result<Result<String, String>, DataError> {
        let g = Grid::load(p)?;
        Ok(endpoints(&g, None, None)
            .map_err(|e| e.to_string())
            .and_then(|(s, t)| shown(compare_planners(&g, s, t))))
    }
    vec![
        (
            "vehicle",
            "vehicle.toml",
            |p| {
                let v = Vehicle::load(p)?;
                let problem = TermsProblem::load(bundled_data("model_terms.toml")).unwrap();
                Ok(Ok(model_terms(&v, &problem).to_string()))
            },
            CASES,
        ),
        ("airframe", "crazyflie.toml", |p| Ok(shown(uas::model::fly_airframes(&[Vehicle::load(p)?]))), 8),
        (
            "open loop",
            "open_loop.toml",
            |p| {
                let spec = OpenLoopSpec::load(p)?;
                Ok(shown(OpenLoopStudy::run(&vehicle(), &spec)))
            },
            8,
        ),
        (
            "hover linear",
            "open_loop.toml",
            |p| {
                let spec = OpenLoopSpec::load_for(p, &vehicle())?;
                Ok(shown(HoverStudy::run(&vehicle(), &spec)))
            },
            8,
        ),
        (
            "model terms",
            "model_terms.toml",
            |p| Ok(Ok(model_terms(&vehicle(), &TermsProblem::load(p)?).to_string())),
            CASES,
        ),
        (
            "attitude step",
            "attitude_step.toml",
            |p| {
                Ok(shown(uas::control::attitude_steps(
                    &vehicle(),
                    &uas::control::AttitudeStepProblem::load(p)?,
                )))
            },
            8,
        ),
        (
            "position step",
            "position_step.toml",
            |p| {
                Ok(shown(uas::control::position_steps(
                    &vehicle(),
                    &uas::control::PositionStepProblem::load(p)?,
                )))
            },
            8,
        ),
        (
            "ziegler nichols",
            "ziegler_nichols.toml",
            |p| {
                Ok(shown(uas::control::ziegler_nichols_tuning(
                    &vehicle(),
                    &uas::control::TuningProblem::load(p)?,
                )))
            },
            8,
        ),
        ("quintic", "quintic.toml", |p| Ok(shown(PolynomialProblem::load(p)?.solve())), CASES),
        ("flat attitude", "flat_attitude.toml", |p| Ok(Ok(FlatProblem::load(p)?.solve().to_string())), CASES),
        ("min snap", "min_snap.toml", |p| Ok(shown(min_snap_report(&MinSnapFile::load(p)?))), 16),
        (
            "bspline",
            "bspline.toml",
            |p| {
                let (data, example, _) = BSplineFile::load(p)?;
                Ok(shown(bspline_example(
                    example.degree,
                    example.knots,
                    example.control_points,
                    data.samples,
                )))
            },
            CASES,
        ),
        (
            "course graph",
            "course-graph.toml",
            |p| {
                let g = Graph::load(p)?;
                let mut out: String = Algorithm::ALL.iter().map(|&a| trace(&g, a).to_string()).collect();
                out += &check_heuristic(&g).to_string();
                Ok(Ok(out))
            },
            CASES,
        ),
        ("maze", "maze-route.txt", maze_answer, CASES),
        ("maze 3d", "maze-3d.txt", maze_answer, CASES),
        ("zxz", "zxz_matrix.toml", |p| Ok(shown(ZxzProblem::load(p)?.solve())), CASES),
        ("vector pair", "vector_to_vector.toml", |p| Ok(shown(VectorPairProblem::load(p)?.solve())), CASES),
        ("compose", "quaternion_compose.toml", |p| Ok(shown(ComposeProblem::load(p)?.solve())), CASES),
        ("euler rates", "euler_rates.toml", |p| Ok(shown(EulerRatesProblem::load(p)?.solve())), CASES),
        (
            "euler quaternion",
            "euler_quaternion.toml",
            |p| Ok(shown(EulerQuaternionProblem::load(p)?.solve())),
            CASES,
        ),
        ("gimbal", "gimbal_lock.toml", |p| Ok(shown(GimbalProblem::load(p)?.solve())), CASES),
        (
            "maze flight",
            "maze_flight.toml",
            |p| {
                Ok(shown(maze_flight(
                    &maze_vehicle(),
                    &CascadeSpec::bundled().unwrap(),
                    &MazeFlightProblem::load(p)?,
                )))
            },
            8,
        ),
        (
            "maze flight 3d",
            "maze_flight_3d.toml",
            |p| {
                Ok(shown(maze_flight(
                    &maze_vehicle(),
                    &CascadeSpec::bundled().unwrap(),
                    &MazeFlightProblem::load(p)?,
                )))
            },
            8,
        ),
        (
            "cascade gains",
            "maze-cascade.toml",
            |p| {
                Ok(shown(maze_flight(
                    &maze_vehicle(),
                    &CascadeSpec::load(p)?,
                    &MazeFlightProblem::load(bundled_data("maze_flight.toml")).unwrap(),
                )))
            },
            8,
        ),
        (
            "aggressive maze",
            "aggressive_maze.toml",
            |p| {
                Ok(shown(aggressive_maze(
                    &maze_vehicle(),
                    &CascadeSpec::bundled().unwrap(),
                    &AggressiveProblem::load(p)?,
                )))
            },
            8,
        ),
        (
            "aggressive corridors",
            "aggressive_maze_corridors.toml",
            |p| Ok(shown(min_snap_report(&MinSnapFile::load(p)?))),
            16,
        ),
        (
            "cascade steps",
            "cascade_steps.toml",
            |p| {
                Ok(shown(cascade_steps(
                    &maze_vehicle(),
                    &CascadeSpec::bundled().unwrap(),
                    &CascadeStepProblem::load(p)?,
                )))
            },
            8,
        ),
        (
            "thrust pwm",
            "thrust_pwm.toml",
            |p| {
                let (problem, samples) = uas::hardware::ThrustPwmProblem::load(p)?;
                Ok(shown(uas::hardware::thrust_pwm(&problem, &samples)))
            },
            CASES,
        ),
        (
            "mocap calibration",
            "mocap_calibration.toml",
            |p| {
                let (problem, pairs, maze) = uas::hardware::MocapProblem::load(p)?;
                Ok(shown(uas::hardware::mocap_calibration(&problem, &pairs, &maze)))
            },
            CASES,
        ),
        (
            "acceptance",
            "acceptance.toml",
            |p| {
                let v = Vehicle::load(bundled_data("crazyflie-with-markers.toml")).unwrap();
                Ok(shown(uas::hardware::acceptance_tests(&v, &uas::hardware::AcceptanceProblem::load(p)?)))
            },
            8,
        ),
        (
            "hoops",
            "hoops.toml",
            |p| {
                let v = Vehicle::load(bundled_data("crazyflie-with-markers.toml")).unwrap();
                Ok(shown(uas::hardware::hoops_flight(&v, &uas::hardware::HoopsProblem::load(p)?)))
            },
            8,
        ),
        (
            "flight plan",
            "flight_plan.toml",
            |p| {
                use uas::hardware::{FlightPlan, FlightPlanProblem};
                let problem = FlightPlanProblem::load(p)?;
                let (mocap, pairs, maze) = uas::hardware::MocapProblem::bundled().unwrap();
                let route = uas::hardware::mocap_calibration(&mocap, &pairs, &maze).unwrap().route;
                let v = Vehicle::load(bundled_data("crazyflie-with-markers.toml")).unwrap();
                let gains = uas::hardware::AcceptanceProblem::load(bundled_data("acceptance.toml")).unwrap();
                let (thrust, _) = uas::hardware::ThrustPwmProblem::bundled().unwrap();
                Ok(FlightPlan::from_route(&route, 3.0, &problem).map_err(|e| e.to_string()).and_then(
                    |plan| {
                        let run = uas::hardware::dry_run(&v, &gains, thrust.firmware, &plan, 50.0)
                            .map_err(|e| e.to_string())?;
                        let last = run.setpoints.last().map(|s| s.position[2]).unwrap_or_default();
                        Ok(format!(
                            "{} setpoints, touchdown at t = {:.3} s, z = {last:.3} m",
                            run.setpoints.len(),
                            run.touchdown
                        ))
                    },
                ))
            },
            8,
        ),
        (
            "firmware in the loop",
            "crazyflie_firmware.toml",
            |p| {
                use uas::hardware::firmware::{FirmwareGains, firmware_in_the_loop, flight::Tamper};
                use uas::hardware::{FlightPlan, FlightPlanProblem};
                let firmware = FirmwareGains::load(p)?;
                let (mocap, pairs, maze) = uas::hardware::MocapProblem::bundled().unwrap();
                let route = uas::hardware::mocap_calibration(&mocap, &pairs, &maze).unwrap().route;
                let plan =
                    FlightPlan::from_route(&route, 3.0, &FlightPlanProblem::bundled().unwrap()).unwrap();
                let v = Vehicle::load(bundled_data("crazyflie-with-markers.toml")).unwrap();
                let gains = uas::hardware::AcceptanceProblem::load(bundled_data("acceptance.toml")).unwrap();
                let (thrust, _) = uas::hardware::ThrustPwmProblem::bundled().unwrap();
                Ok(shown(firmware_in_the_loop(
                    &v,
                    &gains,
                    thrust.firmware,
                    &firmware,
                    &plan,
                    50.0,
                    Tamper::NONE,
                )))
            },
            8,
        ),
    ]
}
