//! Convergence history, gathered by an argmin observer attached to every solver run, and
//! the history of a run made apart (one start of a multi-start search) moved into its place
//! in the search's numbering ([`shifted`]).

use argmin::core::observers::Observe;
use argmin::core::{Error, State, KV};
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

/// One iteration of one optimiser run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HistoryPoint {
    /// Which run (start) of the optimiser.
    pub run: usize,
    /// The run's iteration.
    pub iteration: u64,
    /// Evaluations made by the whole search so far.
    pub evaluations: usize,
    /// Best merit of this run so far (objective, negated when maximised, plus penalty).
    pub best_merit: f64,
}

/// Observer that appends a [`HistoryPoint`] per iteration to a shared list.
pub struct HistoryObserver {
    /// The run it observes.
    pub run: usize,
    /// The search's evaluation count, shared with the merit.
    pub evaluations: Arc<AtomicUsize>,
    /// The list it appends to.
    pub history: Arc<Mutex<Vec<HistoryPoint>>>,
}

impl<I: State<Float = f64>> Observe<I> for HistoryObserver {
    fn observe_iter(&mut self, state: &I, _kv: &KV) -> Result<(), Error> {
        let mut history = self.history.lock().unwrap_or_else(PoisonError::into_inner);
        history.push(HistoryPoint {
            run: self.run,
            iteration: state.get_iter(),
            evaluations: self.evaluations.load(Ordering::SeqCst),
            best_merit: state.get_best_cost(),
        });
        Ok(())
    }
}

/// `history` of runs made apart from the search, renumbered as if they had followed it:
/// each run number moved on by `runs_before`, each evaluation count by `evaluations_before`.
pub fn shifted(
    history: Vec<HistoryPoint>,
    runs_before: usize,
    evaluations_before: usize,
) -> impl Iterator<Item = HistoryPoint> {
    history.into_iter().map(move |p| HistoryPoint {
        run: p.run + runs_before,
        evaluations: p.evaluations + evaluations_before,
        ..p
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A start's runs 1 and 2, made apart after a search's 3 runs and 40 evaluations, become
    /// runs 4 and 5 at evaluations 40 more; iterations and merits are kept.
    #[test]
    fn a_start_made_apart_follows_the_search() {
        let point = |run, iteration, evaluations, best_merit| HistoryPoint {
            run,
            iteration,
            evaluations,
            best_merit,
        };
        let apart = vec![
            point(1, 0, 5, -1.0),
            point(1, 1, 7, -2.0),
            point(2, 0, 9, -2.5),
        ];
        let moved: Vec<HistoryPoint> = shifted(apart, 3, 40).collect();
        assert_eq!(
            moved,
            vec![
                point(4, 0, 45, -1.0),
                point(4, 1, 47, -2.0),
                point(5, 0, 49, -2.5)
            ]
        );
    }
}
