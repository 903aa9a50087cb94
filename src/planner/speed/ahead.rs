//! The random ants worked out ahead: MPPACO's ants (§4) never read pheromone, so each one's
//! walk depends only on (seed, iteration, ant), and the other threads compute them in
//! iteration order while the colony's own thread runs the pheromone ants iteration by
//! iteration. [`RandomAnts`] is that queue of tasks; the colony (`haco::Colony::phase`)
//! takes their results in order, so a run's result is that of its iterations one after the
//! other.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};

/// Iterations whose random ants one [`RandomAnts`] queue holds.
pub(crate) const PHASE_WINDOW: usize = 64;

/// Random ants one [`RandomAnts`] queue holds at most (fewer iterations per window for
/// large colonies, so that memory stays small whatever the number of ants).
pub(crate) const PHASE_TASKS: usize = 1 << 16;

/// The random ants of one phase as a queue of tasks (iteration-major), each taken by
/// whichever thread claims it first and computed exactly once. A task is computed by
/// `ant(iteration, k)`, a pure function of its arguments; `T` is its result (an ant's walk).
pub(crate) struct RandomAnts<T> {
    first_iteration: usize,
    /// Index of the first random ant (the last K ants of N are the random ones).
    first_ant: usize,
    per_iteration: usize,
    claimed: Vec<AtomicBool>,
    results: Vec<Mutex<Option<std::thread::Result<T>>>>,
    /// Signalled when a task's result is stored.
    finished: Vec<Condvar>,
    /// The next task a worker ahead of the colony looks at.
    cursor: AtomicUsize,
    /// The last iteration (counted in this phase) the colony is sure to run: workers
    /// ahead of it go no further. Beyond it the colony may have stopped (stagnation), and
    /// random ants worked out for iterations that never ran are wasted work.
    horizon: AtomicUsize,
    stopped: AtomicBool,
    /// Workers ahead running (see `work_ahead`).
    active: AtomicUsize,
}

impl<T: Send> RandomAnts<T> {
    /// The queue of `iterations` iterations from `first_iteration` on, each with
    /// `per_iteration` random ants from ant `first_ant` on; workers go up to iteration
    /// `horizon` (of this phase) until [`RandomAnts::advance`] moves it.
    pub(crate) fn new(
        first_iteration: usize,
        iterations: usize,
        first_ant: usize,
        per_iteration: usize,
        horizon: usize,
    ) -> Self {
        let tasks = iterations * per_iteration;
        RandomAnts {
            first_iteration,
            first_ant,
            per_iteration,
            claimed: (0..tasks).map(|_| AtomicBool::new(false)).collect(),
            results: (0..tasks).map(|_| Mutex::new(None)).collect(),
            finished: (0..tasks).map(|_| Condvar::new()).collect(),
            cursor: AtomicUsize::new(0),
            horizon: AtomicUsize::new(horizon),
            stopped: AtomicBool::new(false),
            active: AtomicUsize::new(0),
        }
    }

    /// Start workers ahead of the colony in `scope` until `workers` of them run. Workers
    /// return at the horizon (free to take pheromone ants from the colony's parallel
    /// iterator meanwhile) and are started again here when it moves.
    pub(crate) fn top_up<'s, A, S>(
        &'s self,
        scope: &rayon::Scope<'s>,
        workers: usize,
        ant: &'s A,
        spent: &'s S,
    ) where
        A: Fn(usize, usize) -> T + Sync,
        S: Fn() -> bool + Sync,
    {
        while self.active.load(Ordering::Acquire) < workers {
            self.active.fetch_add(1, Ordering::AcqRel);
            scope.spawn(move |_| self.work_ahead(ant, spent));
        }
    }

    /// The colony is now sure to run up to iteration `horizon` (of this phase).
    pub(crate) fn advance(&self, horizon: usize) {
        self.horizon.fetch_max(horizon, Ordering::AcqRel);
    }

    /// Claim the next task in order if its iteration is within the horizon.
    fn next_task(&self) -> Option<usize> {
        let h = self.horizon.load(Ordering::Acquire);
        let mut i = self.cursor.load(Ordering::Acquire);
        loop {
            if i >= self.claimed.len() || i / self.per_iteration > h {
                return None;
            }
            match self
                .cursor
                .compare_exchange(i, i + 1, Ordering::AcqRel, Ordering::Acquire)
            {
                Ok(_) => return Some(i),
                Err(now) => i = now,
            }
        }
    }

    /// Compute task `i` if nobody has claimed it yet.
    fn try_run(&self, i: usize, ant: &impl Fn(usize, usize) -> T) -> bool {
        if self.claimed[i].swap(true, Ordering::AcqRel) {
            return false;
        }
        let iteration = self.first_iteration + i / self.per_iteration;
        let k = self.first_ant + i % self.per_iteration;
        // A panic is kept and raised again where the result is taken, on the colony's own
        // thread, as a parallel iterator would; a lost result would leave it waiting.
        let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| ant(iteration, k)));
        *self.slot(i) = Some(out);
        self.finished[i].notify_all();
        true
    }

    /// A worker ahead of the colony: claim tasks in order until all within the horizon are
    /// taken, the colony has stopped, or `spent()` says the time is up. It returns at the
    /// horizon rather than wait there, so that its thread can take pheromone ants of the
    /// colony's iteration meanwhile (waiting there left the pheromone ants to one thread
    /// where random ants end early); the colony starts it again when the horizon moves.
    fn work_ahead(&self, ant: &impl Fn(usize, usize) -> T, spent: &impl Fn() -> bool) {
        while !self.stopped.load(Ordering::Acquire) && !spent() {
            let Some(i) = self.next_task() else {
                break;
            };
            self.try_run(i, ant);
        }
        self.active.fetch_sub(1, Ordering::AcqRel);
    }

    /// The result of task `i`: computed here if nobody has started it, else waited for
    /// (working on later tasks meanwhile).
    pub(crate) fn take(&self, i: usize, ant: &impl Fn(usize, usize) -> T) -> T {
        self.try_run(i, ant);
        loop {
            if let Some(out) = self.slot(i).take() {
                return unwrap_task(out);
            }
            if let Some(j) = self.next_task()
                && self.try_run(j, ant)
            {
                continue;
            }
            // Nothing left to do but wait for the thread computing task i: block rather
            // than spin, so that on a busy machine the waiting does not take its CPU.
            let mut slot = self.slot(i);
            while slot.is_none() {
                slot = self.finished[i]
                    .wait(slot)
                    .unwrap_or_else(|e| e.into_inner());
            }
            return unwrap_task(slot.take().expect("checked above"));
        }
    }

    fn slot(&self, i: usize) -> std::sync::MutexGuard<'_, Option<std::thread::Result<T>>> {
        self.results[i].lock().unwrap_or_else(|e| e.into_inner())
    }

    /// No worker claims another task.
    pub(crate) fn stop(&self) {
        self.stopped.store(true, Ordering::Release);
    }
}

/// A task's outcome, or its panic raised again here.
fn unwrap_task<T>(out: std::thread::Result<T>) -> T {
    out.unwrap_or_else(|panic| std::panic::resume_unwind(panic))
}
