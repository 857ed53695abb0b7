//! A value computed once and shared by the grid's workers, whose waiters help compute it.
//!
//! `OnceLock::get_or_init` puts a second worker to sleep while the first computes (the
//! knockdown trials of a (head, ground), say), leaving a core idle. [`HelpingOnce`] instead
//! lets the waiter run pending tasks of the rayon pool — among them the parallel pieces of the
//! very computation it waits for — and sleep only when there is nothing to run.

use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

enum State<T> {
    Empty,
    Computing,
    Done(T),
}

/// Like `OnceLock<T>` with `T: Clone`, but a caller that finds the value being computed runs
/// other tasks of the current rayon pool until it is ready.
pub struct HelpingOnce<T> {
    state: Mutex<State<T>>,
    ready: Condvar,
}

impl<T> Default for HelpingOnce<T> {
    fn default() -> Self {
        HelpingOnce {
            state: Mutex::new(State::Empty),
            ready: Condvar::new(),
        }
    }
}

/// How long a waiter with nothing to run sleeps before looking for tasks again.
const IDLE_POLL: Duration = Duration::from_millis(1);

impl<T: Clone> HelpingOnce<T> {
    /// The value, computing it with `make` if nobody has. If `make` panics the value stays
    /// uncomputed (the next caller tries again) and the panic goes on.
    pub fn get_or_init(&self, make: impl FnOnce() -> T) -> T {
        let mut state = self.state.lock().expect("once lock");
        loop {
            match &*state {
                State::Done(value) => return value.clone(),
                State::Empty => {
                    *state = State::Computing;
                    drop(state);
                    let made = catch_unwind(AssertUnwindSafe(make));
                    let mut state = self.state.lock().expect("once lock");
                    let result = match made {
                        Ok(value) => {
                            *state = State::Done(value.clone());
                            Ok(value)
                        }
                        Err(panic) => {
                            *state = State::Empty;
                            Err(panic)
                        }
                    };
                    drop(state);
                    self.ready.notify_all();
                    return result.unwrap_or_else(|panic| resume_unwind(panic));
                }
                State::Computing => {
                    drop(state);
                    let helped = matches!(rayon::yield_now(), Some(rayon::Yield::Executed));
                    state = self.state.lock().expect("once lock");
                    if !helped && matches!(*state, State::Computing) {
                        state = self
                            .ready
                            .wait_timeout(state, IDLE_POLL)
                            .expect("once lock")
                            .0;
                    }
                }
            }
        }
    }

    /// The value if it has been computed.
    pub fn get(&self) -> Option<T> {
        match &*self.state.lock().expect("once lock") {
            State::Done(value) => Some(value.clone()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Two workers want the value: it is made once, and the one that waits runs the maker's
    /// parallel pieces instead of sleeping (each piece records which thread ran it).
    #[test]
    fn a_waiter_helps_with_the_computation_it_waits_for() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let once: HelpingOnce<Arc<Vec<usize>>> = HelpingOnce::default();
        let made = AtomicUsize::new(0);
        let results = pool.broadcast(|_| {
            once.get_or_init(|| {
                made.fetch_add(1, Ordering::SeqCst);
                let threads: Vec<usize> = (0..64)
                    .into_par_iter()
                    .with_max_len(1)
                    .map(|_| {
                        std::thread::sleep(Duration::from_millis(5));
                        rayon::current_thread_index().unwrap()
                    })
                    .collect();
                Arc::new(threads)
            })
        });
        assert_eq!(made.load(Ordering::SeqCst), 1);
        assert!(Arc::ptr_eq(&results[0], &results[1]));
        let mut threads = results[0].to_vec();
        threads.sort();
        threads.dedup();
        assert_eq!(
            threads,
            vec![0, 1],
            "both threads ran pieces of the computation"
        );
    }

    #[test]
    fn a_panicking_maker_leaves_the_value_uncomputed() {
        let once: HelpingOnce<u32> = HelpingOnce::default();
        let panicked = catch_unwind(AssertUnwindSafe(|| once.get_or_init(|| panic!("boom"))));
        assert!(panicked.is_err());
        assert_eq!(once.get(), None);
        assert_eq!(once.get_or_init(|| 7), 7);
        assert_eq!(once.get_or_init(|| 8), 7);
    }
}
