//! A robot that knows only what it senses (issue #16): the range sensor's scans, the map the
//! robot plans on, and the collision monitor that stops it short of what is in the way.
//!
//! The robot's map is a [`World`] of its own: the given map (the world file's obstacles
//! without the `[[unmapped]]` ones) plus what the sensor found, as obstacles. The truth is
//! the simulation's world; scans are parry ray casts through its query pipeline (static
//! colliders and movers, never the robot's own body).
//!
//! The occupancy update is the simple one of a costmap's obstacle layer, per cell of the
//! planning grid: the cell a beam hits is marked, cells a beam passes through are cleared.
//! Only hits the map does not explain (an unmapped obstacle, a mover, a mapped obstacle
//! moved by an event) are marked; a hit on the border or on a mapped obstacle where the
//! map has it is already known. A marked cell becomes an obstacle of the robot's map once
//! it has been hit again `CONFIRM_TIME` s after it was first marked without being cleared
//! in between: a person walking by is hit for a fraction of a second at any one place and
//! cleared behind, a pallet is hit every scan (a reading beyond the issue, which asks for
//! "a simple occupancy update": without it, every passer-by became a wall to plan round).
//! What is in the way before then is the collision monitor's business.

use std::collections::HashSet;

use rapier2d::parry::query::{self, RayCast};
use rapier2d::parry::shape::{Cuboid, Segment};
use rapier2d::prelude::*;
use serde::Serialize;

use crate::error::Result;
use crate::math::{Pose2, Vec2};
use crate::world::{ColliderTag, Obstacle, SensorSpec, Shape, World};

/// How long a cell must keep being hit before it is an obstacle of the robot's map, s.
pub(crate) const CONFIRM_TIME: f64 = 1.0;

/// Something the sensor found that the robot's map did not have, the first time it was seen.
#[derive(Debug, Clone, Serialize)]
pub struct SensedRecord {
    /// Simulated time of the scan, seconds.
    pub t: f64,
    /// The obstacle's name (`border` never appears: it is known).
    pub obstacle: String,
    /// `unmapped` (in the world, not in the map), `moving` (a mover), `changed` (a mapped
    /// obstacle an event moved or added), or `gone` (a mapped obstacle the sensor saw
    /// through: removed from the robot's map).
    pub kind: String,
    /// x of the first point seen, world units.
    pub x: f64,
    /// y of the first point seen, world units.
    pub y: f64,
}

/// One scan's hits that the map does not explain, as points.
pub struct Scan {
    /// The unexplained hit points.
    pub unknown: Vec<Vec2>,
    /// Cells confirmed as obstacles by this scan.
    pub confirmed: Vec<usize>,
}

/// What the robot knows: its own map, the occupancy it keeps from its scans, and what it
/// has reported.
pub struct Belief {
    /// The robot's map, as colliders: what it plans on.
    pub map: World,
    cols: usize,
    rows: usize,
    cell: f64,
    origin: Vec2,
    /// When each marked cell was first hit (infinite: not marked).
    first_hit: Vec<f64>,
    /// Cells confirmed as obstacles.
    confirmed: Vec<bool>,
    /// How many cells are marked.
    marked: usize,
    /// Confirmed cells not yet in `map` (or cleared but still in it).
    dirty: bool,
    /// Obstacle indices in `map` of the sensed cells' rectangles.
    sensed_obstacles: Vec<usize>,
    /// Obstacles of the truth that the map does not have as they are (added or moved by
    /// events): hits on them are unknown.
    changed: HashSet<usize>,
    /// Mapped obstacles of `map` that the truth no longer has where the map does (removed
    /// or moved by an event): a beam through one removes it from the map.
    stale: Vec<usize>,
    reported: HashSet<String>,
    /// What was sensed when.
    pub log: Vec<SensedRecord>,
    /// The beams' directions for heading 0, worked out once.
    dirs: std::sync::Arc<[Vec2]>,
}

