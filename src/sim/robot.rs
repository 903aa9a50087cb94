//! The differential-drive robot: wheel geometry and limits, and the rapier body.

use serde::Serialize;

use crate::sim::control::Command;
use crate::world::RobotSpec;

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

/// The length scale of a robot: its radius, or the grid cell for a point robot.
pub fn scale(spec: &RobotSpec, cell: f64) -> f64 {
    match &spec.footprint {
        // A footprint robot's wheels sit within its width: its scale is the disc inside it.
        Some(fp) if fp.inscribed_radius() > 0.0 => fp.inscribed_radius(),
        _ if spec.radius > 0.0 => spec.radius,
        _ => cell,
    }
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
        let c = Command { v: 1.5, omega: 0.7 };
        let b = d.body(d.wheels(c));
        assert!((b.v - c.v).abs() < 1e-6 && (b.omega - c.omega).abs() < 1e-6);
    }

    #[test]
    fn speed_limit_keeps_the_curvature() {
        let d = dd();
        // Wheels (2, 6): over the 4 limit; scaled to (4/3, 4).
        let c = Command { v: 4.0, omega: 2.0 };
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
        let w = d.limit(Command { v: 2.0, omega: 1.0 }, (0.0, 0.0), 0.1);
        assert!((w.1 - 0.2).abs() < 1e-5, "{w:?}");
        let b = d.body(w);
        assert!((b.omega / b.v - 0.5).abs() < 1e-4);
        // Unreachable curvature in one step (spinning one way, asked to go straight):
        // each wheel clamps on its own.
        let w = d.limit(Command { v: 1.0, omega: 0.0 }, (-1.0, 1.0), 0.1);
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
}
