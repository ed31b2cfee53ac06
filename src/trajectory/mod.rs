//! Trajectories (book chapter "Trajectories", report Part V).
//!
//! - [`polynomial`]: a polynomial in time that meets position and derivative conditions at both
//!   ends of an interval (report §5.1: the rest-to-rest quintic).

pub mod polynomial;

pub use polynomial::{
    BoundaryValueSolution, EndState, Polynomial, PolynomialProblem, TrajectoryError,
    boundary_value_polynomial, constraint_matrix,
};
