//! The robot's drives (issue #36): the differential drive (wheel geometry and limits), a
//! car-like [`Ackermann`] drive and an omnidirectional [`Omni`] base, each turning a
//! controller's [`Command`] into the body velocities it can reach in one step; and
//! [`DriveModel`], the one a run steps. None of them touches rapier.

use serde::Serialize;

use crate::sim::control::Command;
use crate::world::{CarSpec, DriveSpec, OmniSpec, RobotSpec, SteerAxle};

/// Wheel geometry and limits. Defaults (see [`DiffDrive::from_spec`]) scale with the robot.
#[derive(Debug, Clone, Serialize)]
pub struct DiffDrive {
    /// Disc footprint.
    pub radius: f64,
    /// Distance between the wheels.
    pub wheel_base: f64,
    /// Top speed of either wheel.
    pub max_wheel_speed: f64,
    /// Top acceleration of either wheel.
    pub max_wheel_accel: f64,
}

impl DiffDrive {
    /// The `[robot]` table's values, with defaults for the ones left out, in terms of the
    /// scale `s` = radius (or the grid cell for a point robot): wheel_base = 1.6 s,
    /// max_wheel_speed = 4 s per second, max_wheel_accel = 4 s per second².
    pub fn from_spec(spec: &RobotSpec, cell: f64) -> Self {
        let s = scale(spec, cell);
        DiffDrive {
            radius: spec.radius,
            wheel_base: spec.wheel_base.unwrap_or(1.6 * s),
            max_wheel_speed: spec.max_wheel_speed.unwrap_or(4.0 * s),
            max_wheel_accel: spec.max_wheel_accel.unwrap_or(4.0 * s),
        }
    }

    /// Wheel speeds (left, right) for a body command.
    pub fn wheels(&self, c: Command) -> (f64, f64) {
        let h = self.wheel_base / 2.0;
        (c.v - c.omega * h, c.v + c.omega * h)
    }

    /// Body command for wheel speeds.
    pub fn body(&self, (l, r): (f64, f64)) -> Command {
        Command {
            v: (l + r) / 2.0,
            omega: (r - l) / self.wheel_base,
            vy: 0.0,
        }
    }

    /// The wheel speeds that realise `cmd` within the speed and acceleration limits, from
    /// the previous wheel speeds `prev`, over one step `dt`. When a limit binds, both wheels
    /// are scaled together so the curvature of the command is kept; only if no such scaling
    /// is reachable within one step's acceleration is each wheel clamped on its own.
    pub fn limit(&self, cmd: Command, prev: (f64, f64), dt: f64) -> (f64, f64) {
        let (mut l, mut r) = self.wheels(cmd);
        let top = l.abs().max(r.abs());
        if top > self.max_wheel_speed {
            let k = self.max_wheel_speed / top;
            l *= k;
            r *= k;
        }
        let dv = self.max_wheel_accel * dt;
        // Largest s in [0, 1] with |s·l - prev.0| <= dv and |s·r - prev.1| <= dv.
        let mut lo = 0.0f64;
        let mut hi = 1.0f64;
        for (w, p) in [(l, prev.0), (r, prev.1)] {
            if w.abs() < 1e-9 {
                if p.abs() > dv {
                    lo = f64::INFINITY;
                }
                continue;
            }
            let (a, b) = ((p - dv) / w, (p + dv) / w);
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
        if lo <= hi {
            return (hi * l, hi * r);
        }
        (
            l.clamp(prev.0 - dv, prev.0 + dv),
            r.clamp(prev.1 - dv, prev.1 + dv),
        )
    }
}

/// A car-like drive (issue #36): the middle of the fixed axle moves along the heading at
/// speed `v`, turning at ω = v·tan(δ)/L for a steering angle δ of the front wheels (ω =
/// −v·tan(δ)/L when the rear wheels steer), L the axle distance. It never turns in place.
#[derive(Debug, Clone, Serialize)]
pub struct Ackermann {
    /// Front to rear axle, L.
    pub axle_distance: f64,
    /// Largest steering angle, radians.
    pub max_steer: f64,
    /// Fastest change of the steering angle, radians per second; `None`: at once.
    pub steer_rate: Option<f64>,
    /// Top speed, forward and (with `reverse`) backward.
    pub max_speed: f64,
    /// Top acceleration (and braking).
    pub max_accel: f64,
    /// Whether it may drive backwards.
    pub reverse: bool,
    /// Which axle steers.
    pub steer_axle: SteerAxle,
}

/// What an [`Ackermann`] drive carries from step to step: its speed and steering angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CarState {
    /// Speed along the heading, negative backwards.
    pub v: f64,
    /// Steering angle of the steered wheels, radians, counter-clockwise positive.
    pub steer: f64,
}