impl Belief {
    /// The robot's map of `truth` at the start: its obstacles without the unmapped ones, no
    /// movers.
    pub fn new(truth: &World) -> Result<Belief> {
        let mut spec = truth.spec.clone();
        spec.movers.clear();
        let mut map = World::new_at(spec, truth.origin)?;
        let unmapped = truth.spec.unmapped.clone();
        map.remove_obstacles_at(&unmapped);
        let cell = truth.spec.cell;
        let cols = (truth.spec.width / cell).ceil().max(1.0) as usize;
        let rows = (truth.spec.height / cell).ceil().max(1.0) as usize;
        Ok(Belief {
            map,
            cols,
            rows,
            cell,
            origin: truth.origin,
            first_hit: vec![f64::INFINITY; cols * rows],
            confirmed: vec![false; cols * rows],
            marked: 0,
            dirty: false,
            sensed_obstacles: Vec::new(),
            changed: HashSet::new(),
            stale: Vec::new(),
            reported: HashSet::new(),
            log: Vec::new(),
            dirs: std::sync::Arc::from(Vec::new()),
        })
    }

    /// An event changed obstacle `i` of the truth (`removed`: it is gone): the map keeps what
    /// it had until the sensor says otherwise.
    pub fn truth_changed(&mut self, i: usize, removed: bool) {
        if !removed {
            self.changed.insert(i);
        }
        if self.map.is_active(i) && !self.stale.contains(&i) {
            self.stale.push(i);
        }
    }

    /// The beams' directions at heading 0 (sines and cosines once per run, not per scan),
    /// shared, not copied, by every scan.
    fn beam_dirs(&mut self, sensor: &SensorSpec) -> std::sync::Arc<[Vec2]> {
        if self.dirs.len() != sensor.beams.max(1) {
            self.dirs = sensor.directions(0.0).collect();
        }
        self.dirs.clone()
    }

    fn cell_of(&self, p: Vec2) -> Option<usize> {
        let q = (p - self.origin) / self.cell;
        if q.x < 0.0 || q.y < 0.0 {
            return None;
        }
        let (i, j) = (q.x as usize, q.y as usize);
        (i < self.cols && j < self.rows).then_some(j * self.cols + i)
    }

