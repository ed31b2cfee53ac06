//! # uas: the library behind the UAS workbook
//!
//! One module per chapter of the book, plus a few small shared parts.
//! Every exercise of the course report has a function here that computes its answer; the
//! examples in `examples/` print those answers and draw the figures, the tests in `tests/` pin
//! them, and the book includes the pinned output.
//!
//! Conventions (stated once, here and on the book's Conventions page):
//! - SI units; angles in radians in code, degrees only where a person reads them.
//! - World frame z up (ENU); body z along the thrust.
//! - Quaternions scalar first `[w, x, y, z]`, Hamilton product.
//! - Euler sequences named by their axis order (ZXZ, ZYX, ZXY), intrinsic, body → world.

#![warn(missing_docs)]

pub mod cli;
pub mod control;
pub mod data;
pub mod fixed;
pub mod plot;
pub mod progress;
pub mod rng;

pub mod hardware;
pub mod model;
pub mod rotation;
pub mod search;
pub mod sim;
pub mod trajectory;
pub mod world;
pub mod mission;
