//! The speed machinery: what makes the planners fast without changing what they find.
//!
//! The algorithms' own files (`baselines/astar.rs`, `baselines/thetastar.rs`, `haco/mod.rs`,
//! `distance_field.rs`) read as the textbook or the paper does and call what lives here by
//! name. Nothing here is part of the public API, and nothing here changes a result: a
//! queue pops in an order any exact min-queue may, kept arrays are cleared to what fresh
//! ones would be, caches hold pure functions of their keys, and the random ants worked out
//! ahead are those the iterations would compute one after the other. Why each piece pays,
//! with its figures, is in BENCHMARKS.md ("Measurements moved from the code").
//!
//! - [`queue`]: the open lists (Dial's buckets, a radix heap, a 4-ary heap, a binary heap)
//!   and A*'s packed key.
//! - [`scratch`]: [`Touched`](scratch::Touched), the cells a search wrote, and the distance
//!   field's kept array.
//! - [`arrays`]: a grid search's per-cell words and parents
//!   ([`SearchArrays`](arrays::SearchArrays), [`State`](arrays::State)), kept on the thread,
//!   and [`trace_back`](arrays::trace_back).
//! - [`ahead`]: the scheduler of the colony's random ants
//!   ([`RandomAnts`](ahead::RandomAnts)) and its window constants.
//! - [`cache`]: the colony's shared caches (adjusted path per walk, verdict per cell).
//! - [`tabu`]: an ant's tabu list as thread-local stamps.
//! - [`pow`]: x^e without a `powf` for the common exponents.

pub(crate) mod ahead;
pub(crate) mod arrays;
pub(crate) mod cache;
pub(crate) mod queue;
pub(crate) mod scratch;
pub(crate) mod tabu;

/// x^e with the common exponents 1 and 2 spared a `powf` (the walk's hot spot otherwise).
#[inline]
pub(crate) fn pow(x: f64, e: f64) -> f64 {
    if e == 1.0 {
        x
    } else if e == 2.0 {
        x * x
    } else if e == 0.0 {
        1.0
    } else {
        x.powf(e)
    }
}
