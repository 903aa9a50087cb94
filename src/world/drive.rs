//! How the robot moves (issue #36): a differential drive (the default), a car-like
//! (Ackermann) drive, or an omnidirectional base; the `[robot]` table's `drive` and the keys
//! each drive takes.
//!
//! A car's pose is that of the middle of its **fixed axle** (the rear axle when the front
//! wheels steer, the front axle of a forklift steering at the rear): that point moves along
//! the heading, on arcs no tighter than the minimum turning radius, as Nav2's Smac planners
//! and Hybrid-A* assume. A footprint is given in that frame.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::named::named_enum;

named_enum! {
    /// Which axle of a car steers.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum SteerAxle {
        /// The front wheels steer (a car, a tugger); the pose is the rear axle's middle.
        Front = "front",
        /// The rear wheels steer (a forklift); the pose is the front axle's middle.
        Rear = "rear",
    }
}

named_enum! {
    /// The drive's kind, as `drive = "..."` names it.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "lowercase")]
    pub enum DriveKind {
        /// Two driven wheels on one axle: turns in place (`wheel_base`, `max_wheel_speed`,
        /// `max_wheel_accel`).
        Diff = "diff",
        /// Car-like: steered wheels, a minimum turning radius, no turn in place
        /// (`axle_distance`, `max_steer_deg` or `min_turning_radius`, `steer_rate_deg`,
        /// `max_speed`, `max_accel`, `reverse`, `steer_axle`).
        Ackermann = "ackermann",
        /// Omnidirectional (mecanum): moves sideways and turns at once (`max_speed`,
        /// `max_lateral_speed`, `max_turn_rate_deg`, `max_accel`).
        Omni = "omni",
    }
}

/// A car-like drive's geometry and limits. Lengths in world units, angles in degrees as the
/// file gives them; left-out speeds take the robot's scale `s` (see
/// [`crate::sim::robot::scale`]): 4 s per second, 4 s per second².
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarSpec {
    /// Front to rear axle (not the differential drive's `wheel_base`, which is the track).
    pub axle_distance: f64,
    /// Largest steering angle, degrees (< 90).
    pub max_steer_deg: f64,
    /// How fast the wheels steer, degrees per second; `None`: at once.
    pub steer_rate_deg: Option<f64>,
    /// Top speed, forward and (with `reverse`) backward; `None`: 4 s per second.
    pub max_speed: Option<f64>,
    /// Top acceleration; `None`: 4 s per second².
    pub max_accel: Option<f64>,
    /// Whether the car may drive backwards (plans then may hold reversals).
    pub reverse: bool,
    /// Which axle steers.
    pub steer_axle: SteerAxle,
}

impl CarSpec {
    /// A front-steered car of `axle_distance` that turns no tighter than `min_turning_radius`,
    /// forward only, speeds at their defaults.
    pub fn with_radius(axle_distance: f64, min_turning_radius: f64) -> CarSpec {
        CarSpec {
            axle_distance,
            max_steer_deg: (axle_distance / min_turning_radius).atan().to_degrees(),
            steer_rate_deg: None,
            max_speed: None,
            max_accel: None,
            reverse: false,
            steer_axle: SteerAxle::Front,
        }
    }

    /// The radius of the tightest turn of the fixed axle's middle: axle_distance /
    /// tan(max_steer).
    pub fn min_turning_radius(&self) -> f64 {
        self.axle_distance / self.max_steer_deg.to_radians().tan()
    }

    /// The checks of the file's keys, for a car built in code.
    pub fn check(&self) -> Result<()> {
        let pos = |v: f64| v > 0.0 && v.is_finite();
        if !pos(self.axle_distance) {
            return Err(Error::input(format!(
                "robot.axle_distance: must be a finite number > 0, got {}",
                self.axle_distance
            )));
        }
        if !(self.max_steer_deg > 0.0 && self.max_steer_deg < 90.0) {
            return Err(Error::input(format!(
                "robot.max_steer_deg: must be in (0, 90) degrees, got {}",
                self.max_steer_deg
            )));
        }
        for (v, key) in [
            (self.steer_rate_deg, "robot.steer_rate_deg"),
            (self.max_speed, "robot.max_speed"),
            (self.max_accel, "robot.max_accel"),
        ] {
            if let Some(x) = v
                && !pos(x)
            {
                return Err(Error::input(format!(
                    "{key}: must be a finite number > 0, got {x}"
                )));
            }
        }
        Ok(())
    }
}

/// An omnidirectional base's limits; left out, 4 s per second (sideways too), a turn rate
/// of 4 s / s radians per second (capped at 180 degrees per second), 4 s per second².
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct OmniSpec {
    /// Top speed forward and backward.
    pub max_speed: Option<f64>,
    /// Top speed sideways.
    pub max_lateral_speed: Option<f64>,
    /// Top turn rate, degrees per second.
    pub max_turn_rate_deg: Option<f64>,
    /// Top acceleration along each axis.
    pub max_accel: Option<f64>,
}

impl OmniSpec {
    /// The checks of the file's keys, for a base built in code.
    pub fn check(&self) -> Result<()> {
        for (v, key) in [
            (self.max_speed, "robot.max_speed"),
            (self.max_lateral_speed, "robot.max_lateral_speed"),
            (self.max_turn_rate_deg, "robot.max_turn_rate_deg"),
            (self.max_accel, "robot.max_accel"),
        ] {
            if let Some(x) = v
                && !(x > 0.0 && x.is_finite())
            {
                return Err(Error::input(format!(
                    "{key}: must be a finite number > 0, got {x}"
                )));
            }
        }
        Ok(())
    }
}

/// The robot's drive: `[robot] drive = "diff" | "ackermann" | "omni"` and its keys.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum DriveSpec {
    /// The differential drive; its keys are the `[robot]` table's `wheel_base`,
    /// `max_wheel_speed` and `max_wheel_accel`.
    #[default]
    Diff,
    /// A car-like drive.
    Ackermann(CarSpec),
    /// An omnidirectional base.
    Omni(OmniSpec),
}

impl DriveSpec {
    /// The kind, as the file names it.
    pub fn kind(&self) -> DriveKind {
        match self {
            DriveSpec::Diff => DriveKind::Diff,
            DriveSpec::Ackermann(_) => DriveKind::Ackermann,
            DriveSpec::Omni(_) => DriveKind::Omni,
        }
    }

    /// The car, for a car-like drive.
    pub fn car(&self) -> Option<&CarSpec> {
        match self {
            DriveSpec::Ackermann(c) => Some(c),
            _ => None,
        }
    }

    /// Whether the robot can turn on the spot (a differential or omnidirectional drive).
    pub fn turns_in_place(&self) -> bool {
        !matches!(self, DriveSpec::Ackermann(_))
    }

    /// The checks of the file's keys, for a drive built in code.
    pub fn check(&self) -> Result<()> {
        match self {
            DriveSpec::Diff => Ok(()),
            DriveSpec::Ackermann(c) => c.check(),
            DriveSpec::Omni(o) => o.check(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_turning_radius_follows_from_the_steering_angle_and_back() {
        let car = CarSpec::with_radius(1.2, 3.0);
        assert!((car.min_turning_radius() - 3.0).abs() < 1e-12);
        let c = CarSpec {
            max_steer_deg: 45.0,
            ..car
        };
        assert!((c.min_turning_radius() - 1.2).abs() < 1e-12);
        assert!(c.check().is_ok());
        let bad = CarSpec {
            max_steer_deg: 90.0,
            ..c
        };
        assert!(
            bad.check()
                .unwrap_err()
                .to_string()
                .contains("max_steer_deg")
        );
    }
}