    /// Whether a hit on collider `h` of `truth` is explained by the map, and if not, what it
    /// is (`unmapped`, `moving`, `changed`).
    fn unexplained(&self, truth: &World, h: ColliderHandle) -> Option<&'static str> {
        match truth.tag(h)? {
            ColliderTag::Border => None,
            ColliderTag::Mover(_) => Some("moving"),
            ColliderTag::Obstacle(i) => {
                if self.changed.contains(&i) {
                    Some("changed")
                } else if truth.spec.unmapped.contains(&i) {
                    Some("unmapped")
                } else {
                    None
                }
            }
        }
    }

    /// One scan from `pose` (position, heading) at time `t`: cast every beam through
    /// `truth`, mark what the map does not explain, clear what the beams pass through.
    pub fn scan(&mut self, truth: &World, sensor: &SensorSpec, pose: (Vec2, f64), t: f64) -> Scan {
        let (p, heading) = pose;
        let caster = BeamCaster::new(truth, p, sensor.range);
        let mut unknown = Vec::new();
        let mut hit_now: Vec<usize> = Vec::new();
        let mut passed: Vec<(Vec2, Vec2)> = Vec::with_capacity(sensor.beams);
        let (sin, cos) = heading.sin_cos();
        let dirs = self.beam_dirs(sensor);
        for d in dirs.iter() {
            let dir = Vec2::new(d.x * cos - d.y * sin, d.x * sin + d.y * cos);
            let (free_to, hit) = match caster.cast(dir, sensor.range) {
                Some((h, toi)) => (toi, h.map(|h| (h, p + dir * toi))),
                None => (sensor.range, None),
            };
            passed.push((p, p + dir * free_to));
            if let Some((h, at)) = hit
                && let Some(kind) = self.unexplained(truth, h)
            {
                unknown.push(at);
                // The point a hair inside the surface, so its cell is the obstacle's.
                if let Some(c) = self.cell_of(at + dir * (1e-3 * self.cell)) {
                    hit_now.push(c);
                }
                let name = truth.label(h);
                if self.reported.insert(name.clone()) {
                    self.log.push(SensedRecord {
                        t,
                        obstacle: name,
                        kind: kind.into(),
                        x: at.x,
                        y: at.y,
                    });
                }
            }
        }
        hit_now.sort_unstable();
        hit_now.dedup();
        // Clear the cells the beams passed through (not the ones hit this scan).
        let mut cleared = false;
        if self.marked > 0 {
            for &(a, b) in &passed {
                cleared |= self.clear_along(a, b, &hit_now);
            }
        }
        let mut confirmed = Vec::new();
        for &c in &hit_now {
            if self.first_hit[c].is_infinite() {
                self.first_hit[c] = t;
                self.marked += 1;
            }
            if !self.confirmed[c] && t - self.first_hit[c] >= CONFIRM_TIME - 1e-4 {
                self.confirmed[c] = true;
                confirmed.push(c);
            }
        }
        self.see_through_stale(&passed, t);
        if cleared || !confirmed.is_empty() {
            self.dirty = true;
        }
        Scan { unknown, confirmed }
    }

    /// Clear the cells on the segment (a beam's free part), but those in `keep`; whether a
    /// confirmed cell was cleared.
    fn clear_along(&mut self, a: Vec2, b: Vec2, keep: &[usize]) -> bool {
        let len = a.distance(b);
        let n = (len / (0.5 * self.cell)).ceil() as usize;
        let mut cleared = false;
        // Stop half a cell short of the hit: that cell is the obstacle's.
        for k in 0..n {
            let f = k as f64 / n.max(1) as f64;
            if let Some(c) = self.cell_of(a + (b - a) * f)
                && self.first_hit[c].is_finite()
                && keep.binary_search(&c).is_err()
            {
                cleared |= self.confirmed[c];
                self.confirmed[c] = false;
                self.first_hit[c] = f64::INFINITY;
                self.marked -= 1;
            }
        }
        cleared
    }

    /// Beams through where the map has an obstacle the truth no longer has there: the map
    /// loses it.
    fn see_through_stale(&mut self, passed: &[(Vec2, Vec2)], t: f64) {
        let mut gone = Vec::new();
        for &i in &self.stale {
            let Some(h) = self.map.obstacle_colliders[i] else {
                continue;
            };
            let co = &self.map.physics.colliders[h];
            let through = passed.iter().any(|&(a, b)| {
                let len = a.distance(b);
                len > 1e-6
                    && co
                        .shape()
                        .cast_ray(co.position(), &Ray::new(a, (b - a) / len), len, true)
                        .is_some_and(|toi| toi < len - 0.5 * self.cell)
            });
            if through {
                gone.push(i);
            }
        }
        if gone.is_empty() {
            return;
        }
        for &i in &gone {
            self.log.push(SensedRecord {
                t,
                obstacle: self.map.label_of(i),
                kind: "gone".into(),
                x: self.map.obstacle_center(i).x,
                y: self.map.obstacle_center(i).y,
            });
        }
        self.stale.retain(|i| !gone.contains(i));
        self.map.remove_obstacles_at(&gone);
    }

    /// Take the cells of these points as confirmed obstacles (what held the robot up).
    pub fn confirm_points(&mut self, points: &[Vec2]) {
        for p in points {
            if let Some(c) = self.cell_of(*p) {
                if self.first_hit[c].is_infinite() {
                    self.first_hit[c] = 0.0;
                    self.marked += 1;
                }
                self.confirmed[c] = true;
                self.dirty = true;
            }
        }
    }

    /// Whether a confirmed cell lies within `r` of the polyline (the exact distance from the
    /// cell's square to each segment).
    pub fn blocks(&self, cells: &[usize], path: &[Vec2], r: f64) -> bool {
        let half = Cuboid::new(Vec2::splat(0.5 * self.cell));
        cells.iter().any(|&c| {
            let centre = self.origin
                + Vec2::new(
                    ((c % self.cols) as f64 + 0.5) * self.cell,
                    ((c / self.cols) as f64 + 0.5) * self.cell,
                );
            let pose = Pose2::translation(centre.x, centre.y);
            path.windows(2).any(|w| {
                let seg = Segment::new(w[0], w[1]);
                query::distance(&Pose2::IDENTITY, &seg, &pose, &half).is_ok_and(|d| d.distance <= r)
            })
        })
    }

    /// Bring the map's sensed obstacles up to date with the confirmed cells: one rectangle
    /// per run of cells in a row.
    pub fn sync(&mut self) {
        if !self.dirty {
            return;
        }
        self.dirty = false;
        let old = std::mem::take(&mut self.sensed_obstacles);
        self.map.remove_obstacles_at(&old);
        let mut rects = Vec::new();
        for j in 0..self.rows {
            let mut i = 0;
            while i < self.cols {
                if self.confirmed[j * self.cols + i] {
                    let i0 = i;
                    while i < self.cols && self.confirmed[j * self.cols + i] {
                        i += 1;
                    }
                    let w = (i - i0) as f64 * self.cell;
                    let x0 = self.origin.x + i0 as f64 * self.cell;
                    let y0 = self.origin.y + j as f64 * self.cell;
                    rects.push(Obstacle {
                        name: Some("sensed".into()),
                        shape: Shape::Rectangle {
                            center: Vec2::new(x0 + w / 2.0, y0 + self.cell / 2.0),
                            size: Vec2::new(w, self.cell),
                            angle_deg: 0.0,
                        },
                    });
                } else {
                    i += 1;
                }
            }
        }
        self.sensed_obstacles = self.map.add_obstacles(rects);
    }

    /// The confirmed cells as `(x0, y0, x1, y1)` squares, for pictures.
    pub fn confirmed_cells(&self) -> Vec<[f64; 4]> {
        (0..self.confirmed.len())
            .filter(|&c| self.confirmed[c])
            .map(|c| {
                let x0 = self.origin.x + (c % self.cols) as f64 * self.cell;
                let y0 = self.origin.y + (c / self.cols) as f64 * self.cell;
                [x0, y0, x0 + self.cell, y0 + self.cell]
            })
            .collect()
    }
}