impl Ackermann {
    /// `car`'s geometry and limits, its left-out speed and acceleration 4 s per second and
    /// 4 s per second² for a robot of scale `s` ([`scale`]), as the differential drive's.
    pub fn from_spec(car: &CarSpec, s: f64) -> Self {
        Ackermann {
            axle_distance: car.axle_distance,
            max_steer: car.max_steer_deg.to_radians(),
            steer_rate: car.steer_rate_deg.map(f64::to_radians),
            max_speed: car.max_speed.unwrap_or(4.0 * s),
            max_accel: car.max_accel.unwrap_or(4.0 * s),
            reverse: car.reverse,
            steer_axle: car.steer_axle,
        }
    }

    /// The tightest turn's radius: L / tan(max_steer).
    pub fn min_turning_radius(&self) -> f64 {
        self.axle_distance / self.max_steer.tan()
    }

    /// +1 when the front wheels steer, −1 at the rear (the yaw rate's sign for a steering
    /// angle).
    fn sign(&self) -> f64 {
        match self.steer_axle {
            SteerAxle::Front => 1.0,
            SteerAxle::Rear => -1.0,
        }
    }

    /// The state that realises `cmd` as far as the limits allow, from `prev`, over one step
    /// `dt`: the steering angle of the wanted curvature ω / v (kept where |v| is too small
    /// to say), within ±max_steer and moved at most `steer_rate`·dt toward it; the speed
    /// within ±max_speed (not below 0 without `reverse`), moved at most max_accel·dt.
    pub fn limit(&self, cmd: Command, prev: CarState, dt: f64) -> CarState {
        let steer = if cmd.v.abs() > 1e-9 {
            let kappa = cmd.omega / cmd.v;
            let want = (self.sign() * (kappa * self.axle_distance).atan())
                .clamp(-self.max_steer, self.max_steer);
            match self.steer_rate {
                Some(rate) => want.clamp(prev.steer - rate * dt, prev.steer + rate * dt),
                None => want,
            }
        } else {
            prev.steer
        };
        let lo = if self.reverse { -self.max_speed } else { 0.0 };
        let dv = self.max_accel * dt;
        let v = cmd
            .v
            .clamp(lo, self.max_speed)
            .clamp(prev.v - dv, prev.v + dv);
        CarState { v, steer }
    }

    /// The body's motion in `state`: `v` along the heading, ω = ±v·tan(δ)/L (0 at rest).
    pub fn body(&self, state: CarState) -> Command {
        Command {
            v: state.v,
            vy: 0.0,
            omega: self.sign() * state.v * state.steer.tan() / self.axle_distance,
        }
    }
}

/// An omnidirectional (mecanum) base (issue #36): forward speed, sideways speed and turn
/// rate, each within its own limit.
#[derive(Debug, Clone, Serialize)]
pub struct Omni {
    /// Top speed forward and backward.
    pub max_speed: f64,
    /// Top speed sideways.
    pub max_lateral_speed: f64,
    /// Top turn rate, radians per second.
    pub max_turn_rate: f64,
    /// Top acceleration along each axis; the turn rate's is `max_turn_rate` / `max_speed`
    /// times it (from rest to the top turn rate as fast as to the top speed).
    pub max_accel: f64,
}

