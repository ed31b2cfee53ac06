//! The world the simulation chapter flies in: a grid maze of the path-planning chapter laid out
//! in metres, its walls as boxes, the vehicle as a sphere, the clearance between them and what
//! happens at contact (a crash that ends the run, or the report's spring-damper wall).
//!
//! - [`walls`]: the grid-to-metre map, wall boxes (cells, the maze's outer frame, the ground),
//!   the distance from a point to the nearest one, and the reading of a mission file's world.
//! - [`contact`]: a monitor that keeps the smallest clearance and ends a run at contact, and
//!   the spring-damper wall as a force added to the vehicle's dynamics.
//! - [`hoops`]: the Hardware chapter's hoops (§7.3): the clearance to a ring's rim, and a
//!   monitor that records each hoop's smallest gap and the flight's passes through it.
//! - [`route`]: the distance from a point to a route of straight legs.

pub mod contact;
pub mod hoops;
pub mod route;
pub mod walls;

pub use contact::{ClearanceWatch, Contact, SpringDamperWalls, WallModel};
pub use hoops::{Crossing, Hoop, HoopClearance, HoopRecord, HoopWatch};
pub use route::distance_to_route;
pub(crate) use walls::load_world;
pub use walls::{Clearance, GridMap, Wall, Walls};
