//! What a plan may spend: a deadline and a cancellation flag, the one budget every stage of
//! the pipeline and every search receives (nav2's `cancel_checker` and OMPL's termination
//! condition in one value).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// When a plan must stop: at its deadline, or as soon as another thread raises its cancel
/// flag. Anytime stages (the colony, the refinement, the second opinions) stop early and
/// keep what they have; exhaustive ones (the exact-edge A*, the optimum's and the last
/// resort's visibility graphs) give up, and no finer grid is started. The problem's set-up
/// (the distance field, the smell area) and the grid A* and Theta* baselines run to their
/// end: each is bounded by the grid's size. A cancelled plan is reported as one the time
/// limit stopped (`time_limited`, [`super::Outcome::TimedOut`]).
///
/// ```
/// use antnav::planner::Budget;
/// let budget = Budget::unlimited();
/// assert!(!budget.spent());
/// let flag = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
/// let cancellable = Budget::seconds(Some(10.0)).with_cancel(flag.clone());
/// flag.store(true, std::sync::atomic::Ordering::Relaxed);
/// assert!(cancellable.spent());
/// ```
#[derive(Debug, Clone, Default)]
pub struct Budget {
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
}

/// The budget of a search run outside any plan (one colony iteration on its own).
pub(crate) static UNLIMITED: Budget = Budget {
    deadline: None,
    cancel: None,
};

impl Budget {
    /// No deadline, no cancellation.
    pub fn unlimited() -> Self {
        Budget::default()
    }

    /// `seconds` from now (`--time-limit`); `None` is unlimited. Clamped to 10^9 s, so an
    /// absurd limit is no overflow.
    pub fn seconds(seconds: Option<f64>) -> Self {
        Budget {
            // A NaN or a negative limit is no time at all (not a panic in `from_secs_f64`).
            deadline: seconds.map(|s| {
                Instant::now() + Duration::from_secs_f64(if s > 0.0 { s.min(1e9) } else { 0.0 })
            }),
            cancel: None,
        }
    }

    /// Stop at `deadline`.
    pub fn until(deadline: Instant) -> Self {
        Budget {
            deadline: Some(deadline),
            cancel: None,
        }
    }

    /// This budget, also spent once `flag` is true.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Whether the plan must stop now: the deadline passed or the flag was raised.
    #[inline]
    pub fn spent(&self) -> bool {
        self.cancelled() || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether the cancel flag was raised (a deadline aside).
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// Seconds left before the deadline (negative once past); `None` without one.
    pub fn remaining_s(&self) -> Option<f64> {
        self.deadline.map(|d| {
            let now = Instant::now();
            if d >= now {
                (d - now).as_secs_f64()
            } else {
                -(now - d).as_secs_f64()
            }
        })
    }

    /// Whether there is a deadline or a flag at all: the searches that check the clock
    /// only every few thousand steps skip even that without one.
    pub fn is_limited(&self) -> bool {
        self.deadline.is_some() || self.cancel.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_budget_is_spent_by_its_deadline_or_its_flag() {
        assert!(!Budget::unlimited().spent());
        assert!(!Budget::unlimited().is_limited());
        assert!(Budget::seconds(Some(0.0)).spent());
        assert!(!Budget::seconds(Some(1e12)).spent());
        assert!(Budget::until(Instant::now()).spent());
        let flag = Arc::new(AtomicBool::new(false));
        let b = Budget::unlimited().with_cancel(flag.clone());
        assert!(b.is_limited() && !b.spent());
        flag.store(true, Ordering::Relaxed);
        assert!(b.spent() && b.cancelled());
        assert!(Budget::seconds(Some(0.0)).remaining_s().unwrap() <= 0.0);
        assert!(Budget::seconds(Some(f64::NAN)).spent());
        assert!(Budget::seconds(Some(-1.0)).spent());
    }
}
