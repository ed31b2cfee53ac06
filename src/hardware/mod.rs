//! The Hardware chapter (report Part VII): from the simulator to a real Crazyflie. The
//! thrust-to-PWM fits, the motion-capture calibration, the setpoints the aircraft takes, and the
//! acceptance tests that judge a flight log, and the flight through four hoops (§7.3). The radio itself is behind the `crazyflie` feature,
//! in `examples/crazyflie.rs`.

pub mod acceptance;
pub mod cascade;
pub mod firmware;
pub mod flight_plan;
pub mod hoops;
pub mod log;
pub mod mocap;
pub mod onboard;
pub mod pilot;
pub mod setpoint;
pub mod stats;
pub mod thrust_map;
pub mod thrust_pwm;
pub mod wire;

pub use acceptance::{AcceptanceProblem, AcceptanceStudy, acceptance_tests, judge_hover, judge_step};
pub use cascade::{ReportCascade, ReportGains};
pub use flight_plan::{FlightPlan, FlightPlanProblem};
pub use hoops::{HoopsProblem, HoopsStudy, LoadedHoops, hoops_flight};
pub use mocap::{MocapProblem, MocapStudy, mocap_calibration};
pub use onboard::{OnboardStudy, onboard_vs_cascade};
pub use pilot::{DryRun, Pilot, TimedSetpoint, dry_run};
pub use setpoint::{AttitudeCommand, CrazyflieSetpoint, SetpointLimits, THRUST_MAX, to_setpoint};
pub use stats::{FitError, LeastSquares, least_squares};
pub use thrust_map::{FirmwareMap, LinearMapping, PWM_FULL};
pub use thrust_pwm::{ThrustPwmProblem, ThrustPwmStudy, thrust_pwm};
