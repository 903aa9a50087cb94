//! The robot's outline (issue #35): a simple polygon in the robot's frame (x forward, y left,
//! the origin at the point a path describes), as Nav2's `footprint` parameter gives it.
//!
//! A robot with a footprint keeps a disc too, the one round the footprint (its
//! circumscribed radius, [`RobotSpec::radius`](super::RobotSpec::radius)): every stage that
//! does not know about footprints stays safe with it, and the planner plans with it first
//! (a path safe for that disc is safe for the footprint at every heading). The footprint's
//! own checks are the exact motion checks of [`super::motion`].
//!
//! ```
//! use antnav::math::Vec2;
//! use antnav::world::Footprint;
//! let fp = Footprint::parse_nav2("[[0.6, 0.3], [0.6, -0.3], [-0.6, -0.3], [-0.6, 0.3]]", 0.0)?;
//! assert!((fp.circumscribed_radius() - (0.36f64 + 0.09).sqrt()).abs() < 1e-12);
//! assert!((fp.inscribed_radius() - 0.3).abs() < 1e-12);
//! assert!(fp.contains(Vec2::new(0.5, 0.0)) && !fp.contains(Vec2::new(0.0, 0.4)));
//! # Ok::<(), String>(())
//! ```

use crate::math::{Pose2, Vec2};

/// Most corners a footprint may have: every motion check costs a distance query per convex
/// piece, and Nav2 footprints have a handful.
pub const MAX_FOOTPRINT_POINTS: usize = 256;

/// A simple polygon in the robot's frame, padded, with its convex pieces and the two discs
/// that bound it.
#[derive(Clone)]
pub struct Footprint {
    /// Corners, counter-clockwise, padding applied.
    outline: Vec<Vec2>,
    /// Convex pieces covering the outline exactly (counter-clockwise each).
    pieces: Vec<Vec<Vec2>>,
    /// Distance from the origin to the farthest corner.
    circumscribed: f64,
    /// Distance from the origin to the nearest edge when the origin is inside; else 0.
    inscribed: f64,
    /// The padding that was applied (Nav2's `footprint_padding`).
    padding: f64,
    /// The pieces as parry shapes in the robot's frame, built once (every motion check
    /// places them at a pose).
    shapes: std::sync::Arc<Vec<rapier2d::parry::shape::SharedShape>>,
}

impl PartialEq for Footprint {
    fn eq(&self, o: &Self) -> bool {
        self.outline == o.outline && self.padding == o.padding
    }
}

impl std::fmt::Debug for Footprint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Footprint")
            .field("outline", &self.outline)
            .field("padding", &self.padding)
            .field("pieces", &self.pieces.len())
            .finish()
    }
}