impl Omni {
    /// `omni`'s limits, the left-out ones for a robot of scale `s`: 4 s per second (forward
    /// and sideways), max_speed / s radians per second (at most π), 4 s per second².
    pub fn from_spec(omni: &OmniSpec, s: f64) -> Self {
        let max_speed = omni.max_speed.unwrap_or(4.0 * s);
        Omni {
            max_speed,
            max_lateral_speed: omni.max_lateral_speed.unwrap_or(4.0 * s),
            max_turn_rate: omni
                .max_turn_rate_deg
                .map(f64::to_radians)
                .unwrap_or_else(|| (max_speed / s.max(1e-12)).min(std::f64::consts::PI)),
            max_accel: omni.max_accel.unwrap_or(4.0 * s),
        }
    }

    /// The velocities that realise `cmd` within the limits, from `prev`, over one step
    /// `dt`. The speeds (vx, vy) are scaled together into their limits, so that the
    /// direction of travel is kept; then each of vx, vy and ω moves at most its
    /// acceleration·dt.
    pub fn limit(&self, cmd: Command, prev: Command, dt: f64) -> Command {
        let mut k = 1.0f64;
        if cmd.v.abs() > self.max_speed {
            k = k.min(self.max_speed / cmd.v.abs());
        }
        if cmd.vy.abs() > self.max_lateral_speed {
            k = k.min(self.max_lateral_speed / cmd.vy.abs());
        }
        let dv = self.max_accel * dt;
        let dw = self.max_turn_rate * self.max_accel / self.max_speed.max(1e-12) * dt;
        let omega = cmd.omega.clamp(-self.max_turn_rate, self.max_turn_rate);
        Command {
            v: (k * cmd.v).clamp(prev.v - dv, prev.v + dv),
            vy: (k * cmd.vy).clamp(prev.vy - dv, prev.vy + dv),
            omega: omega.clamp(prev.omega - dw, prev.omega + dw),
        }
    }
}

/// How a run's body moves, from the `[robot]` table's `drive`: the differential drive
/// (whose limits are the [`DiffDrive`] a run holds anyway, as every caller's), a car, or
/// an omnidirectional base.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum DriveModel {
    /// The differential drive: the run's [`DiffDrive`].
    Diff,
    /// A car-like drive.
    Ackermann(Ackermann),
    /// An omnidirectional base.
    Omni(Omni),
}

/// What a [`DriveModel`] carries from step to step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DriveState {
    /// The differential drive's wheel speeds (left, right).
    Diff((f64, f64)),
    /// A car's speed and steering angle.
    Car(CarState),
    /// An omnidirectional base's velocities.
    Omni(Command),
}

impl DriveState {
    /// The steering angle, radians (a car's; 0 for the others).
    pub fn steer(&self) -> f64 {
        match self {
            DriveState::Car(c) => c.steer,
            _ => 0.0,
        }
    }
}

impl DriveModel {
    /// The model `spec.drive` names, its left-out limits for a robot of scale `s`.
    pub fn from_spec(spec: &RobotSpec, s: f64) -> Self {
        match &spec.drive {
            DriveSpec::Diff => DriveModel::Diff,
            DriveSpec::Ackermann(car) => DriveModel::Ackermann(Ackermann::from_spec(car, s)),
            DriveSpec::Omni(o) => DriveModel::Omni(Omni::from_spec(o, s)),
        }
    }

    /// The state of a robot at rest.
    pub fn rest(&self) -> DriveState {
        match self {
            DriveModel::Diff => DriveState::Diff((0.0, 0.0)),
            DriveModel::Ackermann(_) => DriveState::Car(CarState::default()),
            DriveModel::Omni(_) => DriveState::Omni(Command::default()),
        }
    }

