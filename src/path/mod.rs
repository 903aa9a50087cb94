//! A planned path: a polyline from the start to the goal, in world units.

pub mod read;

use serde::{Deserialize, Serialize};

pub use read::{PathFile, PathFormat, parse_path, read_path};

use crate::math::Vec2;

/// A polyline of waypoints in world coordinates; in JSON, `[[x, y], ...]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Path {
    /// The waypoints in order (a planned path's first is exactly the start, its last exactly
    /// the goal).
    pub points: Vec<Vec2>,
}

impl Path {
    /// A path through `points` in order.
    pub fn new(points: Vec<Vec2>) -> Self {
        Path { points }
    }

    /// Euclidean length of the polyline.
    pub fn length(&self) -> f64 {
        polyline_length(&self.points)
    }

    /// The points as `[x, y]` pairs, the form the JSON output uses.
    pub fn to_pairs(&self) -> Vec<[f64; 2]> {
        self.points.iter().map(|p| [p.x, p.y]).collect()
    }

    /// A path from `[x, y]` pairs, the inverse of [`Path::to_pairs`].
    pub fn from_pairs(pairs: &[[f64; 2]]) -> Self {
        Path::new(pairs.iter().map(|&[x, y]| Vec2::new(x, y)).collect())
    }
}

/// Sum of segment lengths, accumulated in f64 so long paths do not drift.
pub fn polyline_length(points: &[Vec2]) -> f64 {
    // A fold from +0: an empty sum of floats is -0, which would print as "-0.0".
    points
        .windows(2)
        .fold(0.0f64, |acc, w| acc + w[0].distance(w[1]))
}

impl Serialize for Path {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_pairs().serialize(s)
    }
}

impl<'de> Deserialize<'de> for Path {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let pairs = Vec::<[f64; 2]>::deserialize(d)?;
        Ok(Path::from_pairs(&pairs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_of_a_right_angle() {
        let p = Path::new(vec![Vec2::ZERO, Vec2::new(3.0, 0.0), Vec2::new(3.0, 4.0)]);
        assert_eq!(p.length(), 7.0);
        assert_eq!(Path::default().length(), 0.0);
    }

    #[test]
    fn json_round_trip_keeps_points_exact() {
        let p = Path::new(vec![Vec2::new(0.1, 20.0), Vec2::new(430.3, 150.7)]);
        let s = serde_json::to_string(&p).unwrap();
        assert_eq!(s, "[[0.1,20.0],[430.3,150.7]]");
        let q: Path = serde_json::from_str(&s).unwrap();
        assert_eq!(p, q);
    }
}