/// Ray casts for one scan: the query pipeline picks the colliders within range once (its
/// BVH, a box round the sensor's disc), and each beam is tested against those few and
/// against the world's border, which is the world's rectangle (its slabs' inner faces).
/// Measured on the paper world: each beam's walk of the whole BVH, whose border slabs
/// overlap every node, took 60 % of a sensing run; this gives the same first hit.
pub struct BeamCaster {
    origin: Vec2,
    lo: Vec2,
    hi: Vec2,
    near: Vec<(
        ColliderHandle,
        Pose2,
        SharedShape,
        rapier2d::parry::bounding_volume::Aabb,
    )>,
}

impl BeamCaster {
    /// The colliders of `truth` (static ones and movers) within `range` of `origin`.
    pub fn new(truth: &World, origin: Vec2, range: f64) -> Self {
        let q = truth.query_with_movers();
        let area = rapier2d::parry::bounding_volume::Aabb::new(
            origin - Vec2::splat(range),
            origin + Vec2::splat(range),
        );
        let near = q
            .intersect_aabb_conservative(area)
            .filter(|(h, _)| truth.tag(*h) != Some(ColliderTag::Border))
            .map(|(h, co)| {
                (
                    h,
                    *co.position(),
                    co.shared_shape().clone(),
                    co.compute_aabb(),
                )
            })
            .collect();
        BeamCaster {
            origin,
            lo: truth.origin,
            hi: truth.origin + Vec2::new(truth.spec.width, truth.spec.height),
            near,
        }
    }

    /// The first thing the beam from the origin along unit `dir` meets within `range`:
    /// `(Some(collider), distance)`, or `(None, distance)` for the world's border.
    pub fn cast(&self, dir: Vec2, range: f64) -> Option<(Option<ColliderHandle>, f64)> {
        let ray = Ray::new(self.origin, dir);
        // Where the beam leaves the world's rectangle (the border slabs' inner faces).
        let mut exit = f64::INFINITY;
        for (o, d, lo, hi) in [
            (self.origin.x, dir.x, self.lo.x, self.hi.x),
            (self.origin.y, dir.y, self.lo.y, self.hi.y),
        ] {
            if d > 0.0 {
                exit = exit.min((hi - o) / d);
            } else if d < 0.0 {
                exit = exit.min((lo - o) / d);
            }
        }
        let mut best: Option<(Option<ColliderHandle>, f64)> =
            (exit <= range).then_some((None, exit.max(0.0)));
        let mut reach = best.map_or(range, |b| b.1);
        for (h, pose, shape, aabb) in &self.near {
            if aabb.cast_local_ray(&ray, reach, true).is_none() {
                continue;
            }
            if let Some(toi) = shape.cast_ray(pose, &ray, reach, true)
                && toi <= reach
            {
                reach = toi;
                best = Some((Some(*h), toi));
            }
        }
        best
    }
}