    /// One step `dt`: `state` moved toward `cmd` within the limits (the differential
    /// drive's are `diff`'s, [`DiffDrive::limit`]), and the body's motion in it (v and vy
    /// in the robot's frame, ω).
    pub fn step(&self, diff: &DiffDrive, cmd: Command, state: &mut DriveState, dt: f64) -> Command {
        match (self, &mut *state) {
            (DriveModel::Ackermann(car), DriveState::Car(s)) => {
                *s = car.limit(cmd, *s, dt);
                car.body(*s)
            }
            (DriveModel::Omni(o), DriveState::Omni(s)) => {
                *s = o.limit(cmd, *s, dt);
                *s
            }
            (DriveModel::Diff, DriveState::Diff(w)) => {
                *w = diff.limit(cmd, *w, dt);
                diff.body(*w)
            }
            // A state of another model (not made by `rest`): start from rest.
            _ => {
                *state = self.rest();
                self.step(diff, cmd, state, dt)
            }
        }
    }

    /// The top speed along the heading (the differential drive's: `diff`'s top wheel
    /// speed), which the controller's cruise speed is a fraction of.
    pub fn top_speed(&self, diff: &DiffDrive) -> f64 {
        match self {
            DriveModel::Diff => diff.max_wheel_speed,
            DriveModel::Ackermann(c) => c.max_speed,
            DriveModel::Omni(o) => o.max_speed,
        }
    }

    /// The top acceleration along the heading (the differential drive's: a wheel's).
    pub fn top_accel(&self, diff: &DiffDrive) -> f64 {
        match self {
            DriveModel::Diff => diff.max_wheel_accel,
            DriveModel::Ackermann(c) => c.max_accel,
            DriveModel::Omni(o) => o.max_accel,
        }
    }
}