impl Footprint {
    /// The footprint of `points` (either winding), each corner moved out by `padding` in x and
    /// y as Nav2's `padFootprint` does (`x += sign(x) * padding`, the same for y; a
    /// coordinate of 0 stays). Refused: fewer than 3 or more than [`MAX_FOOTPRINT_POINTS`]
    /// corners, a coordinate or the padding not finite, a negative padding, coinciding corners,
    /// crossing edges, zero area.
    pub fn polygon(points: &[Vec2], padding: f64) -> Result<Footprint, String> {
        if points.len() > MAX_FOOTPRINT_POINTS {
            return Err(format!(
                "at most {MAX_FOOTPRINT_POINTS} corners, got {}",
                points.len()
            ));
        }
        if !(padding.is_finite() && padding >= 0.0) {
            return Err(format!("padding must be finite and >= 0, got {padding}"));
        }
        let max = super::file::MAX_LENGTH;
        if let Some(p) = points
            .iter()
            .find(|p| !(p.x.abs() <= max && p.y.abs() <= max))
        {
            return Err(format!(
                "corner [{}, {}]: coordinates must be finite and within +-{max:e}",
                p.x, p.y
            ));
        }
        let sign = |v: f64| {
            if v > 0.0 {
                1.0
            } else if v < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        let mut outline: Vec<Vec2> = points
            .iter()
            .map(|p| Vec2::new(p.x + sign(p.x) * padding, p.y + sign(p.y) * padding))
            .collect();
        super::file::check_simple_polygon(&outline)?;
        let area2: f64 = (0..outline.len())
            .map(|i| outline[i].perp_dot(outline[(i + 1) % outline.len()]))
            .sum();
        if area2.abs() <= 1e-12 * outline.iter().map(|p| p.length_squared()).sum::<f64>() {
            return Err("the polygon has no area".into());
        }
        if area2 < 0.0 {
            outline.reverse();
        }
        let pieces =
            super::convex_parts(&outline).ok_or("the polygon is too thin to be a robot's body")?;
        let circumscribed = outline.iter().map(|p| p.length()).fold(0.0, f64::max);
        let inscribed = if inside(&outline, Vec2::ZERO) {
            (0..outline.len())
                .map(|i| point_segment(Vec2::ZERO, outline[i], outline[(i + 1) % outline.len()]))
                .fold(f64::MAX, f64::min)
        } else {
            0.0
        };
        let shapes = pieces.iter().flat_map(|p| super::part_shapes(p)).collect();
        Ok(Footprint {
            outline,
            pieces,
            circumscribed,
            inscribed,
            padding,
            shapes: std::sync::Arc::new(shapes),
        })
    }

    /// A rectangle `length` long (along x) and `width` wide, centred on the origin.
    pub fn rectangle(length: f64, width: f64) -> Result<Footprint, String> {
        let (x, y) = (length / 2.0, width / 2.0);
        Footprint::polygon(
            &[
                Vec2::new(x, y),
                Vec2::new(-x, y),
                Vec2::new(-x, -y),
                Vec2::new(x, -y),
            ],
            0.0,
        )
    }

    /// Nav2's string form of the costmap's `footprint` parameter, `"[[x, y], [x, y], ...]"`
    /// (spaces and a trailing comma allowed), padded by `padding`.
    pub fn parse_nav2(text: &str, padding: f64) -> Result<Footprint, String> {
        Footprint::polygon(&parse_points(text)?, padding)
    }

    /// The corners, counter-clockwise, in the robot's frame.
    pub fn outline(&self) -> &[Vec2] {
        &self.outline
    }

    /// Convex pieces that cover the outline exactly, each counter-clockwise: the robot's
    /// rapier body and every motion check are made of them.
    pub fn pieces(&self) -> &[Vec<Vec2>] {
        &self.pieces
    }

    /// The pieces as parry shapes in the robot's frame (each piece exactly: corners parry's
    /// convex polygon would drop are kept as triangles).
    pub fn shapes(&self) -> &[rapier2d::parry::shape::SharedShape] {
        &self.shapes
    }

    /// The padding applied to the corners given.
    pub fn padding(&self) -> f64 {
        self.padding
    }

    /// Radius of the smallest disc about the origin that holds the footprint: a path clear
    /// by this much is clear for the footprint at every heading.
    pub fn circumscribed_radius(&self) -> f64 {
        self.circumscribed
    }

    /// Radius of the largest disc about the origin inside the footprint (0 when the origin
    /// is outside it): where this disc does not fit, the footprint does not either.
    pub fn inscribed_radius(&self) -> f64 {
        self.inscribed
    }

    /// Whether the point `p` (robot frame) is in the footprint, its boundary included.
    pub fn contains(&self, p: Vec2) -> bool {
        inside(&self.outline, p)
    }

    /// The outline placed at `pose`, world coordinates.
    pub fn placed(&self, pose: &Pose2) -> Vec<Vec2> {
        self.outline.iter().map(|&p| *pose * p).collect()
    }

    /// The corners as `[[x, y], ...]`, as a report shows them.
    pub fn to_pairs(&self) -> Vec<[f64; 2]> {
        self.outline.iter().map(|p| [p.x, p.y]).collect()
    }
}

/// `"[[x, y], ...]"` into points; the error says what is wrong and where (the character).
pub fn parse_points(text: &str) -> Result<Vec<Vec2>, String> {
    // A trailing comma before a closing bracket, as YAML and hand-written lists allow.
    let mut clean = String::with_capacity(text.len());
    for c in text.trim().chars() {
        if c == ']' {
            let kept = clean.trim_end().len();
            if clean[..kept].ends_with(',') {
                clean.truncate(kept - 1);
            }
        }
        clean.push(c);
    }
    let v: Vec<[f64; 2]> = serde_json::from_str(&clean).map_err(|e| {
        format!(
            "not a list of [x, y] points ({e}); Nav2's form is \"[[0.5, 0.3], [0.5, -0.3], \
             [-0.5, -0.3], [-0.5, 0.3]]\""
        )
    })?;
    Ok(v.into_iter().map(|[x, y]| Vec2::new(x, y)).collect())
}

/// Whether `p` lies in the polygon `poly` or on its boundary (crossing number, the boundary
/// tested first).
pub(crate) fn inside(poly: &[Vec2], p: Vec2) -> bool {
    let n = poly.len();
    let mut odd = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if point_segment(p, a, b) == 0.0 {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                odd = !odd;
            }
        }
    }
    odd
}

