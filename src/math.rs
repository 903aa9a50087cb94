//! The one math type of the project: rapier's glam vectors and poses (f64).

pub use rapier2d::math::{Pose as Pose2, Real, Vector as Vec2};
