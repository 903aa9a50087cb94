//! Moving AI benchmark maps (`.map`) and their scenarios (`.scen`).

use std::path::Path;

use crate::error::{Error, Location, Result};

use super::{GridMap, bad, check_cells, read, stem};

/// A Moving AI `.map`: `type octile`, `height H`, `width W`, `map`, then H rows of W cells
/// each (a row of any other width, or a further row, is refused with its line); row 0 is
/// the top. Passable: `.` `G` `S`; everything else is blocked.
pub fn read_movingai(file: &Path) -> Result<GridMap> {
    let text = read(file)?;
    let mut lines = text.lines().map(|l| l.trim_end_matches('\r'));
    let (mut h, mut w) = (None, None);
    let mut n = 0;
    for l in lines.by_ref() {
        n += 1;
        let mut it = l.split_whitespace();
        match (it.next(), it.next()) {
            (Some("type"), _) => {}
            (Some("height"), Some(v)) => h = v.parse::<usize>().ok(),
            (Some("width"), Some(v)) => w = v.parse::<usize>().ok(),
            (Some("map"), None) => break,
            _ => return Err(bad(file, Some(n), format!("unexpected header line {l:?}"))),
        }
    }
    let (Some(h), Some(w)) = (h, w) else {
        return Err(bad(file, None, "header: missing height or width"));
    };
    if h == 0 || w == 0 {
        return Err(bad(file, None, "header: empty map"));
    }
    check_cells(file, w, h)?;
    // The body must hold the rows the header promises before anything is allocated for them.
    let body = lines.clone().count();
    if body < h {
        return Err(bad(
            file,
            None,
            format!("map: {h} rows expected (the header's height), found {body}"),
        ));
    }
    let mut occupied = vec![false; w * h];
    for y in 0..h {
        let Some(row) = lines.next() else {
            return Err(bad(
                file,
                None,
                format!("map: {h} rows expected, found {y}"),
            ));
        };
        let row: Vec<char> = row.chars().collect();
        if row.len() != w {
            // The first cell too many, or where the first missing one would be.
            return Err(Error::Input {
                file: Some(file.to_path_buf()),
                location: Some(Location {
                    line: n + y + 1,
                    column: row.len().min(w) + 1,
                }),
                what: format!(
                    "map: row {y} has {} cells, the header's width is {w}",
                    row.len()
                ),
            });
        }
        for (x, c) in row.iter().enumerate() {
            occupied[(h - 1 - y) * w + x] = !matches!(c, '.' | 'G' | 'S');
        }
    }
    // Nothing but empty lines may follow the rows.
    if let Some(extra) = lines.position(|l| !l.is_empty()) {
        return Err(bad(
            file,
            Some(n + h + extra + 1),
            format!("map: more rows than the header's height {h}"),
        ));
    }
    Ok(GridMap::new(stem(file), w, h, occupied))
}

/// One `.scen` row: cells counted from the top-left, and the octile optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenPair {
    /// Its line in the file, from 1.
    pub line: usize,
    /// The pair's bucket (Moving AI groups pairs of similar optimal length into buckets).
    pub bucket: u32,
    /// Start cell (x, y), counted from the top-left.
    pub start: (usize, usize),
    /// Goal cell (x, y), counted from the top-left.
    pub goal: (usize, usize),
    /// The file's octile optimum, in map cells (a diagonal step √2).
    pub optimal: f64,
}

/// A Moving AI `.scen` file: `version 1`, then tab-separated bucket, map, width, height,
/// start x, start y, goal x, goal y, optimal length.
pub fn read_scen(file: &Path) -> Result<Vec<ScenPair>> {
    let text = read(file)?;
    let mut out = Vec::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.trim_end_matches('\r');
        if n == 0 && l.starts_with("version") || l.trim().is_empty() {
            continue;
        }
        // Tab-separated (version 1); the older files (version 1.0, e.g. bg512) separate by
        // spaces, and their map names hold none.
        let f: Vec<&str> = if l.contains('\t') {
            l.split('\t').collect()
        } else {
            l.split_whitespace().collect()
        };
        if f.len() < 9 {
            return Err(bad(
                file,
                Some(n + 1),
                format!("expected 9 tab-separated fields, got {}", f.len()),
            ));
        }
        let num = |k: usize| -> Result<f64> {
            match f[k].trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad(
                    file,
                    Some(n + 1),
                    format!("field {}: not a finite number: {:?}", k + 1, f[k]),
                )),
            }
        };
        // A cell index: a whole number within the row's own map size.
        let index = |k: usize, size: usize, what: &str| -> Result<usize> {
            let v = num(k)?;
            if v < 0.0 || v.fract() != 0.0 || v >= size as f64 {
                return Err(bad(
                    file,
                    Some(n + 1),
                    format!(
                        "field {} ({what}): {v} is not a cell index below {size}",
                        k + 1
                    ),
                ));
            }
            Ok(v as usize)
        };
        let size = |k: usize, what: &str| -> Result<usize> {
            let v = num(k)?;
            if v < 1.0 || v.fract() != 0.0 || v > 1e9 {
                return Err(bad(
                    file,
                    Some(n + 1),
                    format!("field {} ({what}): {v} is not a map size", k + 1),
                ));
            }
            Ok(v as usize)
        };
        let (w, h) = (size(2, "map width")?, size(3, "map height")?);
        let optimal = num(8)?;
        if optimal < 0.0 {
            return Err(bad(
                file,
                Some(n + 1),
                format!("field 9 (optimal length): {optimal} is negative"),
            ));
        }
        out.push(ScenPair {
            line: n + 1,
            bucket: num(0)?.clamp(0.0, u32::MAX as f64) as u32,
            start: (index(4, w, "start x")?, index(5, h, "start y")?),
            goal: (index(6, w, "goal x")?, index(7, h, "goal y")?),
            optimal,
        });
    }
    Ok(out)
}
