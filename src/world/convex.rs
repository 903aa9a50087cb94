//! Convex decomposition of a triangulated simple polygon in linear time (issue #12).
//!
//! Hertel and Mehlhorn's rule: remove a diagonal of the triangulation whenever the two
//! pieces it separates stay convex without it; the pieces left number at most four times the
//! fewest possible. parry ships the same algorithm (`transformation::hertel_mehlhorn`), but
//! it searches its pieces for each diagonal: a comb polygon of 4,000 vertices took 5 s to
//! load, 8,000 over 100 s. Here the triangulation is a half-edge structure, so removing a
//! diagonal and testing the two corners it opens are O(1) each, and the whole pass O(n)
//! after an O(n) hash of the edges.

use std::collections::HashMap;

use crate::math::Vec2;

const NONE: usize = usize::MAX;

/// Half-edges of the pieces: `from[e]` to `from[next[e]]`, `twin[e]` the opposite half-edge
/// across a diagonal (`NONE` on the polygon's boundary).
struct Pieces {
    from: Vec<usize>,
    next: Vec<usize>,
    prev: Vec<usize>,
    twin: Vec<usize>,
    alive: Vec<bool>,
}

/// Merge counter-clockwise `triangles` (indices into `points`, counter-clockwise) of a
/// simple polygon into convex pieces, each counter-clockwise.
pub fn hertel_mehlhorn(points: &[Vec2], triangles: &[[u32; 3]]) -> Vec<Vec<Vec2>> {
    let m = 3 * triangles.len();
    let mut p = Pieces {
        from: Vec::with_capacity(m),
        next: Vec::with_capacity(m),
        prev: Vec::with_capacity(m),
        twin: vec![NONE; m],
        alive: vec![true; m],
    };
    let mut by_ends: HashMap<(usize, usize), usize> = HashMap::with_capacity(m);
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let e = 3 * t + k;
            p.from.push(tri[k] as usize);
            p.next.push(3 * t + (k + 1) % 3);
            p.prev.push(3 * t + (k + 2) % 3);
            by_ends.insert((tri[k] as usize, tri[(k + 1) % 3] as usize), e);
        }
    }
    for e in 0..m {
        let (a, b) = (p.from[e], p.from[p.next[e]]);
        if let Some(&t) = by_ends.get(&(b, a)) {
            p.twin[e] = t;
        }
    }
    // Is the corner at `b` between a -> b and b -> c convex (or straight)? In f64, and a
    // corner whose point lies within a few f64 rounding steps of the line through its
    // neighbours counts as straight (a 20,000-gon's vertices, rounded to f32 when antnav
    // was f32, zigzagged by that much and stayed in 3,000 pieces; in f64 the tolerance is
    // f64's, so a collider is the polygon to within its rounding). A piece becomes a collider by its convex hull, which
    // covers it by that rounding more: the obstacle never shrinks.
    let convex = |a: usize, b: usize, c: usize| {
        let scale = points[a]
            .abs()
            .max(points[b].abs())
            .max(points[c].abs())
            .max_element();
        let (a, b, c) = (points[a], points[b], points[c]);
        let (u, v) = (b - a, c - b);
        let tol = 8.0 * f64::EPSILON * scale.max(1.0) * (u.length() + v.length());
        let turn = u.perp_dot(v);
        // A right turn passes only when nearly straight on: a spike that turns back on
        // itself has a cross product near zero too, and merging across it tangled a star
        // outline's pieces.
        turn >= 0.0 || (turn >= -tol && u.dot(v) > 0.0)
    };
    for e in 0..m {
        let t = p.twin[e];
        // Each diagonal once, and only a consistent pair (two half-edges of one edge running
        // the same way would be a triangulation wound against itself: never merged).
        if t == NONE || t < e || p.twin[t] != e || !p.alive[e] || !p.alive[t] {
            continue;
        }
        // e runs u -> v in one piece, t runs v -> u in the other.
        let (u, v) = (p.from[e], p.from[t]);
        let at_u = convex(p.from[p.prev[e]], u, p.from[p.next[p.next[t]]]);
        let at_v = convex(p.from[p.prev[t]], v, p.from[p.next[p.next[e]]]);
        if at_u && at_v {
            // Splice the two cycles together round the removed diagonal.
            let (pe, ne, pt, nt) = (p.prev[e], p.next[e], p.prev[t], p.next[t]);
            p.next[pe] = nt;
            p.prev[nt] = pe;
            p.next[pt] = ne;
            p.prev[ne] = pt;
            p.alive[e] = false;
            p.alive[t] = false;
        }
    }
    let mut seen = vec![false; m];
    let mut out = Vec::new();
    for start in 0..m {
        if seen[start] || !p.alive[start] {
            continue;
        }
        let mut piece = Vec::new();
        let mut e = start;
        while !seen[e] {
            seen[e] = true;
            piece.push(points[p.from[e]]);
            e = p.next[e];
        }
        out.push(piece);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area2(poly: &[Vec2]) -> f64 {
        (0..poly.len())
            .map(|i| poly[i].perp_dot(poly[(i + 1) % poly.len()]))
            .sum()
    }

    /// Earcut's triangles of a counter-clockwise polygon, made counter-clockwise.
    fn triangulate(points: &[Vec2]) -> Vec<[u32; 3]> {
        let mut tris: Vec<u32> = Vec::new();
        earcut::Earcut::new().earcut(points.iter().map(|p| [p.x, p.y]), &[] as &[u32], &mut tris);
        tris.chunks(3)
            .map(|t| {
                let (a, b, c) = (
                    points[t[0] as usize],
                    points[t[1] as usize],
                    points[t[2] as usize],
                );
                if (b - a).perp_dot(c - a) < 0.0 {
                    [t[0], t[2], t[1]]
                } else {
                    [t[0], t[1], t[2]]
                }
            })
            .collect()
    }

    /// A base bar with `teeth` teeth of width 1 standing on it, counter-clockwise.
    fn comb(teeth: usize) -> Vec<Vec2> {
        let end = 2.0 * teeth as f64;
        let mut pts = vec![
            Vec2::new(0.0, -2.0),
            Vec2::new(end, -2.0),
            Vec2::new(end, 0.0),
        ];
        for i in (0..teeth).rev() {
            let x = 2.0 * i as f64;
            pts.extend([
                Vec2::new(x + 1.0, 0.0),
                Vec2::new(x + 1.0, 40.0),
                Vec2::new(x, 40.0),
                Vec2::new(x, 0.0),
            ]);
        }
        assert!(area2(&pts) > 0.0);
        pts
    }

    #[test]
    fn pieces_are_convex_cover_the_polygon_and_are_few() {
        let l = [
            Vec2::new(0.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(10.0, 2.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(2.0, 10.0),
            Vec2::new(0.0, 10.0),
        ];
        for poly in [l.to_vec(), comb(50)] {
            let tris = triangulate(&poly);
            let pieces = hertel_mehlhorn(&poly, &tris);
            let total: f64 = pieces.iter().map(|p| area2(p)).sum();
            assert!(
                (total - area2(&poly)).abs() < 1e-3 * area2(&poly),
                "{total}"
            );
            for piece in &pieces {
                let n = piece.len();
                for i in 0..n {
                    let (a, b, c) = (piece[i], piece[(i + 1) % n], piece[(i + 2) % n]);
                    assert!(
                        (b - a).perp_dot(c - b) >= -1e-4,
                        "reflex corner in {piece:?}"
                    );
                }
            }
            // An L needs 2; the parts never exceed the triangles.
            assert!(pieces.len() < tris.len() || tris.len() <= 2);
        }
        assert_eq!(hertel_mehlhorn(&l, &triangulate(&l)).len(), 2);
    }

    #[test]
    fn a_large_regular_polygon_stays_one_piece() {
        // Its corners turn by 3e-4 rad; rounded to f64 some zigzag by a few rounding steps.
        // (Rounded to f32, as antnav's geometry once was, they zigzag by 1e-7 of the size:
        // such a polygon now loads in more pieces, but its colliders are the polygon to
        // within f64's rounding, not grown by f32's.)
        let n = 20_000;
        let pts: Vec<Vec2> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                Vec2::new(100.0 + 90.0 * a.cos(), 100.0 + 90.0 * a.sin())
            })
            .collect();
        assert_eq!(hertel_mehlhorn(&pts, &triangulate(&pts)).len(), 1);
        // A comb of 5,000 teeth: one piece per tooth and a few for the bar.
        let c = comb(5_000);
        let pieces = hertel_mehlhorn(&c, &triangulate(&c));
        assert!(
            pieces.len() >= 5_000 && pieces.len() <= 4 * 5_001,
            "{}",
            pieces.len()
        );
    }
}
