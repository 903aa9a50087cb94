//! What a search wrote, so that its per-cell arrays can be kept for the next search of the
//! same grid size and cleared only there (the grid searches' arrays, the distance field's).

/// The cells a search wrote, noted up to an eighth of the grid: past that, clearing the
/// whole array is cheaper than a scattered pass, and a list of every cell would cost 4
/// bytes a cell.
#[derive(Debug, Clone, Default)]
pub(crate) struct Touched {
    cells: Vec<u32>,
}

impl Touched {
    /// Note cell `c` of a grid of `n` cells as written (call it when its word was 0).
    #[inline]
    pub(crate) fn note(&mut self, c: usize, n: usize) {
        if self.cells.len() <= n / 8 {
            self.cells.push(c as u32);
        }
    }

    /// Zero what the search wrote in `a` (all of it where more than an eighth was noted).
    pub(crate) fn clear<T: Copy + Default>(&self, a: &mut [T]) {
        if self.cells.len() > a.len() / 8 {
            a.fill(T::default());
        } else {
            for &c in &self.cells {
                a[c as usize] = T::default();
            }
        }
    }

    /// Forget the noted cells, once every array they were noted for is cleared.
    pub(crate) fn forget(&mut self) {
        self.cells.clear();
    }
}
