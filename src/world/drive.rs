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
/// [`super::RobotSpec::scale`]): 4 s per second, 4 s per second².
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

/// The `[robot]` keys of the drives, as values: the world file's table and the settings'
/// `[robot]` section (config files, flags, sweep keys) both give the robot's drive through
/// [`DriveKeys::apply`], so the two cannot read them differently.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DriveKeys {
    /// `drive`.
    pub drive: Option<DriveKind>,
    /// `axle_distance`.
    pub axle_distance: Option<f64>,
    /// `max_steer_deg`.
    pub max_steer_deg: Option<f64>,
    /// `min_turning_radius`.
    pub min_turning_radius: Option<f64>,
    /// `steer_rate_deg`.
    pub steer_rate_deg: Option<f64>,
    /// `max_speed`.
    pub max_speed: Option<f64>,
    /// `max_accel`.
    pub max_accel: Option<f64>,
    /// `reverse`.
    pub reverse: Option<bool>,
    /// `steer_axle`.
    pub steer_axle: Option<SteerAxle>,
    /// `max_lateral_speed`.
    pub max_lateral_speed: Option<f64>,
    /// `max_turn_rate_deg`.
    pub max_turn_rate_deg: Option<f64>,
    /// `start_heading_deg` (any drive).
    pub start_heading_deg: Option<f64>,
    /// `goal_heading_deg` (any drive).
    pub goal_heading_deg: Option<f64>,
}

/// A drive key that cannot be applied: the key (without `robot.`) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveKeyError {
    /// The key at fault.
    pub key: &'static str,
    /// What is wrong.
    pub what: String,
}

/// A settings' drive key error as the command line says it: the key and its flag.
pub fn drive_key_error(e: &DriveKeyError) -> crate::error::Error {
    crate::error::Error::input(format!(
        "robot.{} (--{}): {}",
        e.key,
        e.key.replace('_', "-"),
        e.what
    ))
}

impl DriveKeys {
    /// The keys given, by name, in the order a table lists them.
    fn given(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        let f = |on: bool, k: &'static str, out: &mut Vec<&'static str>| {
            if on {
                out.push(k);
            }
        };
        f(self.axle_distance.is_some(), "axle_distance", &mut out);
        f(self.max_steer_deg.is_some(), "max_steer_deg", &mut out);
        f(
            self.min_turning_radius.is_some(),
            "min_turning_radius",
            &mut out,
        );
        f(self.steer_rate_deg.is_some(), "steer_rate_deg", &mut out);
        f(self.reverse.is_some(), "reverse", &mut out);
        f(self.steer_axle.is_some(), "steer_axle", &mut out);
        f(self.max_speed.is_some(), "max_speed", &mut out);
        f(self.max_accel.is_some(), "max_accel", &mut out);
        f(
            self.max_lateral_speed.is_some(),
            "max_lateral_speed",
            &mut out,
        );
        f(
            self.max_turn_rate_deg.is_some(),
            "max_turn_rate_deg",
            &mut out,
        );
        out
    }

    /// Whether no key is given.
    pub fn is_empty(&self) -> bool {
        self.drive.is_none()
            && self.given().is_empty()
            && self.start_heading_deg.is_none()
            && self.goal_heading_deg.is_none()
    }

    /// `robot` with these keys over its own: the headings (finite), then its drive
    /// ([`DriveKeys::apply`], the robot's scale the disc inside it or its radius).
    pub fn apply_to(&self, robot: &mut super::RobotSpec) -> std::result::Result<(), DriveKeyError> {
        for (v, key) in [
            (self.start_heading_deg, "start_heading_deg"),
            (self.goal_heading_deg, "goal_heading_deg"),
        ] {
            if let Some(x) = v
                && !x.is_finite()
            {
                return Err(DriveKeyError {
                    key,
                    what: format!("must be finite, got {x}"),
                });
            }
        }
        robot.start_heading_deg = self.start_heading_deg.or(robot.start_heading_deg);
        robot.goal_heading_deg = self.goal_heading_deg.or(robot.goal_heading_deg);
        if self.drive.is_none() && self.given().is_empty() {
            return Ok(());
        }
        let scale = robot.scale(0.0);
        self.apply(&mut robot.drive, scale)
    }

