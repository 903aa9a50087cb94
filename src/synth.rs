//! Seeded synthetic grid maps of the benchmark families: perfect mazes of any corridor
//! width (Moving AI's `maze512-W-*` kind) and scattered blocks of a given density (the
//! kind of Nav2's 100by100 maps), at any size. Tests and benchmarks use them where a shipped
//! map would not do: a family at sizes from 250^2 to 4000^2, or a case that the shipped maps
//! lack (1-wide corridors).
//!
//! ```
//! let map = antnav::synth::maze(65, 1, 7);
//! let world = map.to_world().unwrap();
//! assert_eq!((world.spec.width, world.spec.height), (65.0, 65.0));
//! ```

pub mod suite;

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::maps::GridMap;
use crate::math::Vec2;

/// A perfect maze (one route between any two free cells) of `n x n` cells with corridors
/// `corridor` cells wide and walls one cell thick, carved by a seeded depth-first search.
/// Start and goal are the two opposite corner rooms.
pub fn maze(n: usize, corridor: usize, seed: u64) -> GridMap {
    let corridor = corridor.max(1);
    let step = corridor + 1;
    let rooms = (n.saturating_sub(1) / step).max(1);
    let mut occupied = vec![true; n * n];
    let mut open = |x: usize, y: usize| {
        if x < n && y < n {
            occupied[y * n + x] = false;
        }
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut seen = vec![false; rooms * rooms];
    let mut stack = vec![(0usize, 0usize)];
    seen[0] = true;
    let carve = |open: &mut dyn FnMut(usize, usize), rx: usize, ry: usize| {
        for dy in 0..corridor {
            for dx in 0..corridor {
                open(1 + rx * step + dx, 1 + ry * step + dy);
            }
        }
    };
    carve(&mut open, 0, 0);
    while let Some(&(x, y)) = stack.last() {
        let mut next = [(0usize, 0usize); 4];
        let mut k = 0;
        for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
            if nx >= 0
                && ny >= 0
                && (nx as usize) < rooms
                && (ny as usize) < rooms
                && !seen[ny as usize * rooms + nx as usize]
            {
                next[k] = (nx as usize, ny as usize);
                k += 1;
            }
        }
        if k == 0 {
            stack.pop();
            continue;
        }
        let (nx, ny) = next[rng.random_range(0..k)];
        seen[ny * rooms + nx] = true;
        carve(&mut open, nx, ny);
        // The wall between the two rooms.
        for w in 0..corridor {
            if nx != x {
                open(1 + x.min(nx) * step + corridor, 1 + y * step + w);
            } else {
                open(1 + x * step + w, 1 + y.min(ny) * step + corridor);
            }
        }
        stack.push((nx, ny));
    }
    let centre = |rx: usize, ry: usize| {
        Vec2::new((1 + rx * step) as f64 + 0.5, (1 + ry * step) as f64 + 0.5)
    };
    GridMap {
        start: Some(centre(0, 0)),
        goal: Some(centre(rooms - 1, rooms - 1)),
        ..GridMap::new(format!("maze{n}-{corridor}-{seed}"), n, n, occupied)
    }
}

/// Square blocks of random sizes (1 to `max_block` cells) scattered over an `n x n` map of
/// cells of `resolution` until `density` of it is occupied, corners kept free for a start and
/// a goal. The same density and block sizes at every `n` make a family whose plan time can
/// be compared across sizes.
pub fn blocks(n: usize, resolution: f64, density: f64, max_block: usize, seed: u64) -> GridMap {
    let mut occupied = vec![false; n * n];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let target = (density.clamp(0.0, 0.9) * (n * n) as f64) as usize;
    let keep = (n / 20).max(3);
    let mut filled = 0;
    let mut tries = 0;
    while filled < target && tries < 100 * n * n {
        tries += 1;
        let s = rng.random_range(1..=max_block.max(1));
        let (x0, y0) = (rng.random_range(0..n), rng.random_range(0..n));
        for y in y0..(y0 + s).min(n) {
            for x in x0..(x0 + s).min(n) {
                let corner = (x < keep && y < keep) || (x + keep >= n && y + keep >= n);
                if !corner && !occupied[y * n + x] {
                    occupied[y * n + x] = true;
                    filled += 1;
                }
            }
        }
    }
    let r = resolution;
    GridMap {
        resolution: r,
        start: Some(Vec2::splat(1.5 * r)),
        goal: Some(Vec2::splat((n as f64 - 1.5) * r)),
        ..GridMap::new(
            format!("blocks{n}-{:.0}-{seed}", density * 100.0),
            n,
            n,
            occupied,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_maze_joins_its_corners_through_corridors_of_the_given_width() {
        let m = maze(41, 1, 3);
        let free = m.occupied.iter().filter(|&&o| !o).count();
        // 20 x 20 rooms of one cell and the 399 openings of a spanning tree.
        assert_eq!(free, 400 + 399);
        // The border is wall.
        assert!((0..41).all(|i| m.is_occupied(i, 0) && m.is_occupied(0, i)));
        let wide = maze(41, 3, 3);
        assert!(wide.occupied.iter().filter(|&&o| !o).count() > free);
        // Seeded.
        assert_eq!(maze(41, 1, 3).occupied, m.occupied);
        assert_ne!(maze(41, 1, 4).occupied, m.occupied);
    }

    #[test]
    fn blocks_reach_the_density_and_keep_the_corners_free() {
        let m = blocks(200, 0.05, 0.15, 6, 1);
        let frac = m.occupied.iter().filter(|&&o| o).count() as f64 / 40_000.0;
        assert!((0.15..0.16).contains(&frac), "{frac}");
        assert!(!m.is_occupied(1, 1) && !m.is_occupied(198, 198));
    }
}
