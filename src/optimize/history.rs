//! Convergence history, gathered by an argmin observer attached to every solver run.

use argmin::core::observers::Observe;
use argmin::core::{Error, State, KV};
use serde::Serialize;
use std::cell::{Cell, RefCell};
use std::rc::Rc;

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
    pub evaluations: Rc<Cell<usize>>,
    /// The list it appends to.
    pub history: Rc<RefCell<Vec<HistoryPoint>>>,
}

impl<I: State<Float = f64>> Observe<I> for HistoryObserver {
    fn observe_iter(&mut self, state: &I, _kv: &KV) -> Result<(), Error> {
        self.history.borrow_mut().push(HistoryPoint {
            run: self.run,
            iteration: state.get_iter(),
            evaluations: self.evaluations.get(),
            best_merit: state.get_best_cost(),
        });
        Ok(())
    }
}