/// Distance from `p` to the segment ab.
pub(crate) fn point_segment(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let d = b - a;
    let l2 = d.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + d * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn padding_moves_corners_out_as_nav2_does() {
        let fp = Footprint::parse_nav2(
            "[[0.5, 0.25], [0.5, -0.25], [-0.5, -0.25], [-0.5, 0.25],]",
            0.1,
        )
        .unwrap();
        assert_eq!(
            fp.to_pairs(),
            vec![[0.6, 0.35], [-0.6, 0.35], [-0.6, -0.35], [0.6, -0.35]]
                .into_iter()
                .cycle()
                .skip_while(|p| *p != fp.to_pairs()[0])
                .take(4)
                .collect::<Vec<_>>()
        );
        assert!((fp.inscribed_radius() - 0.35).abs() < 1e-12);
    }

    #[test]
    fn an_l_shape_is_cut_into_convex_pieces_that_cover_it() {
        let l = [
            Vec2::new(-0.5, -0.5),
            Vec2::new(1.0, -0.5),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(-0.5, 1.0),
        ];
        let fp = Footprint::polygon(&l, 0.0).unwrap();
        assert!(fp.pieces().len() >= 2);
        let area = |p: &[Vec2]| -> f64 {
            (0..p.len())
                .map(|i| p[i].perp_dot(p[(i + 1) % p.len()]))
                .sum::<f64>()
                / 2.0
        };
        let total: f64 = fp.pieces().iter().map(|p| area(p)).sum();
        assert!((total - area(fp.outline())).abs() < 1e-12);
        assert!(!fp.contains(Vec2::new(0.5, 0.5)));
        assert!(fp.contains(Vec2::new(-0.25, 0.75)));
        // The origin is on the inner corner's edges: no disc fits about it.
        assert_eq!(fp.inscribed_radius(), 0.0);
    }

    #[test]
    fn bad_footprints_are_refused_with_the_reason() {
        let e = |s: &str| Footprint::parse_nav2(s, 0.0).unwrap_err();
        assert!(
            e("[[0, 0], [1, 0]]").contains("at least 3"),
            "{}",
            e("[[0,0],[1,0]]")
        );
        assert!(e("[[0, 0], [1, 1], [1, 0], [0, 1]]").contains("self-intersecting"));
        assert!(e("[[0, 0], [1, 0], [2, 0]]").contains("area"));
        assert!(e("[0.5, 0.3]").contains("not a list"));
        assert!(
            Footprint::polygon(&[Vec2::ZERO, Vec2::X, Vec2::Y], -0.1)
                .unwrap_err()
                .contains("padding")
        );
    }
}
