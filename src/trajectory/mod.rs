//! Trajectories (book chapter "Trajectories", report Part V, and the minimum-snap generator of
//! §6.4 and §7.3).
//!
//! - [`polynomial`]: a polynomial in time that meets position and derivative conditions at both
//!   ends of an interval (report §5.1: the rest-to-rest quintic).
//! - [`bspline`]: Cox–de Boor basis functions, B-spline curves and their derivatives (§5.2).
//! - [`flatness`]: the attitude, thrust and Z-X-Y angles from acceleration and yaw (§5.3).
//! - [`min_snap`]: piecewise polynomials through waypoints and timed corridors, minimising the
//!   integral of a squared derivative, as a QP (§6.4, §7.3); [`corridors`] reads its data file,
//!   [`min_snap_basis`] is the well-conditioned basis it is solved in, [`min_snap_report`]
//!   checks a solution densely and compares degrees.

pub mod bspline;
pub mod corridors;
pub mod flatness;
pub mod min_snap;
pub mod min_snap_basis;
pub mod min_snap_report;
pub mod polynomial;

pub use bspline::{
    BSpline, BSplineError, BSplineExample, basis, basis_derivative, bspline_example, recursion_tree,
};
pub use corridors::MinSnapFile;
pub use flatness::{FlatAttitude, FlatProblem, FlatnessError, flat_attitude};
pub use min_snap::{
    Corridor, MAX_DEGREE, MinSnapError, MinSnapProblem, PiecewiseTrajectory, Waypoint, cost_matrix, min_snap,
};
pub use min_snap_report::{DegreeStudy, MinSnapReport, degree_study, hessian_condition, min_snap_report};
pub use polynomial::{
    BoundaryValueSolution, EndState, Polynomial, PolynomialProblem, TrajectoryError,
    boundary_value_polynomial, constraint_matrix,
};
