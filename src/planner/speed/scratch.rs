//! What a search wrote, so that its per-cell arrays can be kept for the next search of the
//! same grid size and cleared only there ([`Touched`]), and the distance field's kept array
//! ([`field_array`], [`keep_field_array`]).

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

/// One cleared distance-field array kept for the next field of its size, so that a batch of
/// plans on a large map does not clear or fault in a fresh array per field. Process-wide (a
/// field is computed on one of rayon's threads and dropped on another).
static FIELD_SPARE: std::sync::Mutex<Option<Vec<u32>>> = std::sync::Mutex::new(None);

/// A zeroed array of `n` words for a distance field: the spare one if it is that size.
pub(crate) fn field_array(n: usize) -> Vec<u32> {
    let spare = FIELD_SPARE.lock().ok().and_then(|mut s| s.take());
    match spare {
        Some(v) if v.len() == n => v,
        _ => vec![0; n],
    }
}

/// Clear what a field's search wrote in `dist` (as `touched` noted) and keep the array as
/// the spare, leaving `dist` empty.
pub(crate) fn keep_field_array(dist: &mut Vec<u32>, touched: &Touched) {
    touched.clear(dist);
    if let Ok(mut spare) = FIELD_SPARE.lock() {
        *spare = Some(std::mem::take(dist));
    }
}