/// The length scale of a robot: its radius, or the grid cell for a point robot.
pub fn scale(spec: &RobotSpec, cell: f64) -> f64 {
    spec.scale(cell)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dd() -> DiffDrive {
        DiffDrive {
            radius: 1.0,
            wheel_base: 2.0,
            max_wheel_speed: 4.0,
            max_wheel_accel: 2.0,
        }
    }

    #[test]
    fn wheels_and_body_are_inverse() {
        let d = dd();
        let c = Command {
            v: 1.5,
            omega: 0.7,
            vy: 0.0,
        };
        let b = d.body(d.wheels(c));
        assert!((b.v - c.v).abs() < 1e-6 && (b.omega - c.omega).abs() < 1e-6);
    }

    #[test]
    fn speed_limit_keeps_the_curvature() {
        let d = dd();
        // Wheels (2, 6): over the 4 limit; scaled to (4/3, 4).
        let c = Command {
            v: 4.0,
            omega: 2.0,
            vy: 0.0,
        };
        let w = d.limit(c, (4.0 / 3.0, 4.0), 1.0);
        assert!(
            (w.1 - 4.0).abs() < 1e-5 && (w.0 - 4.0 / 3.0).abs() < 1e-5,
            "{w:?}"
        );
        let b = d.body(w);
        assert!((b.omega / b.v - 0.5).abs() < 1e-5);
    }

    #[test]
    fn acceleration_limit_keeps_the_curvature_from_rest() {
        let d = dd();
        // From rest, dt = 0.1: each wheel may change by 0.2; the command's wheels (1, 3)
        // scale to (0.0667, 0.2).
        let w = d.limit(
            Command {
                v: 2.0,
                omega: 1.0,
                vy: 0.0,
            },
            (0.0, 0.0),
            0.1,
        );
        assert!((w.1 - 0.2).abs() < 1e-5, "{w:?}");
        let b = d.body(w);
        assert!((b.omega / b.v - 0.5).abs() < 1e-4);
        // Unreachable curvature in one step (spinning one way, asked to go straight):
        // each wheel clamps on its own.
        let w = d.limit(
            Command {
                v: 1.0,
                omega: 0.0,
                vy: 0.0,
            },
            (-1.0, 1.0),
            0.1,
        );
        assert!(
            (w.0 - -0.8).abs() < 1e-5 && (w.1 - 1.0).abs() < 1e-5,
            "{w:?}"
        );
    }

    #[test]
    fn defaults_scale_with_the_radius() {
        let spec = RobotSpec {
            radius: 3.0,
            ..Default::default()
        };
        let d = DiffDrive::from_spec(&spec, 2.0);
        assert!((d.wheel_base - 4.8).abs() < 1e-12, "{}", d.wheel_base);
        assert_eq!((d.max_wheel_speed, d.max_wheel_accel), (12.0, 12.0));
        let point = RobotSpec::default();
        assert_eq!(DiffDrive::from_spec(&point, 0.5).max_wheel_speed, 2.0);
    }

    /// A car of axle 1 turning no tighter than radius 2 (max steer atan(1/2)).
    fn car() -> Ackermann {
        Ackermann::from_spec(&CarSpec::with_radius(1.0, 2.0), 0.5)
    }

    fn cmd(v: f64, omega: f64) -> Command {
        Command { v, omega, vy: 0.0 }
    }

    #[test]
    fn a_car_cuts_a_curvature_above_its_limit_to_it() {
        let c = car();
        assert!((c.min_turning_radius() - 2.0).abs() < 1e-12);
        // Asked for radius 1 (κ = 1), it turns at radius 2: steer at its limit, ω = v / 2.
        let s = c.limit(cmd(1.0, 1.0), CarState { v: 1.0, steer: 0.0 }, 0.1);
        assert!((s.steer - 0.5f64.atan()).abs() < 1e-12, "{s:?}");
        let b = c.body(s);
        assert!((b.omega / b.v - 0.5).abs() < 1e-12, "{b:?}");
        // Within the limit the curvature is the command's.
        let s = c.limit(cmd(1.0, 0.25), CarState { v: 1.0, steer: 0.0 }, 0.1);
        let b = c.body(s);
        assert!((b.omega - 0.25).abs() < 1e-12, "{b:?}");
    }

    #[test]
    fn a_car_steers_no_faster_than_its_rate_and_never_turns_in_place() {
        let c = Ackermann {
            steer_rate: Some(30f64.to_radians()),
            ..car()
        };
        let mut s = CarState { v: 1.0, steer: 0.0 };
        // Full lock asked: 3 degrees a step of 0.1 s, the limit (26.6 degrees) after 9.
        for k in 1..=12 {
            let next = c.limit(cmd(1.0, 10.0), s, 0.1);
            let want = (3.0 * k as f64).to_radians().min(c.max_steer);
            assert!((next.steer - want).abs() < 1e-12, "step {k}: {next:?}");
            s = next;
        }
        // Stopped: no yaw whatever the steering, and the wheels stay where they are when
        // asked to turn in place.
        let rest = CarState { v: 0.0, steer: 0.3 };
        let s = c.limit(cmd(0.0, 2.0), rest, 0.1);
        assert_eq!(s, rest);
        assert_eq!(c.body(s).omega, 0.0);
    }

    #[test]
    fn a_car_reverses_only_when_allowed_and_within_its_acceleration() {
        let c = car();
        // Defaults: 4 s and 4 s² for the scale 0.5.
        assert_eq!((c.max_speed, c.max_accel), (2.0, 2.0));
        let s = c.limit(cmd(-1.0, 0.0), CarState::default(), 0.1);
        assert_eq!(s.v, 0.0);
        let back = Ackermann {
            reverse: true,
            ..car()
        };
        let s = back.limit(cmd(-1.0, 0.0), CarState::default(), 0.1);
        assert!((s.v - -0.2).abs() < 1e-12, "{s:?}");
        // Over the top speed it is capped.
        let s = back.limit(
            cmd(-9.0, 0.0),
            CarState {
                v: -1.95,
                steer: 0.0,
            },
            0.1,
        );
        assert_eq!(s.v, -2.0);
        // Backwards, steering left turns the heading clockwise (as a car does).
        let s = back.limit(
            cmd(-1.0, -0.25),
            CarState {
                v: -1.0,
                steer: 0.0,
            },
            0.1,
        );
        assert!(
            s.steer > 0.0 && (back.body(s).omega - -0.25).abs() < 1e-12,
            "{s:?}"
        );
    }

    #[test]
    fn a_rear_steered_car_steers_the_other_way_for_the_same_turn() {
        let rear = Ackermann {
            steer_axle: SteerAxle::Rear,
            ..car()
        };
        let s = rear.limit(cmd(1.0, 0.25), CarState { v: 1.0, steer: 0.0 }, 0.1);
        assert!((s.steer - -(0.25f64).atan()).abs() < 1e-12, "{s:?}");
        assert!((rear.body(s).omega - 0.25).abs() < 1e-12);
        let s = rear.limit(cmd(1.0, 5.0), s, 0.1);
        assert!((s.steer - -0.5f64.atan()).abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn an_omni_base_keeps_the_direction_within_its_limits() {
        let o = Omni::from_spec(
            &OmniSpec {
                max_lateral_speed: Some(1.0),
                ..OmniSpec::default()
            },
            0.5,
        );
        // Defaults: 2 forward, turn rate 2 / 0.5 = 4 capped at pi, accel 2.
        assert_eq!((o.max_speed, o.max_accel), (2.0, 2.0));
        assert_eq!(o.max_turn_rate, std::f64::consts::PI);
        let full = Command {
            v: 1.0,
            vy: 1.0,
            omega: 0.0,
        };
        // (4, 4) asked: scaled by 1/4 (the sideways limit), the direction kept (reached
        // from (1, 1): the acceleration does not bind).
        let c = o.limit(
            Command {
                v: 4.0,
                vy: 4.0,
                omega: 9.0,
            },
            Command {
                omega: std::f64::consts::PI,
                ..full
            },
            0.1,
        );
        assert!(
            (c.v - 1.0).abs() < 1e-12 && (c.vy - 1.0).abs() < 1e-12,
            "{c:?}"
        );
        assert_eq!(c.omega, std::f64::consts::PI);
        // From rest each axis moves 0.2 at most; the turn rate pi / 2 * 0.2.
        let c = o.limit(
            Command {
                v: 1.0,
                vy: -1.0,
                omega: 3.0,
            },
            Command::default(),
            0.1,
        );
        assert!(
            (c.v - 0.2).abs() < 1e-12 && (c.vy - -0.2).abs() < 1e-12,
            "{c:?}"
        );
        assert!(
            (c.omega - std::f64::consts::PI * 0.1).abs() < 1e-12,
            "{c:?}"
        );
    }

    #[test]
    fn the_model_is_the_one_the_robot_names() {
        let mut spec = RobotSpec::disc(0.5, 0.0);
        assert!(matches!(
            DriveModel::from_spec(&spec, 0.5),
            DriveModel::Diff
        ));
        spec.drive = DriveSpec::Ackermann(CarSpec::with_radius(1.0, 2.0));
        let m = DriveModel::from_spec(&spec, 0.5);
        let d = DiffDrive::from_spec(&spec, 0.1);
        let mut st = m.rest();
        // From rest at 2 per s²: 1/30 in a step of 1/60 s, on the curvature asked.
        let c = m.step(&d, cmd(1.0, 0.25), &mut st, 1.0 / 60.0);
        assert!((c.v - 1.0 / 30.0).abs() < 1e-12 && (c.omega / c.v - 0.25).abs() < 1e-12);
        assert!((st.steer() - 0.25f64.atan()).abs() < 1e-12);
        spec.drive = DriveSpec::Omni(OmniSpec::default());
        assert!(matches!(
            DriveModel::from_spec(&spec, 0.5),
            DriveModel::Omni(_)
        ));
    }
}