    /// `robot`'s drive with these keys over it: `drive` names the kind (else the robot's
    /// own); a key of another drive is refused naming the drive it belongs to; a car's
    /// turning is `max_steer_deg` or `min_turning_radius`, not both; a key left out keeps
    /// the robot's value if it has that drive already, else the default (a car: axle
    /// distance 2 s with `scale` s, 35 degrees of steering, forwards only, front steering).
    /// Numbers are checked finite and > 0 (steering in (0, 90) degrees).
    pub fn apply(
        &self,
        drive: &mut DriveSpec,
        scale: f64,
    ) -> std::result::Result<(), DriveKeyError> {
        let kind = self.drive.unwrap_or(drive.kind());
        let err = |key: &'static str, what: String| DriveKeyError { key, what };
        let car_keys = [
            "axle_distance",
            "max_steer_deg",
            "min_turning_radius",
            "steer_rate_deg",
            "reverse",
            "steer_axle",
        ];
        let omni_keys = ["max_lateral_speed", "max_turn_rate_deg"];
        let of = |k: &str| {
            if car_keys.contains(&k) {
                "drive = \"ackermann\""
            } else if omni_keys.contains(&k) {
                "drive = \"omni\""
            } else {
                "drive = \"ackermann\" or \"omni\" (the differential drive's are \
                 max_wheel_speed and max_wheel_accel)"
            }
        };
        let allowed: &[&str] = match kind {
            DriveKind::Diff => &[],
            DriveKind::Ackermann => &[
                "axle_distance",
                "max_steer_deg",
                "min_turning_radius",
                "steer_rate_deg",
                "reverse",
                "steer_axle",
                "max_speed",
                "max_accel",
            ],
            DriveKind::Omni => &[
                "max_speed",
                "max_accel",
                "max_lateral_speed",
                "max_turn_rate_deg",
            ],
        };
        if let Some(k) = self.given().into_iter().find(|k| !allowed.contains(k)) {
            return Err(err(
                k,
                format!(
                    "a key of {}; this robot's drive is \"{}\" (set `drive`)",
                    of(k),
                    crate::named::Named::name(kind)
                ),
            ));
        }
        let pos = |v: Option<f64>,
                   key: &'static str|
         -> std::result::Result<Option<f64>, DriveKeyError> {
            match v {
                Some(x) if !(x > 0.0 && x.is_finite()) => {
                    Err(err(key, format!("must be a finite number > 0, got {x}")))
                }
                other => Ok(other),
            }
        };
        *drive = match kind {
            DriveKind::Diff => DriveSpec::Diff,
            DriveKind::Ackermann => {
                let old = drive.car().cloned();
                let axle = pos(self.axle_distance, "axle_distance")?
                    .or(old.as_ref().map(|c| c.axle_distance))
                    .unwrap_or(2.0 * scale);
                if axle <= 0.0 || axle.is_nan() {
                    return Err(err(
                        "axle_distance",
                        "needed for a point robot (no radius or footprint to take it from)".into(),
                    ));
                }
                let steer = match (self.max_steer_deg, self.min_turning_radius) {
                    (Some(_), Some(_)) => {
                        return Err(err(
                            "min_turning_radius",
                            "give either max_steer_deg or min_turning_radius, not both (each \
                             sets the other)"
                                .into(),
                        ));
                    }
                    (Some(d), None) => {
                        if !(d > 0.0 && d < 90.0) {
                            return Err(err(
                                "max_steer_deg",
                                format!("must be in (0, 90) degrees, got {d}"),
                            ));
                        }
                        d
                    }
                    (None, Some(r)) => {
                        let r = pos(Some(r), "min_turning_radius")?.unwrap_or(r);
                        (axle / r).atan().to_degrees()
                    }
                    (None, None) => old.as_ref().map_or(35.0, |c| c.max_steer_deg),
                };
                DriveSpec::Ackermann(CarSpec {
                    axle_distance: axle,
                    max_steer_deg: steer,
                    steer_rate_deg: pos(self.steer_rate_deg, "steer_rate_deg")?
                        .or(old.as_ref().and_then(|c| c.steer_rate_deg)),
                    max_speed: pos(self.max_speed, "max_speed")?
                        .or(old.as_ref().and_then(|c| c.max_speed)),
                    max_accel: pos(self.max_accel, "max_accel")?
                        .or(old.as_ref().and_then(|c| c.max_accel)),
                    reverse: self
                        .reverse
                        .or(old.as_ref().map(|c| c.reverse))
                        .unwrap_or(false),
                    steer_axle: self
                        .steer_axle
                        .or(old.as_ref().map(|c| c.steer_axle))
                        .unwrap_or(SteerAxle::Front),
                })
            }
            DriveKind::Omni => {
                let old = match drive {
                    DriveSpec::Omni(o) => o.clone(),
                    _ => OmniSpec::default(),
                };
                DriveSpec::Omni(OmniSpec {
                    max_speed: pos(self.max_speed, "max_speed")?.or(old.max_speed),
                    max_lateral_speed: pos(self.max_lateral_speed, "max_lateral_speed")?
                        .or(old.max_lateral_speed),
                    max_turn_rate_deg: pos(self.max_turn_rate_deg, "max_turn_rate_deg")?
                        .or(old.max_turn_rate_deg),
                    max_accel: pos(self.max_accel, "max_accel")?.or(old.max_accel),
                })
            }
        };
        Ok(())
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