/// The collision monitor's zone (Nav2's collision monitor, in its simplest form): the piece
/// of `path` from the robot out to `stop` (the stopping distance) and to `slow` (twice
/// that), swept by `r`. Returns the speed cap: 0 with something in the stop zone, half
/// `cruise` in the slow zone, else none.
pub fn monitor_cap(
    path: &[Vec2],
    (stop, slow): (f64, f64),
    r: f64,
    cruise: f64,
    near: impl Fn(&[Vec2], f64) -> bool,
) -> Option<f64> {
    let stop_piece = path_piece(path, stop);
    if near(&stop_piece, r) {
        return Some(0.0);
    }
    let slow_piece = path_piece(path, slow);
    near(&slow_piece, r).then_some(0.5 * cruise)
}

/// The first `len` of the polyline.
pub fn path_piece(path: &[Vec2], len: f64) -> Vec<Vec2> {
    let mut out = Vec::with_capacity(4);
    let Some(&first) = path.first() else {
        return out;
    };
    out.push(first);
    let mut left = len;
    for w in path.windows(2) {
        let d = w[0].distance(w[1]);
        if d >= left {
            if d > 0.0 {
                out.push(w[0] + (w[1] - w[0]) * (left / d));
            }
            return out;
        }
        out.push(w[1]);
        left -= d;
    }
    if out.len() == 1 {
        out.push(first);
    }
    out
}

/// Distance from `p` to the polyline within `r`?
pub fn point_near(points: &[Vec2], path: &[Vec2], r: f64) -> bool {
    points
        .iter()
        .any(|&p| crate::sim::distance_to_polyline(p, path) <= r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beams_meet_what_the_query_pipeline_says() {
        use rand::{RngExt, SeedableRng};
        for file in ["worlds/paper.toml", "worlds/clutter.toml"] {
            let world = World::from_file(std::path::Path::new(file)).unwrap();
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
            let (w, h) = (world.spec.width, world.spec.height);
            let mut hits = 0;
            for _ in 0..400 {
                let p = Vec2::new(rng.random_range(0.0..w), rng.random_range(0.0..h));
                if world.clearance(p) <= 0.0 {
                    continue;
                }
                let range = rng.random_range(5.0..200.0);
                let caster = BeamCaster::new(&world, p, range);
                for _ in 0..16 {
                    let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                    let dir = Vec2::new(a.cos(), a.sin());
                    let ours = caster.cast(dir, range);
                    let theirs = world
                        .query_with_movers()
                        .cast_ray(&Ray::new(p, dir), range, true);
                    match (ours, theirs) {
                        (None, None) => {}
                        (Some((mine, t1)), Some((h, t2))) => {
                            hits += 1;
                            assert!((t1 - t2).abs() < 1e-3, "{file} {p} {dir}: {t1} vs {t2}");
                            match mine {
                                Some(m) => assert_eq!(m, h),
                                None => assert_eq!(world.tag(h), Some(ColliderTag::Border)),
                            }
                        }
                        other => panic!("{file} {p} {dir} range {range}: {other:?}"),
                    }
                }
            }
            assert!(hits > 500, "{file}: {hits}");
        }
    }

    #[test]
    fn the_path_piece_is_as_long_as_asked() {
        let path = [Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(10.0, 10.0)];
        let p = path_piece(&path, 15.0);
        assert_eq!(p.last().copied(), Some(Vec2::new(10.0, 5.0)));
        assert!((crate::path::polyline_length(&p) - 15.0).abs() < 1e-5);
        let all = path_piece(&path, 100.0);
        assert_eq!(all.len(), 3);
    }
}
