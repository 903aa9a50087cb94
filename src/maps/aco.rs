//! The 0/1 matrices of the ACO literature.

use std::path::Path;

use crate::error::Result;

use super::{GridMap, bad, check_cells, read, stem};

/// An ACO-literature 0/1 matrix: rows of 0 (free) and 1 (obstacle), `#` comments, the first
/// row at the top, cells 1 x 1; start at the top-left cell, goal at the bottom-right one.
pub fn read_aco(file: &Path) -> Result<GridMap> {
    let text = read(file)?;
    let mut rows: Vec<Vec<bool>> = Vec::new();
    for (n, l) in text.lines().enumerate() {
        let l = l.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let mut row = Vec::new();
        for tok in l
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
        {
            match tok {
                "0" => row.push(false),
                "1" => row.push(true),
                t => {
                    return Err(bad(
                        file,
                        Some(n + 1),
                        format!("expected 0 or 1, got {t:?}"),
                    ));
                }
            }
        }
        if let Some(first) = rows.first()
            && first.len() != row.len()
        {
            return Err(bad(
                file,
                Some(n + 1),
                format!("row has {} cells, the first had {}", row.len(), first.len()),
            ));
        }
        rows.push(row);
    }
    if rows.is_empty() || rows[0].is_empty() {
        return Err(bad(file, None, "no matrix rows"));
    }
    let (h, w) = (rows.len(), rows[0].len());
    check_cells(file, w, h)?;
    let mut occupied = vec![false; w * h];
    for (y, row) in rows.iter().enumerate() {
        for (x, &o) in row.iter().enumerate() {
            occupied[(h - 1 - y) * w + x] = o;
        }
    }
    let mut m = GridMap::new(stem(file), w, h, occupied);
    m.start = Some(m.centre_top(0, 0));
    m.goal = Some(m.centre_top(w - 1, h - 1));
    Ok(m)
}
