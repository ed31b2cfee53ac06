//! The Control chapter (report Part III): a PID, the attitude + altitude controller, the
//! cascaded position loop, step-response metrics and the automated Ziegler–Nichols search, all
//! flown on the course quadrotor through the sim core's closed-loop runner.

pub mod attitude;
pub mod attitude_step;
pub mod flight;
pub mod inner_loop;
pub mod metrics;
pub mod metrics_table;
pub mod pid;
pub mod poles;
pub mod position;
pub mod position_step;
pub mod slow_tail;
pub mod spec;
pub mod transfer;
pub mod tuning;
pub mod ziegler_nichols;

pub use attitude::{AttitudeController, AttitudeSettings};
pub use attitude_step::{AttitudeStepProblem, AttitudeStepStudy, attitude_steps};
pub use flight::{ModelKind, fly};
pub use metrics::{MetricsError, StepMetrics, step_metrics};
pub use pid::{DerivativeOf, Pid, PidGains, PidSettings};
pub use poles::{ContinuousLoop, Poles, closed_loop_poles};
pub use position::{HeadingRotation, PositionController};
pub use position_step::{PositionStepProblem, PositionStepStudy, position_steps};
pub use spec::{LoopSpec, PidSpec};
pub use tuning::{TuningProblem, TuningStudy, ziegler_nichols_tuning};
pub use ziegler_nichols::{UltimateGain, classic_rule, report_rule, ultimate_gain};
